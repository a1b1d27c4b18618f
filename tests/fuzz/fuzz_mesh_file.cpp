// Mesh files in (native/cli/mesh_file.h): bytes -> a file in the format the first byte names ->
// read_mesh_file and read_uv_mesh_file (OpenMesh's readers, then SurfaceMesh's validation) ->
// the invariants the CLI's commands rely on.
//
// Input: byte 0 picks the format (0 OBJ, 1 PLY ascii, 2 PLY binary, 3 OFF, 4 STL ascii,
// 5 STL binary, modulo 6); the rest is the file's content, at most 4 KB.
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "cli/mesh_file.h"
#include "fuzz_input.h"

namespace {

using corrode::fuzz::run_one;

constexpr const char* kExtensions[] = {".obj", ".ply", ".ply", ".off", ".stl", ".stl"};
constexpr std::size_t kMaxFileBytes = 4096;

void check(const corrode::SurfaceMesh& mesh) {
  for (const corrode::Triangle& t : mesh.triangles())
    for (std::uint32_t v : t)
      if (v >= mesh.vertex_count()) std::abort();
  for (const corrode::Vec3& p : mesh.positions())
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) std::abort();
}

const std::string& scratch_stem() {
  static const std::string stem =
      (std::filesystem::temp_directory_path() / ("corrode_fuzz_mesh_" + std::to_string(getpid()))).string();
  return stem;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1 || size > kMaxFileBytes + 1) return 0;
  const std::string path = scratch_stem() + kExtensions[data[0] % 6];
  {
    std::ofstream file(path, std::ios::binary | std::ios::trunc);
    file.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  run_one([&] { check(corrode::cli::read_mesh_file(path)); });
  run_one([&] {
    const corrode::cli::UvMeshFile file = corrode::cli::read_uv_mesh_file(path);
    check(file.mesh);
    if (file.uvs.size() != file.mesh.triangle_count() * 6) std::abort();
  });
  std::error_code ignored;
  std::filesystem::remove(path, ignored);
  return 0;
}
