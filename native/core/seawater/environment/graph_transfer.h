// From the surface graph's nodes back to the host mesh's vertices (the other direction, vertex
// fields to nodes, is SurfaceGraph::vertices_to_nodes). Rust grows on the graph (surface_graph.h);
// the host stores results per vertex, so every vertex reads the nodes around it on its own side.
//
// Precomputed once per (mesh, graph) and then applied to any number of fields:
//   smooth:  weights (1 - (d/R)^2)^2 over the same-side nodes within R = radius_factor * h,
//            normalised; for densities and tendencies. A convex combination, so values stay in
//            the nodes' range (densities in [0, 1] stay there). The error is first order in h
//            (the weighted centre of the few nodes in the ball is off the vertex); R = 2 h, about
//            7 nodes, halves the worst error of R = 1.5 h on a smooth field. A vertex with no node
//            within R (possible only near gaps and feature edges) takes its nearest node.
//   nearest: the value of the nearest same-side node; for rusted flags, rust types, ages.
// Same side: dot(vertex normal, node normal) > the graph's min_normal_dot, so a vertex on one face
// of a thin plate never reads the other face. Vertices without a normal skip the test.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/mesh/surface_mesh.h"
#include "core/seawater/environment/surface_graph.h"
#include "core/util/errors.h"

namespace corrode {

class NodeToVertexTransfer {
 public:
  // `radius_factor` in [0.5, 4], default 2. Throws InvalidInput otherwise, for an empty graph or
  // for a graph not built on `mesh`.
  NodeToVertexTransfer(const SurfaceMesh& mesh, const SurfaceGraph& graph,
                       double radius_factor = 2.0);
  // The same to other points of the mesh's surface (a map's texel centres) with their normals
  // (zero: no same-side test), read as "vertices".
  NodeToVertexTransfer(const SurfaceMesh& mesh, const SurfaceGraph& graph, std::span<const Vec3> points,
                       std::span<const Vec3> normals, double radius_factor);

  std::size_t vertex_count() const { return nearest_.size(); }
  std::size_t node_count() const { return node_count_; }

  // Per-vertex weighted average of per-node values.
  std::vector<float> smooth(std::span<const float> node_values) const;

  // Per-vertex value of the nearest same-side node.
  template <class T>
  std::vector<T> nearest(std::span<const T> node_values) const {
    check_size(node_values.size());
    std::vector<T> out(nearest_.size());
    for (std::size_t v = 0; v < nearest_.size(); ++v) out[v] = node_values[nearest_[v]];
    return out;
  }
  // The node each vertex reads in `nearest`.
  const std::vector<std::uint32_t>& nearest_node() const { return nearest_; }

 private:
  void check_size(std::size_t n) const {
    if (n != node_count_)
      throw InvalidInput("graph transfer: " + std::to_string(n) + " values for " +
                         std::to_string(node_count_) + " nodes");
  }

  std::size_t node_count_ = 0;
  std::vector<std::uint32_t> nearest_;
  // Smooth weights as compressed rows: vertex v averages node[start[v] .. start[v + 1]).
  std::vector<std::size_t> start_;
  std::vector<std::uint32_t> node_;
  std::vector<float> weight_;
};

}  // namespace corrode
