#include "core/mesh/mesh_arrays.h"

#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <limits>
#include <string>
#include <utility>

#include "core/mesh/mesh_validation.h"
#include "core/util/large_buffer.h"

namespace corrode {

namespace {

constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

struct CheckedPositions {
  std::vector<Vec3> positions;
  std::size_t refused = kNone;  // first position SurfaceMesh would refuse (the pass stops there)
  Vec3 refused_position;
  Vec3 lo, hi;  // bounds, as SurfaceMesh finds them: from the first position on, in order
};

// One pass in vertex order: a std::vector cannot be filled any other way without being
// zero-filled first, and the positions' accessor hands out a std::vector.
template <class C>
CheckedPositions widen(std::span<const C> xyz, bool check) {
  CheckedPositions out;
  const std::size_t n = xyz.size() / 3;
  out.positions.reserve(n);
  large_buffer::advise_huge_pages(out.positions.data(), n * sizeof(Vec3));
  if (n > 0) out.lo = out.hi = {double(xyz[0]), double(xyz[1]), double(xyz[2])};
  for (std::size_t v = 0; v < n; ++v) {
    const Vec3 p{double(xyz[3 * v]), double(xyz[3 * v + 1]), double(xyz[3 * v + 2])};
    if (check && !mesh_validation::position_accepted(p)) {
      out.refused = v;
      out.refused_position = p;
      return out;
    }
    out.positions.push_back(p);
    out.lo = {std::min(out.lo.x, p.x), std::min(out.lo.y, p.y), std::min(out.lo.z, p.z)};
    out.hi = {std::max(out.hi.x, p.x), std::max(out.hi.y, p.y), std::max(out.hi.z, p.z)};
  }
  return out;
}

struct CheckedTriangles {
  std::vector<Triangle> triangles;
  std::size_t out_of_range = kNone;  // first triangle with an index beyond 32 bits (the pass stops)
  std::int64_t bad_index = 0;
  std::size_t refused = kNone;       // first triangle with an index beyond the vertices
};

template <class I>
CheckedTriangles narrow(std::span<const I> indices, std::size_t vertices) {
  CheckedTriangles out;
  const std::size_t m = indices.size() / 3;
  out.triangles.reserve(m);
  large_buffer::advise_huge_pages(out.triangles.data(), m * sizeof(Triangle));
  for (std::size_t t = 0; t < m; ++t) {
    Triangle tri;
    for (std::size_t k = 0; k < 3; ++k) {
      const I index = indices[3 * t + k];
      if (index < 0 || static_cast<std::int64_t>(index) > std::numeric_limits<std::uint32_t>::max()) {
        out.out_of_range = t;
        out.bad_index = static_cast<std::int64_t>(index);
        return out;
      }
      tri[k] = static_cast<std::uint32_t>(index);
    }
    if (out.refused == kNone && !mesh_validation::triangle_accepted(tri, vertices)) out.refused = t;
    out.triangles.push_back(tri);
  }
  return out;
}

[[noreturn]] void refuse_index(const CheckedTriangles& t) {
  throw IndexOutOfRange("triangle " + std::to_string(t.out_of_range) + " has index " +
                        std::to_string(t.bad_index) + " out of range");
}

}  // namespace

// The one way in to SurfaceMesh's constructor that does not validate again.
struct FlatArrayIngest {
  template <class C, class I>
  static SurfaceMesh build(std::span<const C> xyz, std::span<const I> indices) {
    const std::size_t n = xyz.size() / 3;
    CheckedPositions p;
    CheckedTriangles t;
    tbb::parallel_invoke([&] { p = widen(xyz, true); }, [&] { t = narrow(indices, n); });
    // In the order SurfaceMesh's own checks come, after the index range of the conversion.
    if (t.out_of_range != kNone) refuse_index(t);
    mesh_validation::check_counts(n, t.triangles.size());
    if (p.refused != kNone) mesh_validation::refuse_position(p.refused, p.refused_position);
    if (t.refused != kNone) mesh_validation::refuse_triangle(t.refused, t.triangles[t.refused], n);
    return SurfaceMesh(std::move(p.positions), std::move(t.triangles), p.lo, p.hi);
  }
};

std::vector<Vec3> positions_from_flat(std::span<const float> xyz) {
  return widen(xyz, false).positions;
}
std::vector<Vec3> positions_from_flat(std::span<const double> xyz) {
  return widen(xyz, false).positions;
}

std::vector<Triangle> triangles_from_flat(std::span<const std::int32_t> indices) {
  CheckedTriangles t = narrow(indices, kNone);
  if (t.out_of_range != kNone) refuse_index(t);
  return std::move(t.triangles);
}
std::vector<Triangle> triangles_from_flat(std::span<const std::int64_t> indices) {
  CheckedTriangles t = narrow(indices, kNone);
  if (t.out_of_range != kNone) refuse_index(t);
  return std::move(t.triangles);
}

SurfaceMesh mesh_from_flat_arrays(std::span<const float> xyz, std::span<const std::int32_t> indices) {
  return FlatArrayIngest::build(xyz, indices);
}
SurfaceMesh mesh_from_flat_arrays(std::span<const float> xyz, std::span<const std::int64_t> indices) {
  return FlatArrayIngest::build(xyz, indices);
}
SurfaceMesh mesh_from_flat_arrays(std::span<const double> xyz, std::span<const std::int32_t> indices) {
  return FlatArrayIngest::build(xyz, indices);
}
SurfaceMesh mesh_from_flat_arrays(std::span<const double> xyz, std::span<const std::int64_t> indices) {
  return FlatArrayIngest::build(xyz, indices);
}

}  // namespace corrode
