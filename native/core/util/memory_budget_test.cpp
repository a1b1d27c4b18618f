#include "core/util/memory_budget.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "core/util/errors.h"

namespace corrode {
namespace {

// CORRODE_MEMORY_LIMIT_MIB set for one test, and unset however the test ends.
struct MemoryLimit {
  explicit MemoryLimit(const char* mib) { EXPECT_EQ(setenv("CORRODE_MEMORY_LIMIT_MIB", mib, 1), 0); }
  MemoryLimit(const MemoryLimit&) = delete;
  MemoryLimit& operator=(const MemoryLimit&) = delete;
  ~MemoryLimit() { unsetenv("CORRODE_MEMORY_LIMIT_MIB"); }
};

TEST(MemoryBudget, WhatFitsPassesWhatDoesNotIsRefusedWithSizesAndAdvice) {
  // The machine's own figure moves between two reads as other processes allocate, so the
  // message is checked against a fixed limit below it.
  ASSERT_GT(available_memory_bytes(), std::size_t{256} << 20);
  const MemoryLimit limit("256");
  const std::size_t available = available_memory_bytes();
  ASSERT_EQ(available, std::size_t{256} << 20);
  EXPECT_NO_THROW(check_memory_budget(available / 4, "a small request", "none"));
  try {
    check_memory_budget(2 * available, "a 2x request", "ask for less");
    FAIL() << "a request of twice the available memory was accepted";
  } catch (const InvalidInput& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.find("a 2x request needs about " + std::to_string((2 * available) >> 20) + " MiB"), 0u) << message;
    EXPECT_NE(message.find(std::to_string(available >> 20) + " MiB are available: ask for less"), std::string::npos)
        << message;
  }
}

TEST(MemoryBudget, TheEnvironmentLimitCapsWhatIsAvailableAndMalformedValuesAreIgnored) {
  const std::size_t machine = available_memory_bytes();
  ASSERT_GT(machine, std::size_t{64} << 20);
  ASSERT_EQ(setenv("CORRODE_MEMORY_LIMIT_MIB", "64", 1), 0);
  EXPECT_EQ(available_memory_bytes(), std::size_t{64} << 20);
  EXPECT_THROW(check_memory_budget(std::size_t{65} << 20, "a 65 MiB request", "less"), InvalidInput);
  for (const char* bad : {"", "0", "-5", "12abc", "lots"}) {
    ASSERT_EQ(setenv("CORRODE_MEMORY_LIMIT_MIB", bad, 1), 0);
    const std::size_t now = available_memory_bytes();
    EXPECT_GT(now, std::size_t{64} << 20) << "'" << bad << "'";  // the machine's own figure, as if unset
  }
  ASSERT_EQ(setenv("CORRODE_MEMORY_LIMIT_MIB", "100000000", 1), 0);  // more than the machine: no effect
  EXPECT_GT(available_memory_bytes(), std::size_t{64} << 20);
  unsetenv("CORRODE_MEMORY_LIMIT_MIB");
}

}  // namespace
}  // namespace corrode
