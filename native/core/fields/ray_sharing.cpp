#include "core/fields/ray_sharing.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/fields/visit_frame.h"
#include "core/util/errors.h"
#include "core/util/random.h"

namespace corrode {

namespace {

constexpr std::uint64_t kColourStream = 0xc0104e5ull;
constexpr int kColours = 4;
constexpr std::size_t kColourBlock = 16384;  // vertices of the visiting order coloured in sequence

double mean_ring_edge(const SurfaceMesh& mesh, std::size_t v) {
  const auto ring = mesh.vertex_neighbours(v);
  if (ring.empty()) return 0;
  double sum = 0;
  for (std::uint32_t u : ring) sum += length(mesh.position(u) - mesh.position(v));
  return sum / static_cast<double>(ring.size());
}

}  // namespace

int sharing_factor(double ring_edge, double scale) {
  if (!(scale > 0) || !(ring_edge > 0)) return 1;
  if (ring_edge * 16 <= scale) return 4;
  if (ring_edge * 8 <= scale) return 2;
  return 1;
}

namespace {

// The factor of vertex v: from the longest edge of its ring when that alone settles it (the
// mean is no longer; no square roots on a mesh of even edges), else from the mean edge.
int vertex_factor(const SurfaceMesh& mesh, std::size_t v, double scale) {
  double longest_squared = 0;
  for (std::uint32_t u : mesh.vertex_neighbours(v))
    longest_squared = std::max(longest_squared, length_squared(mesh.position(u) - mesh.position(v)));
  if (scale > 0 && longest_squared > 0 && longest_squared * 256 <= scale * scale) return 4;
  return sharing_factor(mean_ring_edge(mesh, v), scale);
}

// The colour vertex v takes: the one its already coloured neighbours hold least, their counts
// as 16-bit fields of `held` (in registers, where an array's increments wait on each other; a
// ring of 65536 of one colour would only change which colour v takes), ties broken from a hash
// of v.
int least_held_colour(std::uint64_t held, std::uint32_t v) {
  const auto count_of = [&](int c) { return (held >> (16 * c)) & 0xffff; };
  const int start = static_cast<int>(hash_combine(0, kColourStream, v) % kColours);
  int best = start;
  for (int j = 1; j < kColours; ++j) {
    const int c = (start + j) % kColours;
    if (count_of(c) < count_of(best)) best = c;
  }
  return best;
}

// Blocks of the order coloured in parallel, each in sequence, a vertex looking only at the
// neighbours its block coloured before it: the same colours on any number of threads.
// ring_places(i, visit) calls visit(r) with the place in the order of each of order[i]'s
// neighbours, in the mesh's order of neighbours. Colours are kept by place as well; another
// block's entries are read while that block is coloured, and counted for nothing (relaxed
// atomic loads and stores).
template <class RingPlaces>
void colour_in_order(std::span<const std::uint32_t> order, RingPlaces&& ring_places,
                     LargeVector<std::uint8_t>& colour) {
  const std::size_t n = order.size();
  LargeVector<std::uint8_t> by_place(n);
  std::fill(by_place.begin(), by_place.end(), std::uint8_t{0});
  const std::size_t blocks = (n + kColourBlock - 1) / kColourBlock;
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t b) {
    const std::size_t first = b * kColourBlock, stop = std::min(n, first + kColourBlock);
    for (std::size_t i = first; i < stop; ++i) {
      std::uint64_t held = 0;  // of the ring's vertices coloured before order[i]: places in [first, i)
      ring_places(i, [&](std::uint32_t r) {
        const std::uint8_t c = std::atomic_ref<std::uint8_t>(by_place[r]).load(std::memory_order_relaxed);
        held += static_cast<std::uint64_t>(r - first < i - first) << (16 * c);
      });
      const auto c = static_cast<std::uint8_t>(least_held_colour(held, order[i]));
      std::atomic_ref<std::uint8_t>(by_place[i]).store(c, std::memory_order_relaxed);
      colour[order[i]] = c;
    }
  });
}

// The rings' places from the mesh's rows, through each vertex's place in the order.
void colour_from_mesh(const SurfaceMesh& mesh, std::span<const std::uint32_t> order, LargeVector<std::uint8_t>& colour) {
  const std::size_t n = order.size();
  LargeVector<std::uint32_t> rank(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) rank[order[i]] = static_cast<std::uint32_t>(i);
  });
  colour_in_order(order, [&](std::size_t i, auto&& visit) {
    for (std::uint32_t u : mesh.vertex_neighbours(order[i])) visit(rank[u]);
  }, colour);
}

// The same from the frame's rings, read in sequence where the mesh's rows are read at random.
void colour_from_frame(const VisitFrame& frame, std::span<const std::uint32_t> order, LargeVector<std::uint8_t>& colour) {
  colour_in_order(order, [&](std::size_t i, auto&& visit) {
    for (std::uint32_t r : frame.ring(i)) visit(r);
  }, colour);
}

}  // namespace

RaySharing plan_ray_sharing(const SurfaceMesh& mesh, std::span<const std::uint32_t> order, double scale,
                            std::optional<VisitFrame>* frame) {
  const std::size_t n = mesh.vertex_count();
  if (order.size() != n) throw InvalidInput("ray sharing: the visiting order needs one entry per vertex");
  if (frame) frame->reset();
  RaySharing plan;
  plan.factor.assign(n, 1);
  plan.colour.assign(n, 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t v = r.begin(); v != r.end(); ++v)
      plan.factor[v] = static_cast<std::uint8_t>(vertex_factor(mesh, v, scale));
  });
  plan.any_shared = std::any_of(plan.factor.begin(), plan.factor.end(), [](std::uint8_t k) { return k > 1; });
  if (!plan.any_shared) return plan;
  if (!frame) {
    colour_from_mesh(mesh, order, plan.colour);
    return plan;
  }
  VisitFrame& copy = frame->emplace(mesh, order);  // refuses an order that is no permutation
  colour_from_frame(copy, order, plan.colour);
  copy.set_plan(plan, order);
  return plan;
}

RaySharing RaySharing::capped(int max_factor) const {
  RaySharing out = *this;
  out.any_shared = false;
  for (std::uint8_t& k : out.factor) {
    k = static_cast<std::uint8_t>(std::min<int>(k, std::max(1, max_factor)));
    out.any_shared |= k > 1;
  }
  return out;
}

double own_sample_share(const RaySharing& sharing) {
  if (sharing.factor.empty()) return 1;
  double sum = 0;
  for (std::uint8_t k : sharing.factor) sum += 1.0 / k;
  return sum / static_cast<double>(sharing.factor.size());
}

}  // namespace corrode
