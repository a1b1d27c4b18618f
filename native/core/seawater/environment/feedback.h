// The tendency feedback of seed 000 sect. 4.2 (Fig. 9, Fig. 14): rust consumes the metallic ions
// and electrons around it, so every new rusty node at p of type t lowers T_t(p) by a threshold
// `strength` and T_t(q) of the nodes around it by strength * falloff(d(p, q) / radius), with
// falloff(x) = (1 - x^2)^2 for x < 1 and 0 beyond: 1 at p, smooth, monotone, and zero (with zero
// slope) at the radius. Reductions accumulate over steps, one field per rust type.
//
// Distances are measured along the graph (Dijkstra over edge lengths, stopped at the radius), not
// straight through space: ions move through the water film along the surface, so rust on one face
// of a thin plate or one wall of a slot must not drain the other side, which a Euclidean ball would
// reach. On an evenly sampled graph (surface_graph.h) the path length overestimates the geodesic
// distance by only a few percent, whatever the tessellation.
//
// Deterministic and order-independent: the rust nodes of one step are sorted by (type, node)
// before their contributions are summed, so any ordering (or thread count) gives the same bits.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/math/vec3.h"
#include "core/mesh/surface_mesh.h"
#include "core/seawater/tendency.h"

namespace corrode {

struct FeedbackSettings {
  // Reduction of T_t at the new rusty node itself, per rust type (index = type - 1), in tendency
  // units. Larger strength: faster spread (Fig. 14). Default 0.1.
  std::array<double, kRustTypeCount> strength{0.1, 0.1, 0.1, 0.1, 0.1, 0.1};
  // Radius of the affected neighbourhood in metres, per rust type; must be > 0 (set it from the
  // object's scale, e.g. a few graph spacings). Default 0 means "not set" and is refused.
  std::array<double, kRustTypeCount> radius{0, 0, 0, 0, 0, 0};

  // The same strength and radius for every type.
  static FeedbackSettings uniform(double strength, double radius);
};

// A new rust node of one step: node index and rust type.
struct RustEvent {
  std::uint32_t node;
  RustType type;
};

// The smooth falloff (1 - x^2)^2 on [0, 1), 0 from 1 on.
double feedback_falloff(double x);

class TendencyFeedback {
 public:
  // The graph as compressed rows: node positions (metres), and for node i its neighbours
  // neighbour_index[neighbour_start[i] .. neighbour_start[i + 1]). Not copied: the three arrays
  // must outlive the feedback (the graph is the largest thing a run holds; a copy would double
  // it). Throws InvalidInput on malformed rows, out-of-range neighbours, or non-positive or
  // non-finite settings.
  TendencyFeedback(std::span<const Vec3> positions, std::span<const std::size_t> neighbour_start,
                   std::span<const std::uint32_t> neighbour_index, const FeedbackSettings& settings);
  // Over a mesh's vertices and edges (a copy of them, which the feedback owns).
  static TendencyFeedback for_mesh(const SurfaceMesh& mesh, const FeedbackSettings& settings);

  // The spans point into the arrays given or owned; a copy would point into the original's.
  TendencyFeedback(const TendencyFeedback&) = delete;
  TendencyFeedback& operator=(const TendencyFeedback&) = delete;
  TendencyFeedback(TendencyFeedback&&) = default;
  TendencyFeedback& operator=(TendencyFeedback&&) = default;

  std::size_t node_count() const { return positions_.size(); }
  const FeedbackSettings& settings() const { return settings_; }

  // Adds the reductions of every rust node created in one step (sect. 4.2 "the tendency values are
  // therefore updated after each derivation step"). Order of `events` does not matter; a node
  // listed twice contributes twice. Throws InvalidInput for an out-of-range node.
  void apply(std::span<const RustEvent> events);

  // Accumulated reduction of T_type at `node` (>= 0; `node` < node_count()).
  double reduction(RustType type, std::size_t node) const {
    const auto& r = reduction_[static_cast<std::size_t>(type) - 1];
    return r.empty() ? 0.0 : r[node];
  }
  // Every node's, or none while no rust of the type has formed (a type's row is made by its
  // first rust: most runs never crack).
  std::span<const double> reduction(RustType type) const {
    return reduction_[static_cast<std::size_t>(type) - 1];
  }

  // The tendency in force, in place: `tendency` holds the base tendency (from tendency.h, for the
  // current in force) and gets the accumulated reduction taken off. It must have node_count()
  // entries.
  void lower(RustType type, std::span<float> tendency) const;

  // Forgets every reduction.
  void reset();

 private:
  struct Contribution {
    std::uint32_t node;
    double amount;
  };
  // Reductions from one rust event: Dijkstra from its node, bounded by the type's radius.
  void contributions(const RustEvent& event, std::vector<Contribution>& out,
                     std::vector<double>& distance, std::vector<std::uint32_t>& touched) const;

  // A mesh's graph made by for_mesh; empty when the caller keeps the graph.
  struct OwnedGraph {
    std::vector<Vec3> positions;
    std::vector<std::size_t> start;
    std::vector<std::uint32_t> index;
  };
  TendencyFeedback(OwnedGraph graph, const FeedbackSettings& settings);

  OwnedGraph owned_;
  std::span<const Vec3> positions_;
  std::span<const std::size_t> start_;
  std::span<const std::uint32_t> index_;
  FeedbackSettings settings_;
  std::array<std::vector<double>, kRustTypeCount> reduction_;
};

}  // namespace corrode
