// A path in the temporary folder that no other test process uses at the same time. ctest runs
// each test in its own process, several at once, so two tests that wrote "index.ply" under one
// fixed name could read each other's file; the process id keeps them apart.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

namespace corrode {

inline std::string scratch_path(const std::string& name) {
  const std::string file = "corrode_test_" + std::to_string(getpid()) + "_" + name;
  return (std::filesystem::temp_directory_path() / file).string();
}

}  // namespace corrode
