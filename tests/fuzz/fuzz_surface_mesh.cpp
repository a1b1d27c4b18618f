// Mesh validation: bytes -> positions (float32 or float64, as numpy hands them) and signed
// triangle indices -> the checks corrode._native makes (native/python/array_input.cpp: negative
// and too large indices refused) -> SurfaceMesh construction -> its invariants: rows in range,
// sorted and unique; areas finite; normals unit or zero.
//
// Input: byte 0: bit 0 float64 coordinates, bit 1 int64 indices; byte 1 vertex count, byte 2
// triangle count (at most 64 each); coordinates; indices (raw, may be negative or out of range).
#include <limits>

#include "fuzz_input.h"

namespace {

using namespace corrode;
using corrode::fuzz::ByteReader;

void check(const SurfaceMesh& mesh) {
  const std::size_t n = mesh.vertex_count();
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const double area = mesh.triangle_area(t);
    if (!std::isfinite(area) || area < 0) std::abort();
    if (mesh.is_degenerate(t) != (area == 0)) std::abort();
    const double l = length(mesh.triangle_normal(t));
    if (mesh.is_degenerate(t) ? l != 0 : std::abs(l - 1) > 1e-6) std::abort();
  }
  for (std::size_t v = 0; v < n; ++v) {
    for (std::uint32_t t : mesh.vertex_triangles(v)) {
      if (t >= mesh.triangle_count() || mesh.is_degenerate(t)) std::abort();
      const Triangle& tri = mesh.triangle(t);
      if (tri[0] != v && tri[1] != v && tri[2] != v) std::abort();
    }
    const auto row = mesh.vertex_neighbours(v);
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (row[i] >= n || row[i] == v) std::abort();
      if (i > 0 && row[i - 1] >= row[i]) std::abort();
    }
    const double l = length(mesh.vertex_normal(v));
    if (!(l == 0 || std::abs(l - 1) < 1e-6)) std::abort();
  }
  if (!std::isfinite(mesh.mean_edge_length()) || mesh.mean_edge_length() < 0) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ByteReader in(data, size);
  const std::uint8_t header = in.u8();
  const bool wide_coordinates = header & 1, wide_indices = header & 2;
  const std::size_t nv = in.u8() % 65, nt = in.u8() % 65;
  std::vector<Vec3> positions(nv);
  for (Vec3& p : positions) {
    double c[3];
    for (double& x : c) {
      if (wide_coordinates) {
        const std::uint64_t bits = in.u64();
        std::memcpy(&x, &bits, sizeof x);
      } else {
        x = static_cast<double>(in.f32());
      }
    }
    p = {c[0], c[1], c[2]};
  }
  std::vector<std::int64_t> indices(nt * 3);
  for (std::int64_t& i : indices)
    i = wide_indices ? static_cast<std::int64_t>(in.u64()) : static_cast<std::int32_t>(in.u32());
  return corrode::fuzz::run_one([&] {
    // native/python/array_input.cpp read_triangles
    std::vector<Triangle> triangles(nt);
    for (std::size_t t = 0; t < nt; ++t)
      for (std::size_t k = 0; k < 3; ++k) {
        const std::int64_t index = indices[t * 3 + k];
        if (index < 0 || index > std::numeric_limits<std::uint32_t>::max())
          throw InvalidInput("index out of range");
        triangles[t][k] = static_cast<std::uint32_t>(index);
      }
    check(SurfaceMesh(std::move(positions), std::move(triangles)));
  });
}
