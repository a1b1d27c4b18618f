#include "core/fields/current.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "core/fields/ray_sampling.h"
#include "core/fields/progress_chunks.h"
#include "core/mesh/spatial_order.h"
#include "core/util/errors.h"
#include "core/util/large_buffer.h"
#include "core/util/parallel.h"

namespace corrode {

namespace {

constexpr int kBlock = 16;  // shadow rays per scene call, in packets within the narrow cone
// Vertices whose rays share scene calls where rays are shared: about 2 rays each on the bench's
// 1M torus, so 8 fill two packets of 8.
constexpr std::size_t kGroup = 8;

bool finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

}  // namespace

VertexRow compute_current(const SurfaceMesh& mesh, const RayScene& scene,
                          const Current& current, int samples, std::uint64_t seed,
                          Progress::Span progress,
                          std::span<const std::uint32_t> visit_order_given,
                          const RaySharing* sharing) {
  if (!finite(current.direction) || length_squared(current.direction) == 0)
    throw InvalidInput("current: direction must be finite and nonzero");
  if (!std::isfinite(current.intensity) || current.intensity < 0)
    throw InvalidInput("current: intensity must be finite and >= 0, got " +
                       std::to_string(current.intensity));
  if (!(current.spread_degrees >= 0 && current.spread_degrees < 90))
    throw InvalidInput("current: spread_degrees must be in [0, 90), got " +
                       std::to_string(current.spread_degrees));
  if (samples < 1)
    throw InvalidInput("current: samples must be >= 1, got " + std::to_string(samples));
  if (sharing && sharing->factor.size() != mesh.vertex_count())
    throw InvalidInput("current: the ray sharing plan is for another mesh");

  // D_i point from P towards the disk the water comes from: upstream, against the flow.
  const Vec3 axis = -normalized(current.direction);
  const double cos_max = std::cos(current.spread_degrees * std::numbers::pi / 180.0);
  const int count = current.spread_degrees == 0 ? 1 : samples;  // a point light: one direction
  const double intensity = current.intensity;
  // When the whole disk lies behind the surface (angle(N, D0) >= 90 deg + theta_max), S = 1 for
  // every direction and F has the closed form I (N . D0) (1 + cos theta_max) / 2: the mean of
  // D . N over the disk, exact where the samples would only estimate it.
  const double sin_max = std::sqrt(std::max(0.0, 1.0 - cos_max * cos_max));
  const double mean_cos = (1.0 + cos_max) / 2.0;
  const double eps = ray_epsilon(mesh);
  const float tnear = static_cast<float>(eps);

  LargeVector<std::uint32_t> order_storage;
  const std::span<const std::uint32_t> order = visit_order(mesh, visit_order_given, order_storage);
  const ConeSampler cone(axis, cos_max, count, seed);
  VertexRow result(mesh.vertex_count(), 0.0f);
  // Few chunks: each ends in a join where threads wait for the slowest's last vertices, which
  // at 1k vertices per chunk cost a tenth of the stage on 10k-100k triangle meshes.
  const std::size_t chunks = progress_chunks(mesh.vertex_count(), kRayVerticesPerChunk);
  // One vertex's samples and shadow rays, set up once per range of vertices: zeroing these
  // 1.5 KB for every vertex cost a few per cent of the stage on a 10k torus.
  struct ShadowBlock {
    Vec3 samples[kSampleBatch];  // a batch of the sampler's directions, and their weights
    double weights[kSampleBatch];
    Vec3 origins[kBlock], directions[kBlock];  // the rays of those that face the surface
    double weighted[kBlock];
    float tfar[kBlock];
    bool occluded[kBlock];
  };
  const auto at_vertex = [&](std::size_t v, ShadowBlock& b) {
    const Vec3& n = mesh.vertex_normal(v);
    if (length_squared(n) == 0) return;  // isolated vertex: D . N = 0 for every sample
    const double facing = dot(axis, n);
    if (facing <= -sin_max) {
      result[v] = static_cast<float>(intensity * facing * mean_cos);
      return;
    }
    const ConeSampler::Vertex sampler = cone.at(v);
    std::fill(b.origins, b.origins + kBlock, mesh.position(v) + n * eps);
    // F = sum_i w_i I_f (D_i . N) S(D_i, P), seed 000 sect. 4.1; S = 1 when P faces away, so
    // those samples count negative (still water) without a shadow ray.
    double field = 0;
    int m = 0;
    auto flush = [&] {
      scene.occluded(static_cast<std::size_t>(m), b.origins, b.directions, tnear, b.tfar,
                     b.occluded);
      for (int k = 0; k < m; ++k)
        if (!b.occluded[k]) field += b.weighted[k];
      m = 0;
    };
    for (int first = 0; first < count; first += kSampleBatch) {
      const int batch = std::min(kSampleBatch, count - first);
      sampler.directions(first, batch, b.samples, b.weights);
      for (int k = 0; k < batch; ++k) {
        const Vec3& d = b.samples[k];
        const double c = dot(d, n);
        if (c <= 0) {
          field += b.weights[k] * intensity * c;
          continue;
        }
        b.directions[m] = d;
        b.weighted[m] = b.weights[k] * intensity * c;
        if (++m == kBlock) flush();
      }
    }
    if (m > 0) flush();
    result[v] = static_cast<float>(field);
  };
  if (!sharing || !sharing->active() || count > kMaxSharedSamples) {
    parallel_ranges_reporting(
        mesh.vertex_count(), progress,
        [&](std::size_t begin, std::size_t end) {
          ShadowBlock block;
          std::fill(block.tfar, block.tfar + kBlock, std::numeric_limits<float>::infinity());
          for (std::size_t i = begin; i != end; ++i) at_vertex(order[i], block);
        },
        chunks);
    return result;
  }

  // Shared rays (ray_sharing.h). A vertex traces a few rays of its own there, so the rays of a
  // group of vertices consecutive in the visiting order go to Embree together, keeping its
  // packets full; fixed groups, so which rays share a packet does not depend on the threads.
  const RaySharing& plan = *sharing;
  const std::size_t n = mesh.vertex_count();
  const std::size_t groups = (n + kGroup - 1) / kGroup;
  const std::size_t group_chunks = progress_chunks(groups, kRayVerticesPerChunk / kGroup);
  const auto faces_away = [&](const Vec3& normal) {
    return length_squared(normal) == 0 || dot(axis, normal) <= -sin_max;
  };
  // Rays of the group waiting for a scene call, each with the vertex (slot in the group) and
  // sample it belongs to and its weighted term.
  struct GroupRays {
    Vec3 origins[kBlock], directions[kBlock];
    float tfar[kBlock];
    bool occluded[kBlock];
    int slot[kBlock], sample[kBlock];
    double weighted[kBlock];
    int m = 0;
    GroupRays() { std::fill(tfar, tfar + kBlock, std::numeric_limits<float>::infinity()); }
  };
  const auto trace = [&](GroupRays& g, auto&& on_result) {
    scene.occluded(static_cast<std::size_t>(g.m), g.origins, g.directions, tnear, g.tfar, g.occluded);
    for (int k = 0; k < g.m; ++k) on_result(k, !g.occluded[k]);
    g.m = 0;
  };

  // First pass: each vertex takes its own class of samples: those facing away from its surface
  // count at once (still water), the others are traced; it keeps which it traced, which saw the
  // current, and the two sums of its own samples' terms (each in sample order).
  // One block, untouched until the first pass writes each vertex's entry on the thread that
  // traces it (on huge pages: fresh 4 KiB pages cost more than the work on a virtual machine).
  struct OwnSamples {
    std::uint64_t traced, open;  // bit s: sample s traced, and seeing the current
    double still, lit;           // sums of the terms of own samples facing away, and traced and lit
  };
  LargeVector<OwnSamples> own_samples(n);
  parallel_ranges_reporting(
      groups, progress.head(0.5),
      [&](std::size_t begin, std::size_t end) {
        GroupRays g;
        Vec3 directions[kSampleBatch];
        double weights[kSampleBatch];
        const auto record = [&](int k, bool lit) {
          OwnSamples& o = own_samples[order[g.slot[k]]];
          o.traced |= std::uint64_t{1} << g.sample[k];
          if (!lit) return;
          o.open |= std::uint64_t{1} << g.sample[k];
          o.lit += g.weighted[k];
        };
        for (std::size_t i = begin * kGroup, stop = std::min(n, end * kGroup); i < stop; ++i) {
          const std::size_t v = order[i];
          own_samples[v] = {0, 0, 0.0, 0.0};
          const Vec3& normal = mesh.vertex_normal(v);
          if (faces_away(normal)) continue;
          const ConeSampler::Vertex sampler = cone.at(v);
          const Vec3 origin = mesh.position(v) + normal * eps;
          const int own = plan.own_count(v, count), k = plan.factor[v];
          for (int first = 0; first < own; first += kSampleBatch) {
            const int batch = std::min(kSampleBatch, own - first);
            const int s0 = plan.own_sample(v, first);
            sampler.directions(s0, batch, directions, weights, k);
            for (int j = 0; j < batch; ++j) {
              const double c = dot(directions[j], normal);
              const double weighted = weights[j] * intensity * c;
              if (c <= 0) {
                own_samples[v].still += weighted;
                continue;
              }
              g.origins[g.m] = origin;
              g.directions[g.m] = directions[j];
              g.slot[g.m] = static_cast<int>(i);
              g.sample[g.m] = s0 + j * k;
              g.weighted[g.m] = weighted;
              if (++g.m == kBlock) trace(g, record);
            }
          }
          if ((i + 1) % kGroup == 0 && g.m > 0) trace(g, record);
        }
        if (g.m > 0) trace(g, record);
      },
      group_chunks);
  // Second pass: the other classes, each sample's visibility the mean of the ring's traced ones,
  // weighted by the cosine at its cell's centre C_s (the ring's rays sample the cell at their
  // own jitters, so v's own jittered directions would add nothing but their cost, a third of
  // the stage), else a ray of v's own (traced with the group's).
  Vec3 centres[kMaxSharedSamples];
  double centre_terms[kMaxSharedSamples];  // weight times intensity
  for (int s = 0; s < count; ++s) {
    double weight;
    centres[s] = cone.centre(s, weight);
    centre_terms[s] = weight * intensity;
  }
  // A borrowed sample that the ring saw lit, or that faces away (still water), adds its term
  // times the cosine, w_s I (C_s . N): a set of them adds (sum w_s I C_s) . N. The sums over
  // every subset of each four samples, so that any set costs one lookup per four samples.
  const int nibbles = (count + 3) / 4;
  Vec3 subset_sums[kMaxSharedSamples / 4][16];
  for (int q = 0; q < nibbles; ++q)
    for (int m = 0; m < 16; ++m) {
      Vec3 sum{0, 0, 0};
      for (int b = 0; b < 4; ++b)
        if ((m >> b & 1) != 0 && 4 * q + b < count) sum = sum + centres[4 * q + b] * centre_terms[4 * q + b];
      subset_sums[q][m] = sum;
    }
  const auto weighted_sum = [&](std::uint64_t set) {
    Vec3 sum{0, 0, 0};
    for (int q = 0; q < nibbles; ++q) sum = sum + subset_sums[q][(set >> (4 * q)) & 15];
    return sum;
  };
  // The samples [0, count) of class c of k, for each k a plan can give (1 to 4).
  const std::uint64_t all_samples = count == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << count) - 1;
  std::uint64_t class_bits[5][4] = {};
  for (int k = 1; k <= 4; ++k)
    for (int s = 0; s < count; ++s) class_bits[k][s % k] |= std::uint64_t{1} << s;
  parallel_ranges_reporting(
      groups, progress.tail(0.5),
      [&](std::size_t begin, std::size_t end) {
        GroupRays g;
        // Per vertex of the group: its sum over its own and borrowed samples, and apart from it (so that
        // the order of the sum does not depend on when a block is traced) its rays of this pass.
        double field[kGroup], filled[kGroup];
        std::size_t group_first = 0;
        const auto add = [&](int k, bool shone) {
          if (shone) filled[g.slot[k] - group_first] += g.weighted[k];
        };
        for (std::size_t i = begin * kGroup, stop = std::min(n, end * kGroup); i < stop; ++i) {
          if (i % kGroup == 0) group_first = i;
          const std::size_t v = order[i];
          double& f = field[i - group_first];
          f = filled[i - group_first] = 0;
          const Vec3& normal = mesh.vertex_normal(v);
          if (length_squared(normal) > 0 && dot(axis, normal) <= -sin_max) f = intensity * dot(axis, normal) * mean_cos;
          if (!faces_away(normal)) {
            const OwnSamples& mine_so_far = own_samples[v];
            const int k = plan.factor[v];
            const std::uint64_t borrowed = all_samples & ~class_bits[k][plan.own_sample(v, 0)];
            // Which samples some of the ring saw lit, and which some saw shadowed.
            const auto ring = mesh.vertex_neighbours(v);
            std::uint64_t lit_any = 0, dark_any = 0;
            for (std::uint32_t u : ring) {
              const OwnSamples& theirs = own_samples[u];
              lit_any |= theirs.open;
              dark_any |= theirs.traced & ~theirs.open;
            }
            // Which samples face the surface at their cell's centre: all where the whole disk
            // is in front of it, else by the sign of each cosine.
            std::uint64_t facing = all_samples;
            if (!(dot(axis, normal) > sin_max)) {
              facing = 0;
              for (int s = 0; s < count; ++s)
                facing |= static_cast<std::uint64_t>(dot(centres[s], normal) > 0) << s;
            }
            // Borrowed samples facing the surface that no one in the ring traced are v's own
            // jittered rays, as without sharing; where the ring disagrees, S is the ring's mean;
            // the rest have S = 1 (lit for all that traced it, or still water) or S = 0.
            const std::uint64_t own_rays = facing & borrowed & ~(lit_any | dark_any);
            const std::uint64_t split = facing & borrowed & lit_any & dark_any;
            const std::uint64_t whole = borrowed & ~own_rays & ~split & (~facing | lit_any);
            double sum = mine_so_far.still + mine_so_far.lit + dot(weighted_sum(whole), normal);
            for (std::uint64_t bits = split; bits != 0; bits &= bits - 1) {
              const int s = std::countr_zero(bits);
              int seen = 0, shone = 0;
              for (std::uint32_t u : ring) {
                seen += static_cast<int>((own_samples[u].traced >> s) & 1);
                shone += static_cast<int>((own_samples[u].open >> s) & 1);
              }
              sum += centre_terms[s] * dot(centres[s], normal) * (static_cast<double>(shone) / seen);
            }
            if (own_rays != 0) {
              const ConeSampler::Vertex sampler = cone.at(v);
              const Vec3 origin = mesh.position(v) + normal * eps;
              for (std::uint64_t bits = own_rays; bits != 0; bits &= bits - 1) {
                const int s = std::countr_zero(bits);
                double weight;
                const Vec3 d = sampler.direction(s, weight);
                const double own_c = dot(d, normal);
                if (own_c <= 0) {
                  sum += weight * intensity * own_c;
                  continue;
                }
                g.origins[g.m] = origin;
                g.directions[g.m] = d;
                g.slot[g.m] = static_cast<int>(i);
                g.weighted[g.m] = weight * intensity * own_c;
                if (++g.m == kBlock) trace(g, add);
              }
            }
            f = sum;
          }
          if ((i + 1) % kGroup == 0 || i + 1 == stop) {
            if (g.m > 0) trace(g, add);
            for (std::size_t j = group_first; j <= i; ++j)
              result[order[j]] = static_cast<float>(field[j - group_first] + filled[j - group_first]);
          }
        }
      },
      group_chunks);
  return result;
}

}  // namespace corrode
