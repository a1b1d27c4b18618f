// The tendencies at the surface graph's nodes under each current (seed 000 sect. 4.2: recomputed
// when the current changes; they differ only by the current term, so each is computed once).
// Held in the smaller of two forms, which give the same bits: per node for every current, or,
// when the mesh has well under the graph's node count of vertices (a coarse mesh: the graph
// follows the object's size, not its tessellation), per vertex for every current, interpolated to
// the nodes each time they are asked for, straight into the caller's rows.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "core/fields/environment_fields.h"
#include "core/mesh/surface_mesh.h"
#include "core/seawater/environment/surface_graph.h"
#include "core/seawater/tendency.h"

namespace corrode {

class CurrentTendencies {
 public:
  using TypeArrays = std::array<std::vector<float>, kRustTypeCount>;  // [type - 1][node]
  enum class Form { Smaller, PerNode, PerVertex };

  // `mesh` and `graph` (built on it) must outlive this; `fields` are read here only.
  CurrentTendencies(const SurfaceMesh& mesh, const SurfaceGraph& graph, const EnvironmentFields& fields,
                    const TendencyWeights& weights, Form form = Form::Smaller);

  // One per current of the fields, at least one (without currents the current term is absent).
  std::size_t current_count() const { return count_; }
  bool per_vertex() const { return !per_vertex_.empty(); }

  // Every tendency at the nodes under `current` (< current_count(), else InvalidInput), written
  // into `out` (each row resized to the node count, its storage reused).
  void write(std::size_t current, TypeArrays& out) const;

 private:
  const SurfaceMesh& mesh_;
  const SurfaceGraph& graph_;
  std::size_t count_ = 0;
  std::vector<TypeArrays> per_node_;    // [current], in the per-node form
  std::vector<std::array<VertexRow, kRustTypeCount>> per_vertex_;  // [current], in the per-vertex form
};

}  // namespace corrode
