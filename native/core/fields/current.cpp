#include "core/fields/current.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <string>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "core/fields/ray_sampling.h"
#include "core/fields/progress_chunks.h"
#include "core/fields/visit_frame.h"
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
// The same for the rays of the second pass, a few per hundred vertices.
constexpr std::size_t kFillGroup = 64;
// Vertices per progress chunk of a sweep of shared rays: their rays are few per vertex.
constexpr std::size_t kSweepVerticesPerChunk = 8 * kRayVerticesPerChunk;

bool finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

void validate(const Current& current, int samples) {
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
}

// One current's disk of directions, the same for every vertex.
struct Disk {
  Disk(const Current& current, int samples, std::uint64_t seed)
      // D_i point from P towards the disk the water comes from: upstream, against the flow.
      : axis(-normalized(current.direction)),
        cos_max(std::cos(current.spread_degrees * std::numbers::pi / 180.0)),
        count(current.spread_degrees == 0 ? 1 : samples),  // a point light: one direction
        intensity(current.intensity),
        sin_max(std::sqrt(std::max(0.0, 1.0 - cos_max * cos_max))),
        mean_cos((1.0 + cos_max) / 2.0),
        cone(axis, cos_max, count, seed) {
    for (int k = 1; k <= 4; ++k)
      for (int c = 0; c < k; ++c) class_sizes[k][c] = RaySharing::class_size(c, k, count);
  }
  // When the whole disk lies behind the surface (angle(N, D0) >= 90 deg + theta_max), S = 1 for
  // every direction and F has the closed form I (N . D0) (1 + cos theta_max) / 2: the mean of
  // D . N over the disk, exact where the samples would only estimate it.
  bool behind(const Vec3& normal) const { return dot(axis, normal) <= -sin_max; }
  double behind_field(const Vec3& normal) const { return intensity * dot(axis, normal) * mean_cos; }

  Vec3 axis;
  double cos_max;
  int count;
  double intensity, sin_max, mean_cos;
  ConeSampler cone;
  // How many samples class c of k holds (RaySharing::class_size), for each k a plan gives (1 to
  // 4): looked up where the first pass would divide by k for every vertex.
  int class_sizes[5][4] = {};
};

// Every sample of every vertex traced (no sharing plan, or more samples than plans share).
VertexRow trace_every_sample(const SurfaceMesh& mesh, const RayScene& scene, const Disk& disk,
                             std::span<const std::uint32_t> order, Progress::Span progress) {
  const double eps = ray_epsilon(mesh);
  const float tnear = static_cast<float>(eps);
  const int count = disk.count;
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
    if (disk.behind(n)) {
      result[v] = static_cast<float>(disk.behind_field(n));
      return;
    }
    const ConeSampler::Vertex sampler = disk.cone.at(v);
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
          field += b.weights[k] * disk.intensity * c;
          continue;
        }
        b.directions[m] = d;
        b.weighted[m] = b.weights[k] * disk.intensity * c;
        if (++m == kBlock) flush();
      }
    }
    if (m > 0) flush();
    result[v] = static_cast<float>(field);
  };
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

