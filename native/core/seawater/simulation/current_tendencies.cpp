#include "core/seawater/simulation/current_tendencies.h"

#include <algorithm>
#include <string>

#include "core/util/errors.h"

namespace corrode {

CurrentTendencies::CurrentTendencies(const SurfaceMesh& mesh, const SurfaceGraph& graph,
                                     const EnvironmentFields& fields, const TendencyWeights& weights, Form form)
    : mesh_(mesh), graph_(graph), count_(std::max<std::size_t>(1, fields.current.size())) {
  // Per vertex, the currents take 18 floats a vertex and the current in force 6 a node, against
  // 18 a node for every current per node.
  if (form == Form::Smaller)
    form = 3 * mesh.vertex_count() < 2 * graph.node_count() ? Form::PerVertex : Form::PerNode;
  if (form == Form::PerVertex)
    per_vertex_.resize(count_);
  else
    per_node_.resize(count_);
  // Per node, one set of vertex rows serves every current in turn (on the 1M torus 12 MB of
  // fresh pages a current, which the kernel zeroes at some 2 ns a vertex).
  std::array<VertexRow, kRustTypeCount> scratch;
  for (std::size_t c = 0; c < count_; ++c) {
    auto& per_vertex = form == Form::PerVertex ? per_vertex_[c] : scratch;
    tendencies(fields, c, weights, per_vertex);
    if (form == Form::PerNode)
      for (std::size_t t = 0; t < kRustTypeCount; ++t) per_node_[c][t] = graph.vertices_to_nodes(mesh, per_vertex[t]);
  }
}

void CurrentTendencies::write(std::size_t current, TypeArrays& out) const {
  if (current >= count_)
    throw InvalidInput("current tendencies: current " + std::to_string(current) + " of " + std::to_string(count_));
  for (std::size_t t = 0; t < kRustTypeCount; ++t) {
    if (per_node_.empty())
      graph_.vertices_to_nodes(mesh_, per_vertex_[current][t], out[t]);
    else
      out[t].assign(per_node_[current][t].begin(), per_node_[current][t].end());
  }
}

}  // namespace corrode
