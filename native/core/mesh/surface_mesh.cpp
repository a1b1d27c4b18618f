#include "core/mesh/surface_mesh.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <span>
#include <utility>

#include "core/math/angle_from_cosine.h"
#include "core/mesh/mesh_validation.h"
#include "core/util/parallel.h"

namespace corrode {

namespace {

// Elements per parallel task. Every pass computes each element from the arrays alone, so the
// split never changes a result; the bounds combine their blocks in order (see bounds_of).
constexpr std::size_t kGrain = 4096;
// A vertex's corners whose angles are computed together (most vertices have 4 to 8).
constexpr std::size_t kCornersAtOnce = 16;

Vec3 min3(const Vec3& a, const Vec3& b) {
  return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)};
}
Vec3 max3(const Vec3& a, const Vec3& b) {
  return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)};
}

}  // namespace

SurfaceMesh::SurfaceMesh(std::vector<Vec3> positions, std::vector<Triangle> triangles)
    : positions_(std::move(positions)), triangles_(std::move(triangles)) {
  validate_and_bound();
  build();
}

SurfaceMesh::SurfaceMesh(std::vector<Vec3> positions, std::vector<Triangle> triangles,
                         const Vec3& bounds_min, const Vec3& bounds_max)
    : positions_(std::move(positions)),
      triangles_(std::move(triangles)),
      bounds_min_(bounds_min),
      bounds_max_(bounds_max) {
  build();
}

void SurfaceMesh::validate_and_bound() {
  const std::size_t n = positions_.size(), m = triangles_.size();
  mesh_validation::check_counts(n, m);
  // Per block of positions: all accepted, and the block's bounds. std::min / std::max keep the
  // first of equal values (-0 before 0), so combining the blocks in order gives exactly the
  // bounds of one pass from the first position.
  const std::size_t blocks = (n + kGrain - 1) / kGrain;
  struct Block {
    bool accepted;
    Vec3 lo, hi;
  };
  std::vector<Block> block(blocks);
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t b) {
    const std::size_t begin = b * kGrain, end = std::min(n, begin + kGrain);
    Block out{true, positions_[begin], positions_[begin]};
    for (std::size_t v = begin; v < end; ++v) {
      const Vec3& p = positions_[v];
      out.accepted = out.accepted && mesh_validation::position_accepted(p);
      out.lo = min3(out.lo, p);
      out.hi = max3(out.hi, p);
    }
    block[b] = out;
  });
  bounds_min_ = bounds_max_ = positions_[0];
  for (const Block& b : block) {
    if (!b.accepted) {
      for (std::size_t v = 0; v < n; ++v)
        if (!mesh_validation::position_accepted(positions_[v]))
          mesh_validation::refuse_position(v, positions_[v]);
    }
    bounds_min_ = min3(bounds_min_, b.lo);
    bounds_max_ = max3(bounds_max_, b.hi);
  }
  std::atomic<bool> triangles_accepted{true};
  parallel_blocks(m, kGrain, [&](std::size_t begin, std::size_t end) {
    bool accepted = true;
    for (std::size_t t = begin; t < end; ++t)
      accepted = accepted && mesh_validation::triangle_accepted(triangles_[t], n);
    if (!accepted) triangles_accepted.store(false, std::memory_order_relaxed);
  });
  if (!triangles_accepted.load()) {
    for (std::size_t t = 0; t < m; ++t)
      if (!mesh_validation::triangle_accepted(triangles_[t], n))
        mesh_validation::refuse_triangle(t, triangles_[t], n);
  }
}

