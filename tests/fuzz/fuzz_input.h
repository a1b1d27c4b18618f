// What every fuzz target shares: reading typed values from the fuzzer's bytes front to back (so
// seed inputs are easy to write, see make_corpus.py), building small meshes from them, and the
// one rule for outcomes: corrode::InvalidInput is the expected end of a bad input, anything else
// escaping is a bug and aborts the run so libFuzzer records it.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "core/math/vec3.h"
#include "core/mesh/surface_mesh.h"
#include "core/util/errors.h"

namespace corrode::fuzz {

// Little-endian values from the front of the input; reads past the end give zeros.
class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  std::size_t remaining() const { return size_ - pos_; }
  const std::uint8_t* here() const { return data_ + pos_; }
  void skip(std::size_t n) { pos_ += std::min(n, remaining()); }

  std::uint8_t u8() { return pos_ < size_ ? data_[pos_++] : 0; }
  std::uint16_t u16() { return static_cast<std::uint16_t>(u8() | (u8() << 8)); }
  std::uint32_t u32() { return u16() | (static_cast<std::uint32_t>(u16()) << 16); }
  std::uint64_t u64() { return u32() | (static_cast<std::uint64_t>(u32()) << 32); }
  float f32() {
    const std::uint32_t bits = u32();
    float f;
    std::memcpy(&f, &bits, sizeof f);
    return f;
  }
  bool flag() { return (u8() & 1) != 0; }
  // An integer in [lo, hi].
  int in_range(int lo, int hi) { return lo + static_cast<int>(u16() % static_cast<unsigned>(hi - lo + 1)); }
  // A number in [lo, hi] from one byte (256 steps), for parameters that must stay sane.
  double unit_step(double lo, double hi) { return lo + (hi - lo) * u8() / 255.0; }
  // A parameter that is usually sane, sometimes anything a float can hold (NaN, inf, negative):
  // the first byte picks which.
  double parameter(double lo, double hi) {
    const std::uint8_t mode = u8();
    if (mode < 224) return unit_step(lo, hi);
    return static_cast<double>(f32());
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

// A coordinate: mostly on a coarse grid (so vertices coincide, triangles degenerate, faces touch),
// now and then any float the bytes spell.
inline double coordinate(ByteReader& in, bool raw) {
  if (raw) return static_cast<double>(in.f32());
  return static_cast<std::int8_t>(in.u8()) / 16.0;
}

struct MeshArrays {
  std::vector<Vec3> positions;
  std::vector<Triangle> triangles;
};

// Header byte: bit 0 raw float coordinates, bit 1 raw 32-bit indices (else in range modulo the
// vertex count); then the vertex and triangle counts (one byte each, at most the limits), then the
// coordinates and the indices.
inline MeshArrays read_mesh_arrays(ByteReader& in, std::size_t max_vertices, std::size_t max_triangles) {
  const std::uint8_t header = in.u8();
  const bool raw_coordinates = header & 1, raw_indices = header & 2;
  MeshArrays out;
  const std::size_t nv = std::min<std::size_t>(in.u8(), max_vertices);
  const std::size_t nt = std::min<std::size_t>(in.u8(), max_triangles);
  out.positions.resize(nv);
  for (Vec3& p : out.positions) {
    const double x = coordinate(in, raw_coordinates), y = coordinate(in, raw_coordinates);
    p = {x, y, coordinate(in, raw_coordinates)};
  }
  out.triangles.resize(nt);
  for (Triangle& t : out.triangles)
    for (std::uint32_t& i : t) i = raw_indices ? in.u32() : (nv ? in.u8() % static_cast<std::uint32_t>(nv) : in.u8());
  return out;
}

// read_mesh_arrays, then SurfaceMesh's validation (which may throw InvalidInput).
inline SurfaceMesh read_mesh(ByteReader& in, std::size_t max_vertices, std::size_t max_triangles) {
  MeshArrays arrays = read_mesh_arrays(in, max_vertices, max_triangles);
  return SurfaceMesh(std::move(arrays.positions), std::move(arrays.triangles));
}

// Per-corner UVs for a mesh: mostly on a 1/32 grid in [0, 1] (islands, overlaps, zero-area UV
// triangles), sometimes raw floats (NaN, out of the square).
inline std::vector<float> read_uvs(ByteReader& in, std::size_t triangle_count) {
  const bool raw = in.flag();
  std::vector<float> uvs(triangle_count * 6);
  for (float& u : uvs) u = raw ? in.f32() : static_cast<float>(in.u8() % 33) / 32.0f;
  return uvs;
}

// Runs one input: InvalidInput is an answer; any other exception is reported and aborts.
template <class Body>
int run_one(Body&& body) {
  try {
    body();
  } catch (const InvalidInput&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "corrode fuzz: unexpected exception: %s\n", e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "corrode fuzz: unexpected non-standard exception\n");
    std::abort();
  }
  return 0;
}

// A result value that must be finite (outputs the host writes into attributes and images).
inline void require_finite(float value, const char* what) {
  if (!std::isfinite(value)) {
    std::fprintf(stderr, "corrode fuzz: non-finite output in %s\n", what);
    std::abort();
  }
}

}  // namespace corrode::fuzz