// What the second pass of shared rays needs of a disk: its samples' cell centres C_s, weighed by
// w_s I, and sums of those over subsets.
struct BorrowedSamples {
  explicit BorrowedSamples(const Disk& disk) : count(disk.count), nibbles((disk.count + 3) / 4) {
    for (int s = 0; s < count; ++s) {
      double weight;
      const Vec3 c = disk.cone.centre(s, weight);
      centre_terms[s] = weight * disk.intensity;
      centre_x[s] = c.x;
      centre_y[s] = c.y;
      centre_z[s] = c.z;
    }
    // A borrowed sample that the ring saw lit, or that faces away (still water), adds its term
    // times the cosine, w_s I (C_s . N): a set of them adds (sum w_s I C_s) . N. The sums over
    // every subset of each four samples, so that any set costs one lookup per four samples.
    for (int q = 0; q < nibbles; ++q)
      for (int m = 0; m < 16; ++m) {
        Vec3 sum{0, 0, 0};
        for (int b = 0; b < 4; ++b)
          if ((m >> b & 1) != 0 && 4 * q + b < count) sum = sum + centre(4 * q + b) * centre_terms[4 * q + b];
        subset_sums[q][m] = sum;
      }
    all = count == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << count) - 1;
    for (int k = 1; k <= 4; ++k)
      for (int s = 0; s < count; ++s) class_bits[k][s % k] |= std::uint64_t{1} << s;
  }
  // Which samples face the surface of normal n at their cell's centre: bit s where C_s . n > 0
  // (the same products and sums as dot()), two samples at a time where the CPU has SSE2.
  std::uint64_t facing(const Vec3& n) const {
    std::uint64_t bits = 0;
#if defined(__SSE2__)
    const __m128d nx = _mm_set1_pd(n.x), ny = _mm_set1_pd(n.y), nz = _mm_set1_pd(n.z);
    for (int s = 0; s < count; s += 2) {  // a zero centre pads an odd count: never facing
      const __m128d d = _mm_add_pd(_mm_add_pd(_mm_mul_pd(_mm_load_pd(centre_x + s), nx), _mm_mul_pd(_mm_load_pd(centre_y + s), ny)),
                                   _mm_mul_pd(_mm_load_pd(centre_z + s), nz));
      bits |= static_cast<std::uint64_t>(_mm_movemask_pd(_mm_cmpgt_pd(d, _mm_setzero_pd()))) << s;
    }
#else
    for (int s = 0; s < count; ++s) bits |= static_cast<std::uint64_t>(dot(centre(s), n) > 0) << s;
#endif
    return bits;
  }
  Vec3 weighted_sum(std::uint64_t set) const {
    Vec3 sum{0, 0, 0};
    for (int q = 0; q < nibbles; ++q) sum = sum + subset_sums[q][(set >> (4 * q)) & 15];
    return sum;
  }

  Vec3 centre(int s) const { return {centre_x[s], centre_y[s], centre_z[s]}; }

  int count, nibbles;
  // C_s coordinate by coordinate (facing() reads two samples at a time); zero past count.
  alignas(16) double centre_x[kMaxSharedSamples] = {}, centre_y[kMaxSharedSamples] = {},
                     centre_z[kMaxSharedSamples] = {};
  double centre_terms[kMaxSharedSamples];  // weight times intensity
  Vec3 subset_sums[kMaxSharedSamples / 4][16];
  std::uint64_t all;                   // the samples [0, count)
  std::uint64_t class_bits[5][4] = {};  // those of class c of k, for each k a plan gives (1 to 4)
};

// A current's rays of a group waiting for a scene call, each with the vertex (slot in the
// visiting order) and sample it belongs to and its weighted term.
struct GroupRays {
  Vec3 origins[kBlock], directions[kBlock];
  float tfar[kBlock];
  bool occluded[kBlock];
  std::size_t slot[kBlock];
  int sample[kBlock];
  double weighted[kBlock];
  int m = 0;
  GroupRays() { std::fill(tfar, tfar + kBlock, std::numeric_limits<float>::infinity()); }
  void push(const Vec3& origin, const Vec3& direction, std::size_t i, int s, double term) {
    origins[m] = origin;
    directions[m] = direction;
    slot[m] = i;
    sample[m] = s;
    weighted[m] = term;
    ++m;
  }
  template <class OnResult>
  void trace(const RayScene& scene, float tnear, OnResult&& on_result) {
    scene.occluded(static_cast<std::size_t>(m), origins, directions, tnear, tfar, occluded);
    for (int k = 0; k < m; ++k) on_result(k, !occluded[k]);
    m = 0;
  }
};

// A vertex's own samples of one current after the first pass: which it traced and which of those
// saw the current (bit s: sample s), and apart from them the sum of its own samples' terms (those
// facing away, still water, and those traced and lit). The second pass reads the masks of a
// vertex's whole ring but only the vertex's own sum, so the masks are kept apart, and as narrow as
// the sweep's sample counts allow: 16 bits up to 16 samples, 32 up to 32, else 64. Three currents of
// 16 samples then keep 12 bytes a vertex for the ring reads, against 48 with the sums among them.
template <class Mask>
struct OwnMasks {
  Mask traced, open;
};