void SurfaceMesh::build() {
  // Every array at its final size (or a bound of it) in one block; see mesh_storage.h.
  const std::size_t n = positions_.size(), m = triangles_.size();
  using S = MeshStorage;
  storage_ = std::make_shared<MeshStorage>(
      S::bytes_for<std::uint8_t>(m) + S::bytes_for<double>(m) + S::bytes_for<Vec3>(m) +
      S::bytes_for<std::size_t>(n + 1) + S::bytes_for<std::uint32_t>(3 * m) +
      S::bytes_for<Vec3>(n) + S::bytes_for<std::uint8_t>(n) + S::bytes_for<std::size_t>(n + 1) +
      S::bytes_for<std::uint32_t>(6 * m));
  degenerate_ = storage_->take<std::uint8_t>(m);
  areas_ = storage_->take<double>(m);
  face_normals_ = storage_->take<Vec3>(m);
  vertex_triangle_start_ = storage_->take<std::size_t>(n + 1);
  vertex_triangle_index_ = storage_->take<std::uint32_t>(3 * m);  // trimmed to its rows' total
  vertex_normals_ = storage_->take<Vec3>(n);
  boundary_ = storage_->take<std::uint8_t>(n);
  neighbour_start_ = storage_->take<std::size_t>(n + 1);
  // At most two neighbours per incident triangle, 3 corners per triangle.
  room_ = storage_->take<std::uint32_t>(6 * m);
  // The triangles' edge sums are made and summed before any row is gathered, so they take the
  // room's first bytes (8 of its 24 per triangle): 8 MB fewer fresh pages on the 1M torus.
  static_assert(sizeof(double) <= 6 * sizeof(std::uint32_t));
  edge_sums_ = {reinterpret_cast<double*>(room_.data()), m};
  build_triangle_geometry();
  build_vertex_triangles();
  build_vertex_normals_and_neighbours();
}

void SurfaceMesh::build_triangle_geometry() {
  const std::size_t m = triangles_.size();
  // Each triangle's edge lengths go to edge_sums_, summed afterwards in triangle order: the mean
  // is then the same to the last bit however the triangles were shared among threads.
  const MeshArray<double> edge_sums = edge_sums_;
  parallel_blocks(m, kGrain, [&](std::size_t begin, std::size_t end) {
    for (std::size_t t = begin; t < end; ++t) {
      degenerate_[t] = 1;
      areas_[t] = 0.0;
      face_normals_[t] = Vec3{};
      edge_sums[t] = 0.0;
      const auto [a, b, c] = triangles_[t];
      if (a == b || b == c || a == c) continue;
      const Vec3 e1 = positions_[b] - positions_[a];
      const Vec3 e2 = positions_[c] - positions_[a];
      // Below 2^-500 the squares in length() go subnormal and lose their bits, so the normal of
      // a triangle some 1e-80 m across would not be a unit vector: its cross product is measured
      // scaled up by an exact power of two (a factor of 1, and the same bits, for every other).
      const Vec3 cross_product = cross(e1, e2);
      const double largest =
          std::max({std::abs(cross_product.x), std::abs(cross_product.y), std::abs(cross_product.z)});
      const double up = largest < 0x1p-500 ? 0x1p600 : 1.0;
      const Vec3 n = cross_product * up;
      const double scaled_twice_area = length(n);
      const double twice_area = scaled_twice_area / up;
      // Zero area relative to the edges' own scale, so tiny but well-shaped triangles survive.
      const double scale = std::max({length_squared(e1), length_squared(e2), length_squared(e2 - e1)});
      if (!(twice_area > 1e-12 * scale) || !std::isfinite(twice_area)) continue;
      degenerate_[t] = 0;
      areas_[t] = 0.5 * twice_area;
      face_normals_[t] = n / scaled_twice_area;
      edge_sums[t] = length(e1) + length(e2) + length(e2 - e1);
    }
  });
  double edge_sum = 0;
  std::size_t edge_count = 0;
  for (std::size_t t = 0; t < m; ++t) {
    if (degenerate_[t]) continue;
    edge_sum += edge_sums[t];
    edge_count += 3;
  }
  mean_edge_length_ = edge_count ? edge_sum / static_cast<double>(edge_count) : 0.0;
}

