#include "core/seawater/environment/graph_transfer.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "core/seawater/environment/point_grid.h"

namespace corrode {

NodeToVertexTransfer::NodeToVertexTransfer(const SurfaceMesh& mesh, const SurfaceGraph& graph,
                                           double radius_factor)
    : NodeToVertexTransfer(mesh, graph, mesh.positions(), mesh.vertex_normals(), radius_factor) {}

NodeToVertexTransfer::NodeToVertexTransfer(const SurfaceMesh& mesh, const SurfaceGraph& graph,
                                           std::span<const Vec3> points, std::span<const Vec3> normals,
                                           double radius_factor)
    : node_count_(graph.node_count()) {
  if (points.size() != normals.size()) throw InvalidInput("graph transfer: one normal per point");
  if (!(radius_factor >= 0.5 && radius_factor <= 4))
    throw InvalidInput("graph transfer: radius_factor must lie in [0.5, 4]");
  if (graph.node_count() == 0) throw InvalidInput("graph transfer: the graph has no nodes");
  graph.check_mesh(mesh);
  const double radius = radius_factor * graph.spacing();
  const double min_dot = graph.settings().min_normal_dot;
  const auto& positions = graph.positions();
  const auto& node_triangles = graph.triangles();  // a node's normal is its triangle's
  const Vec3 pad(radius, radius, radius);
  PointGrid grid(mesh.bounds_min() - pad, mesh.bounds_max() + pad, graph.spacing());
  grid.reserve(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i)
    grid.insert(static_cast<std::uint32_t>(i), positions[i]);
  const double far = 2 * mesh.bounding_diagonal() + 4 * radius;

  const std::size_t nv = points.size();
  nearest_.assign(nv, 0);
  // Each vertex's smooth row is found twice, once to count it and once to fill it in place, so
  // the rows are never held apart from the compressed arrays.
  const auto for_each_vertex = [&](auto&& visit) {
    tbb::parallel_for(std::size_t{0}, nv, [&](std::size_t v) {
      const Vec3& p = points[v];
      const Vec3& n = normals[v];
      const bool has_normal = length_squared(n) > 0;
      const auto same_side = [&](std::uint32_t i) { return !has_normal || dot(n, mesh.triangle_normal(node_triangles[i])) > min_dot; };
      // Calls add(node, weight) for the row's nodes in a fixed order; returns their count.
      const auto smooth_row = [&](auto&& add) {
        std::size_t count = 0;
        grid.for_each_near(p, radius, [&](std::uint32_t i) {
          if (!same_side(i)) return;
          const double x = length(positions[i] - p) / radius;
          if (x >= 1) return;
          add(i, (1 - x * x) * (1 - x * x));
          ++count;
        });
        return count;
      };
      visit(v, p, same_side, smooth_row);
    });
  };

  start_.assign(nv + 1, 0);
  for_each_vertex([&](std::size_t v, const Vec3& p, const auto& same_side, const auto& smooth_row) {
    // Nearest same-side node, widening the search until one is found (ties: lower index).
    auto nearest_within = [&](double r, bool side) {
      double best = std::numeric_limits<double>::infinity();
      std::uint32_t best_i = std::numeric_limits<std::uint32_t>::max();
      grid.for_each_near(p, r, [&](std::uint32_t i) {
        if (side && !same_side(i)) return;
        const double d = length(positions[i] - p);
        if (d < best || (d == best && i < best_i)) {
          best = d;
          best_i = i;
        }
      });
      return best_i;
    };
    std::uint32_t best = std::numeric_limits<std::uint32_t>::max();
    for (double r = radius; best == std::numeric_limits<std::uint32_t>::max() && r < 2 * far; r *= 2)
      best = nearest_within(r, true);
    if (best == std::numeric_limits<std::uint32_t>::max()) best = nearest_within(far, false);
    nearest_[v] = best;
    start_[v + 1] = std::max<std::size_t>(1, smooth_row([](std::uint32_t, double) {}));
  });
  for (std::size_t v = 0; v < nv; ++v) start_[v + 1] += start_[v];
  node_.resize(start_[nv]);
  weight_.resize(start_[nv]);
  for_each_vertex([&](std::size_t v, const Vec3&, const auto&, const auto& smooth_row) {
    std::size_t at = start_[v];
    double total = 0;
    const std::size_t count = smooth_row([&](std::uint32_t i, double w) {
      node_[at] = i;
      weight_[at++] = static_cast<float>(w);
      total += w;
    });
    if (count == 0) {
      node_[at] = nearest_[v];
      weight_[at] = 1.f;
    } else {
      for (std::size_t k = start_[v]; k < start_[v + 1]; ++k)
        weight_[k] = static_cast<float>(weight_[k] / total);
    }
  });
}

std::vector<float> NodeToVertexTransfer::smooth(std::span<const float> node_values) const {
  check_size(node_values.size());
  std::vector<float> out(nearest_.size());
  for (std::size_t v = 0; v < nearest_.size(); ++v) {
    double sum = 0;
    for (std::size_t k = start_[v]; k < start_[v + 1]; ++k)
      sum += static_cast<double>(weight_[k]) * node_values[node_[k]];
    out[v] = static_cast<float>(sum);
  }
  return out;
}

}  // namespace corrode