template <class Mask>
constexpr Mask sample_bit(int s) {
  return static_cast<Mask>(Mask{1} << s);
}

// Shared rays (ray_sharing.h) for several currents in one sweep of the vertices: a vertex's
// position, normal, ring and plan entry are read once for all of them, from their copy in the
// visiting order (visit_frame.h), and its own samples are kept at its place in that order. Each
// current keeps its own scene calls, cut at the same vertices as when it runs alone, so each
// gets the same bits.
// C currents at a time (1 to kMaxSweep), so that the per-current state sits in fixed arrays.
constexpr std::size_t kMaxSweep = 4;

template <std::size_t C, class Mask>
std::vector<VertexRow> share_rays(const SurfaceMesh& mesh, const RayScene& scene,
                                  std::span<const Disk> disks, std::span<const std::uint32_t> order,
                                  const VisitFrame& frame, Progress::Span progress) {
  const std::size_t n = mesh.vertex_count();
  constexpr std::size_t currents = C;
  const double eps = ray_epsilon(mesh);
  const float tnear = static_cast<float>(eps);
  // A vertex traces a few rays of its own here, so the rays of a group of vertices consecutive
  // in the visiting order go to Embree together, keeping its packets full; fixed groups, so
  // which rays share a packet does not depend on the threads.
  const std::size_t groups = (n + kGroup - 1) / kGroup;
  // Each chunk ends in a join where the threads wait for the slowest's last groups: with a
  // chunk per 8k vertices the joins cost 1.5 % of three currents on the 1M torus, which with
  // 64k still reports some 8 times a pass.
  const std::size_t group_chunks = progress_chunks(groups, kSweepVerticesPerChunk / kGroup);
  const auto faces_away = [](const Disk& disk, const Vec3& normal) {
    return length_squared(normal) == 0 || disk.behind(normal);
  };

  // First pass: each vertex takes its own class of samples: those facing away from its surface
  // count at once (still water), the others are traced; it keeps which it traced, which saw the
  // current, and the sum of its own samples' terms.
  // One block, the currents of a vertex side by side, untouched until the first pass writes
  // each vertex's entries on the thread that traces it (on huge pages: fresh 4 KiB pages cost
  // more than the work on a virtual machine).
  LargeVector<OwnMasks<Mask>> own_masks(n * currents);  // by position in the order
  LargeVector<double> own_sums(n * currents);
  parallel_ranges_reporting(
      groups, progress.head(0.5),
      [&](std::size_t begin, std::size_t end) {
        std::array<GroupRays, C> rays;
        // One current's own samples of a group's vertices, drawn together (2.5 % of three
        // currents on the 1M torus against a vertex at a time): each draw's vertex (its slot in
        // the group), direction and weight.
        ConeSampler::Draw draws[kGroup * kMaxSharedSamples];
        std::uint8_t drawn_by[kGroup * kMaxSharedSamples];
        Vec3 directions[kGroup * kMaxSharedSamples];
        double weights[kGroup * kMaxSharedSamples];
        Vec3 normals[kGroup], origins[kGroup];
        const auto record = [&](std::size_t c, const GroupRays& g) {
          return [&, c](int k, bool lit) {
            const std::size_t at = g.slot[k] * currents + c;
            own_masks[at].traced |= sample_bit<Mask>(g.sample[k]);
            if (!lit) return;
            own_masks[at].open |= sample_bit<Mask>(g.sample[k]);
            own_sums[at] += g.weighted[k];
          };
        };
        const auto trace = [&](std::size_t c) { rays[c].trace(scene, tnear, record(c, rays[c])); };
        for (std::size_t g = begin; g != end; ++g) {
          const std::size_t first = g * kGroup, size = std::min(n, first + kGroup) - first;
          for (std::size_t j = 0; j < size; ++j) {
            normals[j] = frame.normal(first + j);
            origins[j] = frame.position(first + j) + normals[j] * eps;
          }
          // Each current's rays in the order a vertex at a time would give them (vertex, then
          // sample), cut into the same scene calls.
          for (std::size_t c = 0; c < currents; ++c) {
            const Disk& disk = disks[c];
            int m = 0;
            for (std::size_t j = 0; j < size; ++j) {
              const std::size_t i = first + j;
              own_masks[i * currents + c] = {0, 0};
              own_sums[i * currents + c] = 0.0;
              if (faces_away(disk, normals[j])) continue;
              const ConeSampler::Vertex sampler = disk.cone.at(order[i]);
              const int k = frame.factor(i), own_class = frame.own_class(i);
              for (int q = 0, own = disk.class_sizes[k][own_class]; q < own; ++q) {
                draws[m] = sampler.draw(own_class + q * k);
                drawn_by[m++] = static_cast<std::uint8_t>(j);
              }
            }
            disk.cone.directions(draws, m, directions, weights);
            for (int q = 0; q < m; ++q) {
              const std::size_t j = drawn_by[q], i = first + j;
              const double cos = dot(directions[q], normals[j]);
              const double weighted = weights[q] * disk.intensity * cos;
              if (cos <= 0) {
                own_sums[i * currents + c] += weighted;
                continue;
              }
              rays[c].push(origins[j], directions[q], i, draws[q].sample, weighted);
              if (rays[c].m == kBlock) trace(c);
            }
            if (rays[c].m > 0) trace(c);
          }
        }
      },
      group_chunks);

  // Second pass: the other classes, each sample's visibility the mean of the ring's traced ones,
  // weighted by the cosine at its cell's centre C_s (the ring's rays sample the cell at their
  // own jitters, so v's own jittered directions would add nothing but their cost, a third of
  // the stage), else a ray of v's own (traced with the group's).
  // Its rays are few (a vertex traces a borrowed sample only where no one in its ring did), so
  // its groups are larger: with the first pass's groups of 8 most of its scene calls held one
  // or two rays, each costing Embree nearly a whole packet.
  const std::size_t fill_groups = (n + kFillGroup - 1) / kFillGroup;
  const std::size_t fill_chunks = progress_chunks(fill_groups, kSweepVerticesPerChunk / kFillGroup);
  std::vector<BorrowedSamples> borrowed_samples;
  borrowed_samples.reserve(currents);
  for (const Disk& disk : disks) borrowed_samples.emplace_back(disk);
  std::vector<VertexRow> results(currents);
  for (VertexRow& result : results) result.resize(n);
  parallel_ranges_reporting(
      fill_groups, progress.tail(0.5),
      [&](std::size_t begin, std::size_t end) {
        std::array<GroupRays, C> rays;
        // Per current and vertex of the group: its sum over its own and borrowed samples, and
        // apart from it (so that the order of the sum does not depend on when a block is
        // traced) its rays of this pass.
        double fields[C * kFillGroup], filled[C * kFillGroup];
        // Per current: the group's samples its vertices trace themselves (no one in their ring
        // did), and each one's vertex in the group.
        std::array<std::vector<ConeSampler::Draw>, C> own_draws;
        std::array<std::vector<std::uint8_t>, C> own_drawn_by;
        std::vector<Vec3> directions;
        std::vector<double> weights;
        std::size_t group_first = 0;
        const auto trace = [&](std::size_t c) {
          GroupRays& g = rays[c];
          g.trace(scene, tnear, [&](int k, bool shone) {
            if (shone) filled[c * kFillGroup + (g.slot[k] - group_first)] += g.weighted[k];
          });
        };
        for (std::size_t i = begin * kFillGroup, stop = std::min(n, end * kFillGroup); i < stop; ++i) {
          if (i % kFillGroup == 0) group_first = i;
          const std::size_t v = order[i];
          const Vec3 normal = frame.normal(i);
          const auto ring = frame.ring(i);  // positions in the order, as the own samples are kept
          const int k = frame.factor(i);
          for (std::size_t c = 0; c < currents; ++c) {
            const Disk& disk = disks[c];
            const BorrowedSamples& b = borrowed_samples[c];
            double& f = fields[c * kFillGroup + (i - group_first)];
            f = filled[c * kFillGroup + (i - group_first)] = 0;
            if (length_squared(normal) > 0 && disk.behind(normal)) f = disk.behind_field(normal);
            if (faces_away(disk, normal)) continue;
            const std::uint64_t borrowed = b.all & ~b.class_bits[k][frame.own_class(i)];
            // Which samples some of the ring saw lit, and which some saw shadowed.
            std::uint64_t lit_any = 0, dark_any = 0;
            for (std::uint32_t u : ring) {
              const OwnMasks<Mask>& theirs = own_masks[u * currents + c];
              lit_any |= theirs.open;
              dark_any |= theirs.traced & ~theirs.open;
            }
            // Which samples face the surface at their cell's centre: all where the whole disk
            // is in front of it, else by the sign of each cosine.
            std::uint64_t facing = b.all;
            if (!(dot(disk.axis, normal) > disk.sin_max)) facing = b.facing(normal);
            // Borrowed samples facing the surface that no one in the ring traced are v's own
            // jittered rays, as without sharing; where the ring disagrees, S is the ring's mean;
            // the rest have S = 1 (lit for all that traced it, or still water) or S = 0.
            const std::uint64_t own_rays = facing & borrowed & ~(lit_any | dark_any);
            const std::uint64_t split = facing & borrowed & lit_any & dark_any;
            const std::uint64_t whole = borrowed & ~own_rays & ~split & (~facing | lit_any);
            double sum = own_sums[i * currents + c] + dot(b.weighted_sum(whole), normal);
            for (std::uint64_t bits = split; bits != 0; bits &= bits - 1) {
              const int s = std::countr_zero(bits);
              int seen = 0, shone = 0;
              for (std::uint32_t u : ring) {
                const OwnMasks<Mask>& theirs = own_masks[u * currents + c];
                seen += static_cast<int>((theirs.traced >> s) & 1);
                shone += static_cast<int>((theirs.open >> s) & 1);
              }
              sum += b.centre_terms[s] * dot(b.centre(s), normal) * (static_cast<double>(shone) / seen);
            }
            f = sum;
            if (own_rays == 0) continue;
            const ConeSampler::Vertex sampler = disk.cone.at(v);
            for (std::uint64_t bits = own_rays; bits != 0; bits &= bits - 1) {
              own_draws[c].push_back(sampler.draw(std::countr_zero(bits)));
              own_drawn_by[c].push_back(static_cast<std::uint8_t>(i - group_first));
            }
          }
          if ((i + 1) % kFillGroup == 0 || i + 1 == stop) {
            for (std::size_t c = 0; c < currents; ++c) {
              // The group's own rays, drawn together, each added to its vertex's sum after the
              // rest of it or traced, in the order of vertex and sample.
              const Disk& disk = disks[c];
              const int m = static_cast<int>(own_draws[c].size());
              directions.resize(own_draws[c].size());
              weights.resize(own_draws[c].size());
              disk.cone.directions(own_draws[c].data(), m, directions.data(), weights.data());
              for (int q = 0; q < m; ++q) {
                const std::size_t slot = group_first + own_drawn_by[c][q];
                const Vec3 normal_q = frame.normal(slot);
                const double own_c = dot(directions[q], normal_q);
                if (own_c <= 0) {
                  fields[c * kFillGroup + own_drawn_by[c][q]] += weights[q] * disk.intensity * own_c;
                  continue;
                }
                rays[c].push(frame.position(slot) + normal_q * eps, directions[q], slot,
                             own_draws[c][q].sample, weights[q] * disk.intensity * own_c);
                if (rays[c].m == kBlock) trace(c);
              }
              own_draws[c].clear();
              own_drawn_by[c].clear();
              if (rays[c].m > 0) trace(c);
              for (std::size_t j = group_first; j <= i; ++j)
                results[c][order[j]] = static_cast<float>(fields[c * kFillGroup + (j - group_first)] +
                                                          filled[c * kFillGroup + (j - group_first)]);
            }
          }
        }
      },
      fill_chunks);
  return results;
}