void SurfaceMesh::build_vertex_triangles() {
  // vertex -> non-degenerate triangles as compressed rows, each row in ascending triangle order
  // (the order the normals and curvature sum in). One serial counting pass and one filling pass:
  // start[v + 1] first counts v's triangles, then holds where v's row begins and serves as its
  // cursor, ending where the row ends, which is where v + 1's begins.
  const std::size_t n = positions_.size(), m = triangles_.size();
  std::size_t* start = vertex_triangle_start_.data();
  std::fill(start, start + n + 1, std::size_t{0});
  for (std::size_t t = 0; t < m; ++t) {
    if (degenerate_[t]) continue;
    for (std::uint32_t v : triangles_[t]) ++start[v + 1];
  }
  std::size_t total = 0;
  for (std::size_t v = 0; v < n; ++v) total += std::exchange(start[v + 1], total);
  vertex_triangle_index_ = {vertex_triangle_index_.data(), total};
  std::uint32_t* index = vertex_triangle_index_.data();
  for (std::size_t t = 0; t < m; ++t) {
    if (degenerate_[t]) continue;
    for (std::uint32_t v : triangles_[t]) index[start[v + 1]++] = static_cast<std::uint32_t>(t);
  }
}

void SurfaceMesh::build_vertex_normals_and_neighbours() {
  const std::size_t n = positions_.size();
  // A vertex's neighbours are gathered, sorted and made unique in room_ at twice its triangle
  // row's offset, then packed at the head of room_ once the rows' lengths are known.
  parallel_blocks(n, kGrain, [&](std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v < end; ++v) {
      // Angle-weighted normal, summed in the row's (ascending triangle) order; the corners'
      // angles a few at a time (angles_between), the sum still one corner after the other.
      Vec3 sum{};
      std::uint32_t* row = room_.data() + 2 * vertex_triangle_start_[v];
      std::size_t size = 0;
      const std::span<const std::uint32_t> fan = vertex_triangles(v);
      const Vec3& p = positions_[v];
      for (std::size_t first = 0; first < fan.size(); first += kCornersAtOnce) {
        const int count = static_cast<int>(std::min(kCornersAtOnce, fan.size() - first));
        double edges[6][kCornersAtOnce], angles[kCornersAtOnce];  // a and b, coordinate by coordinate
        for (int k = 0; k < count; ++k) {
          const Triangle& tri = triangles_[fan[first + static_cast<std::size_t>(k)]];
          const int corner = tri[0] == v ? 0 : (tri[1] == v ? 1 : 2);
          const Vec3 a = positions_[tri[(corner + 1) % 3]] - p;
          const Vec3 b = positions_[tri[(corner + 2) % 3]] - p;
          edges[0][k] = a.x, edges[1][k] = a.y, edges[2][k] = a.z;
          edges[3][k] = b.x, edges[4][k] = b.y, edges[5][k] = b.z;
          for (std::uint32_t w : tri)
            if (w != v) row[size++] = w;
        }
        angles_between({edges[0], edges[1], edges[2], edges[3], edges[4], edges[5]}, count, angles);
        for (int k = 0; k < count; ++k) sum += face_normals_[fan[first + static_cast<std::size_t>(k)]] * angles[k];
      }
      vertex_normals_[v] = normalized(sum);
      // Each neighbour appears once per triangle sharing edge (v, w): once means a boundary edge.
      std::sort(row, row + size);
      bool boundary = false;
      for (std::size_t i = 0; i < size;) {
        std::size_t j = i;
        while (j < size && row[j] == row[i]) ++j;
        if (j - i == 1) boundary = true;
        i = j;
      }
      boundary_[v] = boundary ? 1 : 0;
      neighbour_start_[v + 1] = static_cast<std::size_t>(std::unique(row, row + size) - row);
    }
  });
  neighbour_start_[0] = 0;
  for (std::size_t v = 0; v < n; ++v) neighbour_start_[v + 1] += neighbour_start_[v];
  // In vertex order a row never moves right (a row is at most as long as its room) nor onto a
  // later row not yet moved, so the packing is done in place.
  for (std::size_t v = 0; v < n; ++v) {
    const std::size_t size = neighbour_start_[v + 1] - neighbour_start_[v];
    std::memmove(room_.data() + neighbour_start_[v], room_.data() + 2 * vertex_triangle_start_[v],
                 size * sizeof(std::uint32_t));
  }
  neighbour_index_ = {room_.data(), neighbour_start_[n]};
}

}  // namespace corrode
