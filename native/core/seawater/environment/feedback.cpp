#include "core/seawater/environment/feedback.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <string>
#include <utility>

#include "core/util/errors.h"

namespace corrode {

FeedbackSettings FeedbackSettings::uniform(double strength, double radius) {
  FeedbackSettings s;
  s.strength.fill(strength);
  s.radius.fill(radius);
  return s;
}

double feedback_falloff(double x) {
  if (!(x < 1.0)) return 0.0;
  const double a = 1.0 - x * x;
  return a * a;
}

TendencyFeedback::TendencyFeedback(std::span<const Vec3> positions,
                                   std::span<const std::size_t> neighbour_start,
                                   std::span<const std::uint32_t> neighbour_index,
                                   const FeedbackSettings& settings)
    : positions_(positions), start_(neighbour_start), index_(neighbour_index), settings_(settings) {
  const std::size_t n = positions_.size();
  if (start_.size() != n + 1 || start_.front() != 0 || start_.back() != index_.size())
    throw InvalidInput("tendency feedback: neighbour rows do not match the node count");
  for (std::size_t i = 0; i < n; ++i)
    if (start_[i] > start_[i + 1])
      throw InvalidInput("tendency feedback: neighbour rows decrease at node " + std::to_string(i));
  for (const std::uint32_t j : index_)
    if (j >= n) throw InvalidInput("tendency feedback: neighbour index out of range");
  for (std::size_t t = 0; t < kRustTypeCount; ++t) {
    if (!(std::isfinite(settings_.strength[t]) && settings_.strength[t] >= 0))
      throw InvalidInput("tendency feedback: strength must be finite and >= 0");
    if (!(std::isfinite(settings_.radius[t]) && settings_.radius[t] > 0))
      throw InvalidInput("tendency feedback: radius must be finite and > 0");
  }
  reset();
}

TendencyFeedback::TendencyFeedback(OwnedGraph graph, const FeedbackSettings& settings)
    : TendencyFeedback(graph.positions, graph.start, graph.index, settings) {
  // Moving a vector keeps its buffer, so the spans set above stay valid.
  owned_ = std::move(graph);
}

TendencyFeedback TendencyFeedback::for_mesh(const SurfaceMesh& mesh,
                                            const FeedbackSettings& settings) {
  OwnedGraph graph;
  graph.positions = mesh.positions();
  graph.start.assign(mesh.vertex_count() + 1, 0);
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    const auto row = mesh.vertex_neighbours(v);
    graph.index.insert(graph.index.end(), row.begin(), row.end());
    graph.start[v + 1] = graph.index.size();
  }
  return TendencyFeedback(std::move(graph), settings);
}

void TendencyFeedback::reset() {
  for (auto& field : reduction_) std::vector<double>().swap(field);
}

void TendencyFeedback::contributions(const RustEvent& event, std::vector<Contribution>& out,
                                     std::vector<double>& distance,
                                     std::vector<std::uint32_t>& touched) const {
  const std::size_t t = static_cast<std::size_t>(event.type) - 1;
  const double radius = settings_.radius[t];
  const double strength = settings_.strength[t];
  out.clear();
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  distance[event.node] = 0.0;
  touched.push_back(event.node);
  queue.push({0.0, event.node});
  while (!queue.empty()) {
    const auto [d, u] = queue.top();
    queue.pop();
    if (d > distance[u]) continue;
    // Nodes settle in increasing distance (ties by index), so `out` has a fixed order.
    out.push_back({u, strength * feedback_falloff(d / radius)});
    for (std::size_t e = start_[u]; e < start_[u + 1]; ++e) {
      const std::uint32_t w = index_[e];
      const double nd = d + length(positions_[w] - positions_[u]);
      if (nd >= radius || nd >= distance[w]) continue;
      if (distance[w] == std::numeric_limits<double>::infinity()) touched.push_back(w);
      distance[w] = nd;
      queue.push({nd, w});
    }
  }
  for (const std::uint32_t u : touched) distance[u] = std::numeric_limits<double>::infinity();
  touched.clear();
}

void TendencyFeedback::apply(std::span<const RustEvent> events) {
  std::vector<RustEvent> sorted(events.begin(), events.end());
  for (const auto& e : sorted) {
    if (e.node >= positions_.size())
      throw InvalidInput("tendency feedback: rust node " + std::to_string(e.node) + " out of range");
    const int type = static_cast<int>(e.type);
    if (type < 1 || type > static_cast<int>(kRustTypeCount))
      throw InvalidInput("tendency feedback: unknown rust type");
  }
  std::sort(sorted.begin(), sorted.end(), [](const RustEvent& a, const RustEvent& b) {
    return a.type != b.type ? a.type < b.type : a.node < b.node;
  });
  // Each event's neighbourhood is independent: compute them in parallel, sum in sorted order. A
  // batch of events at a time, so only a batch's neighbourhoods are held.
  constexpr std::size_t kBatch = 256;
  std::vector<std::vector<Contribution>> parts(std::min(kBatch, sorted.size()));
  struct Workspace {
    std::vector<double> distance;
    std::vector<std::uint32_t> touched;
  };
  const std::size_t n = positions_.size();
  tbb::enumerable_thread_specific<Workspace> workspaces([n] {
    return Workspace{std::vector<double>(n, std::numeric_limits<double>::infinity()), {}};
  });
  for (std::size_t first = 0; first < sorted.size(); first += kBatch) {
    const std::size_t count = std::min(kBatch, sorted.size() - first);
    tbb::parallel_for(std::size_t{0}, count, [&](std::size_t i) {
      auto& ws = workspaces.local();
      contributions(sorted[first + i], parts[i], ws.distance, ws.touched);
    });
    for (std::size_t i = 0; i < count; ++i) {
      auto& field = reduction_[static_cast<std::size_t>(sorted[first + i].type) - 1];
      if (field.empty()) field.assign(n, 0.0);
      for (const auto& c : parts[i]) field[c.node] += c.amount;
    }
  }
}

void TendencyFeedback::lower(RustType type, std::span<float> tendency) const {
  if (tendency.size() != positions_.size())
    throw InvalidInput("tendency feedback: base tendency has " + std::to_string(tendency.size()) +
                       " values for " + std::to_string(positions_.size()) + " nodes");
  const auto r = reduction(type);
  if (r.empty()) return;  // no reduction yet: the base is in force
  for (std::size_t i = 0; i < tendency.size(); ++i)
    tendency[i] = static_cast<float>(static_cast<double>(tendency[i]) - r[i]);
}

}  // namespace corrode