template <class Mask>
std::vector<VertexRow> sweep_of(const SurfaceMesh& mesh, const RayScene& scene, std::span<const Disk> disks,
                                std::span<const std::uint32_t> order, const VisitFrame& frame,
                                Progress::Span progress) {
  switch (disks.size()) {
    case 1: return share_rays<1, Mask>(mesh, scene, disks, order, frame, progress);
    case 2: return share_rays<2, Mask>(mesh, scene, disks, order, frame, progress);
    case 3: return share_rays<3, Mask>(mesh, scene, disks, order, frame, progress);
    default: return share_rays<4, Mask>(mesh, scene, disks, order, frame, progress);
  }
}

}  // namespace

std::vector<VertexRow> compute_currents(const SurfaceMesh& mesh, const RayScene& scene,
                                        std::span<const Current> currents, int samples,
                                        std::span<const std::uint64_t> seeds, Progress::Span progress,
                                        std::span<const std::uint32_t> visit_order_given,
                                        const RaySharing* sharing, const VisitFrame* given_frame) {
  if (seeds.size() != currents.size())
    throw InvalidInput("currents: " + std::to_string(seeds.size()) + " seeds for " +
                       std::to_string(currents.size()) + " currents");
  for (const Current& current : currents) validate(current, samples);
  if (sharing && sharing->factor.size() != mesh.vertex_count())
    throw InvalidInput("current: the ray sharing plan is for another mesh");

  LargeVector<std::uint32_t> order_storage;
  const std::span<const std::uint32_t> order = visit_order(mesh, visit_order_given, order_storage);
  std::vector<Disk> disks;
  disks.reserve(currents.size());
  for (std::size_t k = 0; k < currents.size(); ++k) disks.emplace_back(currents[k], samples, seeds[k]);

  // Which currents share rays (those with at most kMaxSharedSamples samples, where a plan is
  // active); the rest trace every sample, one after the other. Progress by each one's share.
  std::vector<std::size_t> shared, traced;
  for (std::size_t k = 0; k < disks.size(); ++k)
    (sharing && sharing->active() && disks[k].count <= kMaxSharedSamples ? shared : traced).push_back(k);
  std::vector<VertexRow> results(currents.size());
  const double share = 1.0 / static_cast<double>(std::max<std::size_t>(1, currents.size()));
  double at = 0;
  for (std::size_t k : traced) {
    results[k] = trace_every_sample(mesh, scene, disks[k], order, progress.part(at, at + share));
    at += share;
  }
  if (!shared.empty()) {
    std::optional<VisitFrame> own_frame;
    const VisitFrame& frame = visit_frame(mesh, order, *sharing, given_frame, own_frame);
    std::vector<Disk> shared_disks;
    shared_disks.reserve(shared.size());
    for (std::size_t k : shared) shared_disks.push_back(disks[k]);
    for (std::size_t first = 0; first < shared.size(); first += kMaxSweep) {
      const std::size_t sweep = std::min(kMaxSweep, shared.size() - first);
      const double end = at + share * static_cast<double>(sweep);
      const Progress::Span part = progress.part(at, std::min(1.0, end));
      const std::span<const Disk> batch(shared_disks.data() + first, sweep);
      const auto all_within = [&](int most) {
        return std::all_of(batch.begin(), batch.end(), [&](const Disk& d) { return d.count <= most; });
      };
      std::vector<VertexRow> rows =
          all_within(16)   ? sweep_of<std::uint16_t>(mesh, scene, batch, order, frame, part)
          : all_within(32) ? sweep_of<std::uint32_t>(mesh, scene, batch, order, frame, part)
                           : sweep_of<std::uint64_t>(mesh, scene, batch, order, frame, part);
      for (std::size_t j = 0; j < sweep; ++j) results[shared[first + j]] = std::move(rows[j]);
      at = end;
    }
  }
  return results;
}

VertexRow compute_current(const SurfaceMesh& mesh, const RayScene& scene,
                          const Current& current, int samples, std::uint64_t seed,
                          Progress::Span progress,
                          std::span<const std::uint32_t> visit_order_given,
                          const RaySharing* sharing) {
  std::vector<VertexRow> rows = compute_currents(mesh, scene, std::span(&current, 1), samples,
                                                 std::span(&seed, 1), progress, visit_order_given,
                                                 sharing);
  return std::move(rows.front());
}

}  // namespace corrode
