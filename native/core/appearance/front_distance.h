// The signed distance along the surface to the front of the rust, > 0 on rust, < 0 on clean
// metal, clamped to +-cap (metres). The look draws the front's wandering edge and the satellite
// spots ahead of it at physical lengths from this field (docs/look.md), so the edge does not
// follow triangles or texels.
//
// Dijkstra over a graph of points (mesh vertices, or texel centres): the front lies halfway
// along every edge joining a rusted point to a clean one, and both start at half that edge.
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <span>
#include <utility>
#include <vector>

namespace corrode {

// for_each_neighbour(i, f) calls f(j, length_in_metres) for each neighbour j of point i.
template <class ForEachNeighbour>
std::vector<float> signed_front_distance(std::size_t count, std::span<const std::uint8_t> rusted, double cap,
                                         ForEachNeighbour&& for_each_neighbour) {
  // In float, and turned into the result in place: a map's every texel is a point here, and the
  // run's other per-texel storage is still alive while this runs.
  constexpr float kUnreached = std::numeric_limits<float>::infinity();
  const float limit = static_cast<float>(cap);
  std::vector<float> distance(count, kUnreached);
  using Entry = std::pair<float, std::uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  for (std::size_t i = 0; i < count; ++i) {
    for_each_neighbour(i, [&](std::uint32_t j, double length) {
      if (rusted[i] == rusted[j]) return;
      const float half = static_cast<float>(0.5 * length);
      if (half < distance[i]) {
        distance[i] = half;
        queue.push({half, static_cast<std::uint32_t>(i)});
      }
    });
  }
  while (!queue.empty()) {
    const auto [d, i] = queue.top();
    queue.pop();
    if (d > distance[i] || d >= limit) continue;
    for_each_neighbour(i, [&](std::uint32_t j, double length) {
      if (rusted[j] != rusted[i]) return;  // each side measures within itself
      const float next = d + static_cast<float>(length);
      if (next < distance[j]) {
        distance[j] = next;
        if (next < limit) queue.push({next, j});  // one beyond the cap would only be skipped
      }
    });
  }
  for (std::size_t i = 0; i < count; ++i) {
    const float d = std::min(distance[i], limit);
    distance[i] = rusted[i] ? d : -d;
  }
  return distance;
}

inline constexpr double kFrontDistanceCap = 0.05;  // metres: past its 20 mm film and noise, at feature scale 2

}  // namespace corrode
