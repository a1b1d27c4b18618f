#include "core/mesh/surface_mesh.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "core/util/errors.h"

namespace corrode {

SurfaceMesh::SurfaceMesh(std::vector<Vec3> positions, std::vector<Triangle> triangles)
    : positions_(std::move(positions)), triangles_(std::move(triangles)) {
  validate();
  build_triangle_geometry();
  build_vertex_rows();
  build_vertex_normals();
}

void SurfaceMesh::validate() const {
  if (positions_.empty()) throw InvalidInput("mesh has no vertices");
  if (triangles_.empty()) throw InvalidInput("mesh has no triangles");
  if (positions_.size() > std::numeric_limits<std::uint32_t>::max())
    throw InvalidInput("mesh has more vertices than 32-bit indices can address");
  for (std::size_t v = 0; v < positions_.size(); ++v) {
    const Vec3& p = positions_[v];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      std::ostringstream message;
      message << "vertex " << v << " has a non-finite coordinate";
      throw InvalidInput(message.str());
    }
    if (std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}) > kMaxCoordinate) {
      std::ostringstream message;
      message << "vertex " << v << " has a coordinate beyond " << kMaxCoordinate << " m";
      throw InvalidInput(message.str());
    }
  }
  const std::size_t n = positions_.size();
  for (std::size_t t = 0; t < triangles_.size(); ++t) {
    for (std::uint32_t index : triangles_[t]) {
      if (index >= n) {
        std::ostringstream message;
        message << "triangle " << t << " refers to vertex " << index << " but the mesh has " << n
                << " vertices";
        throw InvalidInput(message.str());
      }
    }
  }
}

void SurfaceMesh::build_triangle_geometry() {
  const std::size_t m = triangles_.size();
  degenerate_.assign(m, 0);
  areas_.assign(m, 0.0);
  face_normals_.assign(m, Vec3{});
  bounds_min_ = bounds_max_ = positions_[0];
  for (const Vec3& p : positions_) {
    bounds_min_ = {std::min(bounds_min_.x, p.x), std::min(bounds_min_.y, p.y), std::min(bounds_min_.z, p.z)};
    bounds_max_ = {std::max(bounds_max_.x, p.x), std::max(bounds_max_.y, p.y), std::max(bounds_max_.z, p.z)};
  }
  double edge_sum = 0;
  std::size_t edge_count = 0;
  for (std::size_t t = 0; t < m; ++t) {
    const auto [a, b, c] = triangles_[t];
    if (a == b || b == c || a == c) {
      degenerate_[t] = 1;
      continue;
    }
    const Vec3 e1 = positions_[b] - positions_[a];
    const Vec3 e2 = positions_[c] - positions_[a];
    const Vec3 n = cross(e1, e2);
    const double twice_area = length(n);
    // Zero area relative to the edges' own scale, so tiny but well-shaped triangles survive.
    const double scale = std::max({length_squared(e1), length_squared(e2), length_squared(e2 - e1)});
    if (!(twice_area > 1e-12 * scale) || !std::isfinite(twice_area)) {
      degenerate_[t] = 1;
      continue;
    }
    areas_[t] = 0.5 * twice_area;
    face_normals_[t] = n / twice_area;
    edge_sum += length(e1) + length(e2) + length(e2 - e1);
    edge_count += 3;
  }
  mean_edge_length_ = edge_count ? edge_sum / static_cast<double>(edge_count) : 0.0;
}

void SurfaceMesh::build_vertex_rows() {
  const std::size_t n = positions_.size();
  const std::size_t m = triangles_.size();

  // vertex -> triangles, as compressed rows (counting pass, then fill).
  vertex_triangle_start_.assign(n + 1, 0);
  for (std::size_t t = 0; t < m; ++t) {
    if (degenerate_[t]) continue;
    for (std::uint32_t v : triangles_[t]) ++vertex_triangle_start_[v + 1];
  }
  for (std::size_t v = 0; v < n; ++v) vertex_triangle_start_[v + 1] += vertex_triangle_start_[v];
  vertex_triangle_index_.resize(vertex_triangle_start_[n]);
  {
    std::vector<std::size_t> cursor(vertex_triangle_start_.begin(), vertex_triangle_start_.end() - 1);
    for (std::size_t t = 0; t < m; ++t) {
      if (degenerate_[t]) continue;
      for (std::uint32_t v : triangles_[t]) vertex_triangle_index_[cursor[v]++] = static_cast<std::uint32_t>(t);
    }
  }

  // vertex -> neighbours: the other two corners of each incident triangle, sorted and unique.
  // An edge is on the boundary when exactly one triangle uses it; count uses per (v, w) pair.
  neighbour_start_.assign(n + 1, 0);
  boundary_.assign(n, 0);
  std::vector<std::uint32_t> row;
  for (std::size_t v = 0; v < n; ++v) {
    row.clear();
    for (std::uint32_t t : vertex_triangles(v)) {
      for (std::uint32_t w : triangles_[t])
        if (w != v) row.push_back(w);
    }
    std::sort(row.begin(), row.end());
    // Each neighbour appears once per triangle sharing edge (v, w): once means a boundary edge.
    for (std::size_t i = 0; i < row.size();) {
      std::size_t j = i;
      while (j < row.size() && row[j] == row[i]) ++j;
      if (j - i == 1) boundary_[v] = 1;
      i = j;
    }
    row.erase(std::unique(row.begin(), row.end()), row.end());
    neighbour_start_[v + 1] = neighbour_start_[v] + row.size();
    neighbour_index_.insert(neighbour_index_.end(), row.begin(), row.end());
  }
}

void SurfaceMesh::build_vertex_normals() {
  const std::size_t n = positions_.size();
  vertex_normals_.assign(n, Vec3{});
  for (std::size_t v = 0; v < n; ++v) {
    Vec3 sum{};
    for (std::uint32_t t : vertex_triangles(v)) {
      const Triangle& tri = triangles_[t];
      const int corner = tri[0] == v ? 0 : (tri[1] == v ? 1 : 2);
      const Vec3& p = positions_[v];
      const Vec3 a = normalized(positions_[tri[(corner + 1) % 3]] - p);
      const Vec3 b = normalized(positions_[tri[(corner + 2) % 3]] - p);
      const double angle = std::acos(std::clamp(dot(a, b), -1.0, 1.0));
      sum += face_normals_[t] * angle;
    }
    vertex_normals_[v] = normalized(sum);
  }
}

}  // namespace corrode
