// SurfaceMesh: a validated triangle mesh (world-space positions in metres) with the connectivity
// the field and model code needs.
//
// Connectivity is kept as compressed rows (vertex -> incident triangles, vertex -> neighbour
// vertices) built from the arrays, rather than in a half-edge structure: Blender meshes are often
// non-manifold (three faces on an edge, bow-tie vertices, mixed winding), which a half-edge mesh
// cannot hold without splitting vertices, and splitting would break the one-to-one map between
// the host's vertices and the results. OpenMesh reads and writes mesh files (native/cli).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "core/math/vec3.h"
#include "core/mesh/mesh_storage.h"

namespace corrode {

using Triangle = std::array<std::uint32_t, 3>;

class SurfaceMesh {
 public:
  // Largest coordinate magnitude accepted, metres. Ray queries run in float32 and Embree takes
  // only rays whose origin lies within 1.8e18 (it asserts, or drops them, beyond).
  static constexpr double kMaxCoordinate = 1e15;

  // Takes the arrays and validates them: at least one vertex and one triangle, finite
  // coordinates no larger than kMaxCoordinate, indices in range. Throws InvalidInput with a
  // message naming the first bad item.
  // Triangles that repeat a vertex or have zero area are kept (indices stay aligned with the
  // host's) but flagged degenerate and skipped by every geometric operator.
  SurfaceMesh(std::vector<Vec3> positions, std::vector<Triangle> triangles);

  std::size_t vertex_count() const { return positions_.size(); }
  std::size_t triangle_count() const { return triangles_.size(); }
  const std::vector<Vec3>& positions() const { return positions_; }
  const std::vector<Triangle>& triangles() const { return triangles_; }
  const Vec3& position(std::size_t v) const { return positions_[v]; }
  const Triangle& triangle(std::size_t t) const { return triangles_[t]; }

  // True for triangles skipped by geometric operators (repeated vertex or zero area).
  bool is_degenerate(std::size_t t) const { return degenerate_[t] != 0; }
  // Triangle area in m^2 (0 for degenerate triangles).
  double triangle_area(std::size_t t) const { return areas_[t]; }
  // Unit face normal from the winding (zero for degenerate triangles).
  const Vec3& triangle_normal(std::size_t t) const { return face_normals_[t]; }

  // Non-degenerate triangles around v, in no particular order.
  std::span<const std::uint32_t> vertex_triangles(std::size_t v) const {
    return {vertex_triangle_index_.data() + vertex_triangle_start_[v],
            vertex_triangle_index_.data() + vertex_triangle_start_[v + 1]};
  }
  // Vertices sharing a non-degenerate triangle edge with v, sorted ascending, no duplicates.
  std::span<const std::uint32_t> vertex_neighbours(std::size_t v) const {
    return {neighbour_index_.data() + neighbour_start_[v],
            neighbour_index_.data() + neighbour_start_[v + 1]};
  }
  // Angle-weighted unit vertex normal (Thürmer & Wüthrich); zero for isolated vertices.
  const Vec3& vertex_normal(std::size_t v) const { return vertex_normals_[v]; }
  std::span<const Vec3> vertex_normals() const { return vertex_normals_.view(); }
  // True when v lies on an edge used by exactly one non-degenerate triangle.
  bool is_boundary_vertex(std::size_t v) const { return boundary_[v] != 0; }

  Vec3 bounds_min() const { return bounds_min_; }
  Vec3 bounds_max() const { return bounds_max_; }
  // Length of the bounding box diagonal in metres: the mesh's natural scale for defaults.
  double bounding_diagonal() const { return length(bounds_max_ - bounds_min_); }
  // Mean length of the non-degenerate triangles' edges: the tessellation's scale.
  double mean_edge_length() const { return mean_edge_length_; }

 private:
  // mesh_from_flat_arrays (mesh_arrays.cpp) checks the host's arrays while it converts them and
  // finds their bounds on the way; it builds through the constructor below, which skips validate().
  friend struct FlatArrayIngest;
  SurfaceMesh(std::vector<Vec3> positions, std::vector<Triangle> triangles, const Vec3& bounds_min,
              const Vec3& bounds_max);

  // Checks the arrays as the constructor's comment says and finds the bounds, in parallel.
  void validate_and_bound();
  // Everything derived from the checked arrays, in parallel where it pays.
  void build();
  void build_triangle_geometry();
  void build_vertex_triangles();
  void build_vertex_normals_and_neighbours();

  std::vector<Vec3> positions_;
  std::vector<Triangle> triangles_;
  // The derived arrays below are views into storage_ (shared by copies: they never change).
  std::shared_ptr<MeshStorage> storage_;
  MeshArray<std::uint8_t> degenerate_;
  MeshArray<double> areas_;
  MeshArray<Vec3> face_normals_;
  MeshArray<std::size_t> vertex_triangle_start_;
  MeshArray<std::uint32_t> vertex_triangle_index_;
  MeshArray<std::size_t> neighbour_start_;
  MeshArray<std::uint32_t> neighbour_index_;
  MeshArray<Vec3> vertex_normals_;
  MeshArray<std::uint8_t> boundary_;
  MeshArray<double> edge_sums_;      // per triangle, for mean_edge_length_ (build only, in room_)
  MeshArray<std::uint32_t> room_;    // neighbour rows gathered, then packed at its head (build only)
  Vec3 bounds_min_, bounds_max_;
  double mean_edge_length_ = 0;
};

}  // namespace corrode
