// SurfaceGraph: the surface sampled evenly at a physical spacing h, with edges between nearby
// samples on the same side of the surface. The seawater L-system (seed 000 sect. 5) spreads rust
// "along the edges connected to these vertices", one hop per derivation step; run on the host's
// own vertices, the speed and shape of the rust would follow the tessellation. On this graph a hop
// is about h whatever the input mesh.
//
// Sampling: dart throwing with a fixed candidate set. Candidates are drawn area-weighted on the
// triangles (`candidate_density` per h^2, a Poisson process on the surface, so independent of
// how the surface is cut into triangles), visited in the order of a random key, and accepted
// unless an accepted sample it is linked to (below) lies closer than h. The result is a nearly
// maximal Poisson-disk set: nearest neighbours between h and ~1.5 h, about 0.6 nodes per h^2.
// Every random number is a hash of (seed, stream, index) and acceptance is a sequential pass, so
// the graph is the same for any thread count.
//
// Linked (both for blocking during sampling and for edges): nodes i, j with
//   dot(n_i, n_j) > min_normal_dot          (same side: the two faces of a thin plate, or facing
//                                            walls of a slot, have opposite normals), and
//   |dot(d, n_i)|, |dot(d, n_j)| < max_offset_cos * |d|, d = p_j - p_i
//                                           (the offset runs along the surface, not across a gap
//                                            to a parallel surface stacked above).
// Normals are the sample triangles' face normals, read from the mesh (the graph keeps only each
// node's triangle: a node takes 52 bytes and its edges, not 84). Edges join linked nodes closer than
// edge_radius * h (mean degree about 6 at the default 1.9); a node left without one is joined to
// its nearest linked node within 2.5 h. Features thinner than h (wires, thin tubes) are
// resolved only as well as h allows.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/math/vec3.h"
#include "core/mesh/surface_mesh.h"

namespace corrode {

struct SurfaceGraphSettings {
  // Node spacing h in metres (minimum distance between linked nodes). 0: the mesh's bounding
  // diagonal times `diagonal_fraction`.
  double spacing = 0.0;
  // Default spacing as a fraction of the bounding diagonal (1/200).
  double diagonal_fraction = 1.0 / 200.0;
  // Edges join linked nodes closer than edge_radius * h; in [1, 4]. Default 1.9 (mean degree ~6).
  double edge_radius = 1.9;
  // Candidates per h^2 of area; more gives a closer-to-maximal sampling. In (0, 100], default 12.
  double candidate_density = 12.0;
  // Same-side test: dot of the two normals must exceed this, in [-1, 1). Default -0.5 (120°):
  // keeps right-angled edges of boxes joined, separates opposite faces.
  double min_normal_dot = -0.5;
  // Tangential-offset test, in (0, 1]. Default 0.8 (offset within ~53° of each tangent plane).
  double max_offset_cos = 0.8;
  // Seed of the candidate positions and order.
  std::uint64_t seed = 0;
};

class SurfaceGraph {
 public:
  // Samples `mesh` (kept by nobody: the graph copies what it needs). Throws InvalidInput for bad
  // settings, a mesh without area, or a spacing so small the sampling would exceed memory.
  explicit SurfaceGraph(const SurfaceMesh& mesh, const SurfaceGraphSettings& settings = {});

  std::size_t node_count() const { return positions_.size(); }
  // h in metres.
  double spacing() const { return spacing_; }

  // Per node: position (metres), the mesh triangle it lies on, and its barycentric coordinates
  // there (weights of the triangle's vertices 0, 1, 2; the first is 1 minus the other two).
  const std::vector<Vec3>& positions() const { return positions_; }
  const std::vector<std::uint32_t>& triangles() const { return triangles_; }
  std::array<double, 3> barycentric(std::size_t i) const {
    const auto& b = barycentric_[i];
    return {1 - b[0] - b[1], b[0], b[1]};
  }
  // Per node, the unit normal of its triangle in `mesh` (the mesh the graph was built on, else
  // InvalidInput).
  std::vector<Vec3> normals(const SurfaceMesh& mesh) const;
  // Throws InvalidInput unless `mesh` has the vertex and triangle counts of the one the graph was
  // built on (its triangle indices then name triangles of `mesh`).
  void check_mesh(const SurfaceMesh& mesh) const;

  // Neighbours of node i, ascending, no duplicates, symmetric.
  std::span<const std::uint32_t> neighbours(std::size_t i) const {
    return {neighbour_index_.data() + neighbour_start_[i],
            neighbour_index_.data() + neighbour_start_[i + 1]};
  }
  // The same as compressed rows: neighbours of i are index[start[i] .. start[i + 1]).
  const std::vector<std::size_t>& neighbour_start() const { return neighbour_start_; }
  const std::vector<std::uint32_t>& neighbour_index() const { return neighbour_index_; }
  double mean_degree() const;

  // True when nodes i and j pass the linked test above; `mesh` is the one the graph was built on.
  bool linked(const SurfaceMesh& mesh, std::size_t i, std::size_t j) const;

  // A per-vertex field of `mesh` (the mesh the graph was built on) at every node, interpolated
  // barycentrically in the node's triangle. Throws InvalidInput on a size mismatch.
  std::vector<float> vertices_to_nodes(const SurfaceMesh& mesh, std::span<const float> field) const;
  // The same into `out` (resized to node_count(), its storage reused).
  void vertices_to_nodes(const SurfaceMesh& mesh, std::span<const float> field, std::vector<float>& out) const;

  const SurfaceGraphSettings& settings() const { return settings_; }

 private:
  void sample(const SurfaceMesh& mesh);
  void connect(const SurfaceMesh& mesh);
  // linked() without the check of the mesh, for the constructor's own mesh.
  bool nodes_linked(const SurfaceMesh& mesh, std::size_t i, std::size_t j) const;

  SurfaceGraphSettings settings_;
  double spacing_ = 0.0;
  std::size_t mesh_vertices_ = 0, mesh_triangles_ = 0;
  std::vector<Vec3> positions_;
  std::vector<std::uint32_t> triangles_;
  std::vector<std::array<double, 2>> barycentric_;  // weights of the triangle's vertices 1 and 2
  std::vector<std::size_t> neighbour_start_;
  std::vector<std::uint32_t> neighbour_index_;
};

// Whether samples at p (normal n) and q (normal m) are linked under `settings` (see above).
bool surface_samples_linked(const Vec3& p, const Vec3& n, const Vec3& q, const Vec3& m,
                            const SurfaceGraphSettings& settings);

}  // namespace corrode
