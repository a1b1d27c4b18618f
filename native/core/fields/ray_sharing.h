// Shared rays on dense meshes. A per-vertex ray field estimates, at each vertex, an integral
// over directions from a few dozen rays. Where a vertex's one-ring is small beside the field's
// scale, its neighbours' rays sample the same integral from nearly the same place: a vertex then
// traces only every k-th of its samples (k = 2 or 4, its "class" of samples) and takes the rest
// from the neighbours whose class holds them. On a mesh of millions of triangles the fields
// then cost about as much per vertex as on a coarse one, where Embree's own throughput per ray
// falls by half (a deeper BVH, out of cache) and tracing every sample would double the time.
//
// How each field borrows (accessibility.cpp, current.cpp):
// - accessibility: a hit point x found by any ray bounds the tangent sphere at vertex v by
//   |x-p|^2 / (2 (x-p).N) whoever traced it, so v takes the minimum over its own hits and its
//   ring's: every bound is exact, only the directions sampled differ;
// - currents: the visibility S(D_i) of sample i is the mean of the ring's traced visibilities of
//   that sample (their directions differ by the per-vertex jitter only), weighted by D_i . N at
//   the centre of the sample's cell: the ring's rays already spread over the cell. A shadow edge
//   is blurred by at most one ring, the mesh's own resolution.
// A sample no vertex of the ring traced is traced by v itself, so nothing goes unsampled.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "core/mesh/surface_mesh.h"
#include "core/util/large_buffer.h"

namespace corrode {

class VisitFrame;

// Fields with more samples per vertex than this trace them all (their callers asked for precision).
inline constexpr int kMaxSharedSamples = 64;

// How many classes vertex v's samples split into, from its mean one-ring edge and the field's
// scale (the accessibility cap, 5 % of the diagonal by default): 4 when the ring is within
// 1/16 of the scale, 2 within 1/8, else 1 (every sample traced, as without sharing). On the
// bench's tori of 10k, 100k, 1M and 4M triangles: 1, 2, 4, 4.
int sharing_factor(double ring_edge, double scale);

struct RaySharing {
  LargeVector<std::uint8_t> factor;  // k per vertex: 1, 2 or 4
  LargeVector<std::uint8_t> colour;  // in [0, 4): the class is colour mod k

  bool active() const { return any_shared; }
  // True when vertex v traces sample s itself.
  bool traces(std::size_t v, int s) const {
    return s % factor[v] == colour[v] % factor[v];
  }
  // How many of the samples [0, count) class c of k holds: c, c + k, ...
  static int class_size(int c, int k, int count) { return c < count ? (count - 1 - c) / k + 1 : 0; }
  // How many of [0, count) samples v traces itself.
  int own_count(std::size_t v, int count) const { return class_size(colour[v] % factor[v], factor[v], count); }
  // The i-th of them.
  int own_sample(std::size_t v, int i) const { return colour[v] % factor[v] + i * factor[v]; }

  bool any_shared = false;

  // The same plan with no vertex splitting its samples into more than max_factor classes.
  RaySharing capped(int max_factor) const;
};

// The plan for a mesh: factors from each vertex's ring, colours chosen in `order` (the ray
// stages' visiting order) so that each vertex takes the colour its already coloured neighbours
// hold least, which spreads the classes over every ring (ties broken by a hash of the vertex).
// Deterministic, whatever the threads. No sharing anywhere when scale <= 0.
// With `frame`, where the plan shares rays, it also makes the mesh's copy in that order
// (visit_frame.h) for the ray stages, and colours from its rings, which it reads in sequence:
// the same plan, in half the time on the 1M torus. Left empty where nothing is shared.
RaySharing plan_ray_sharing(const SurfaceMesh& mesh, std::span<const std::uint32_t> order, double scale,
                            std::optional<VisitFrame>* frame = nullptr);

// The share of all samples that vertices trace themselves in their first pass, for the plan's
// description (1 without sharing).
double own_sample_share(const RaySharing& sharing);

}  // namespace corrode
