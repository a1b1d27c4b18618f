#include "core/fields/accessibility.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "core/fields/progress_chunks.h"
#include "core/fields/ray_sampling.h"
#include "core/fields/ray_sharing.h"
#include "core/fields/visit_frame.h"
#include "core/mesh/spatial_order.h"
#include "core/util/errors.h"
#include "core/util/large_buffer.h"
#include "core/util/parallel.h"

namespace corrode {

namespace {

// Rays per scene call, all from the vertex (packets share the origin). Between blocks the
// segments shrink to the best sphere so far, so later blocks traverse less of the scene
// (blocks of 8 measured no faster: most rays on open surfaces hit nothing).
constexpr int kBlock = 16;
static_assert(kBlock <= kSampleBatch);

}  // namespace

namespace {

// accessibility_lift of a vertex at p whose ring's positions position_of(w) gives: from the mesh,
// or from its copy in the visiting order (the same positions in the same ring order, the same bits).
template <class PositionOf>
double lift_over_ring(const Vec3& p, std::span<const std::uint32_t> ring, PositionOf&& position_of,
                      double epsilon) {
  double sum = 0;
  for (std::uint32_t w : ring) sum += length(position_of(w) - p);
  const double mean_edge = ring.empty() ? 0.0 : sum / static_cast<double>(ring.size());
  return std::max(epsilon, 0.1 * mean_edge);
}

}  // namespace

double accessibility_lift(const SurfaceMesh& mesh, std::size_t v, double epsilon) {
  return lift_over_ring(mesh.position(v), mesh.vertex_neighbours(v),
                        [&](std::uint32_t w) -> const Vec3& { return mesh.position(w); }, epsilon);
}

double tangent_sphere_bound(double distance, double cos_theta, double lift) {
  const double along_normal = lift + distance * cos_theta;  // (x-p).N, > 0 for hemisphere rays
  const double squared = lift * lift + 2.0 * lift * distance * cos_theta + distance * distance;
  return squared / (2.0 * along_normal);
}

double accessibility_reach(double radius, double cos_theta, double lift) {
  // The larger root in d of tangent_sphere_bound(d) = radius is at most this.
  return 2.0 * radius * cos_theta + std::sqrt(2.0 * radius * lift);
}

namespace {

// One block of rays, set up once per range of vertices rather than zeroed for every vertex.
struct RayBlock {
  Vec3 origins[kBlock], directions[kBlock];
  double cos_theta[kBlock];
  float tfar[kBlock], distance[kBlock];
};

// Where one vertex's rays start.
struct RayOrigin {
  Vec3 p, n, origin;
  double lift = 0;
  bool active = false;  // false for an isolated vertex or a zero cap: no sphere
};

bool has_sphere(const Vec3& normal, double max_radius) {
  return length_squared(normal) > 0 && max_radius > 0;
}

// Of a vertex at p with normal n, its lift taken by lift() only where it has a sphere.
template <class Lift>
RayOrigin ray_origin(const Vec3& p, const Vec3& n, double max_radius, Lift&& lift) {
  RayOrigin o;
  o.p = p;
  o.n = n;
  o.active = has_sphere(n, max_radius);
  if (!o.active) return o;
  o.lift = lift();
  o.origin = o.p + o.n * o.lift;
  return o;
}

RayOrigin ray_origin(const SurfaceMesh& mesh, std::size_t v, double eps, double max_radius) {
  return ray_origin(mesh.position(v), mesh.vertex_normal(v), max_radius,
                    [&] { return accessibility_lift(mesh, v, eps); });
}

// Traces samples first, first + stride, ... (count of them) from o, each block's segments cut
// to where a hit could still lower `best`, and returns the new best; on_hit(x) sees every hit.
template <class OnHit>
double trace_samples(const RayScene& scene, const HemisphereSampler& sampler, const RayOrigin& o,
                     float tnear, double best, int first, int stride, int count, RayBlock& b,
                     OnHit&& on_hit) {
  std::fill(b.origins, b.origins + kBlock, o.origin);
  for (int start = 0; start < count; start += kBlock) {
    const int m = std::min(kBlock, count - start);
    sampler.directions(first + start * stride, m, b.directions, b.cos_theta, stride);
    for (int k = 0; k < m; ++k)
      b.tfar[k] = static_cast<float>(accessibility_reach(best, b.cos_theta[k], o.lift));
    scene.intersect(static_cast<std::size_t>(m), b.origins, b.directions, tnear, b.tfar, b.distance);
    for (int k = 0; k < m; ++k) {
      if (!std::isfinite(b.distance[k])) continue;
      best = std::min(best, tangent_sphere_bound(b.distance[k], b.cos_theta[k], o.lift));
      on_hit(o.origin + b.directions[k] * static_cast<double>(b.distance[k]));
    }
  }
  return best;
}

struct HitPoint {
  float x, y, z;
};

// The hit points of every vertex's own samples, for its neighbours to bound their spheres with.
// Left unwritten until the first pass writes each vertex's entries on the thread that traces
// it (large ones on huge pages: fresh pages cost more than the work on a virtual machine).
struct SharedHits {
  LargeVector<std::size_t> start;    // per vertex, into points (room for all its own samples)
  LargeVector<std::uint8_t> count;   // hits found (<= kMaxSharedSamples)
  LargeVector<std::uint8_t> traced;  // samples traced
  LargeVector<HitPoint> points;
};

}  // namespace

double sphere_bound_through(const Vec3& p, const Vec3& n, const Vec3& x) {
  const Vec3 q = x - p;
  const double along = dot(q, n);
  return along > 0 ? length_squared(q) / (2.0 * along) : std::numeric_limits<double>::infinity();
}

VertexRow compute_accessibility(const SurfaceMesh& mesh, const RayScene& scene,
                                double max_radius, int rays, std::uint64_t seed,
                                Progress::Span progress,
                                std::span<const std::uint32_t> visit_order_given,
                                const RaySharing* sharing, const VisitFrame* given_frame) {
  if (!std::isfinite(max_radius) || max_radius < 0)
    throw InvalidInput("accessibility: max_radius must be finite and >= 0, got " +
                       std::to_string(max_radius));
  if (rays < 1)
    throw InvalidInput("accessibility: rays must be >= 1, got " + std::to_string(rays));
  if (sharing && sharing->factor.size() != mesh.vertex_count())
    throw InvalidInput("accessibility: the ray sharing plan is for another mesh");

  LargeVector<std::uint32_t> order_storage;
  const std::span<const std::uint32_t> order = visit_order(mesh, visit_order_given, order_storage);
  VertexRow result(mesh.vertex_count(), 0.0f);
  const double eps = ray_epsilon(mesh);
  const float tnear = static_cast<float>(eps);
  // Few chunks: each ends in a join where threads wait for the slowest's last vertices, which
  // at 1k vertices per chunk cost a tenth of the stage on 10k-100k triangle meshes.
  const std::size_t chunks = progress_chunks(mesh.vertex_count(), kRayVerticesPerChunk);
  const auto no_hit_kept = [](const Vec3&) {};

  if (!sharing || !sharing->active() || rays > kMaxSharedSamples) {
    parallel_ranges_reporting(
        mesh.vertex_count(), progress,
        [&](std::size_t begin, std::size_t end) {
          RayBlock block;
          for (std::size_t i = begin; i != end; ++i) {
            const std::size_t v = order[i];
            const RayOrigin o = ray_origin(mesh, v, eps, max_radius);
            if (!o.active) continue;
            const HemisphereSampler sampler(o.n, rays, seed, v);
            result[v] = static_cast<float>(
                trace_samples(scene, sampler, o, tnear, max_radius, 0, 1, rays, block, no_hit_kept));
          }
        },
        chunks);
    return result;
  }

  // Shared rays (ray_sharing.h), reading the mesh through its copy in the visiting order
  // (visit_frame.h) and keeping each vertex's hits at its place in that order. First pass: each
  // vertex traces its own class of samples and keeps its hit points.
  std::optional<VisitFrame> own_frame;
  const VisitFrame& frame = visit_frame(mesh, order, *sharing, given_frame, own_frame);
  const std::size_t n = mesh.vertex_count();
  const auto own_count = [&](std::size_t i) { return RaySharing::class_size(frame.own_class(i), frame.factor(i), rays); };
  // Where vertex order[i]'s rays start, from the copy.
  const auto origin_at = [&](std::size_t i) {
    const Vec3 p = frame.position(i);
    return ray_origin(p, frame.normal(i), max_radius, [&] {
      return lift_over_ring(p, frame.ring(i), [&](std::uint32_t u) { return frame.position(u); }, eps);
    });
  };
  SharedHits hits;
  hits.start.resize(n + 1);
  hits.start[0] = 0;
  for (std::size_t i = 0; i < n; ++i) hits.start[i + 1] = hits.start[i] + static_cast<std::size_t>(own_count(i));
  hits.count.resize(n);
  hits.traced.resize(n);
  hits.points.resize(hits.start[n]);
  parallel_ranges_reporting(
      n, progress.head(0.6),
      [&](std::size_t begin, std::size_t end) {
        RayBlock block;
        for (std::size_t i = begin; i != end; ++i) {
          const std::size_t v = order[i];
          hits.count[i] = hits.traced[i] = 0;
          const RayOrigin o = origin_at(i);
          if (!o.active) continue;
          const HemisphereSampler sampler(o.n, rays, seed, v);
          const int own = own_count(i);
          HitPoint* kept = hits.points.data() + hits.start[i];
          int found = 0;
          result[v] = static_cast<float>(trace_samples(
              scene, sampler, o, tnear, max_radius, frame.own_class(i), frame.factor(i), own, block,
              [&](const Vec3& x) {
                kept[found++] = {static_cast<float>(x.x), static_cast<float>(x.y), static_cast<float>(x.z)};
              }));
          hits.count[i] = static_cast<std::uint8_t>(found);
          hits.traced[i] = static_cast<std::uint8_t>(own);
        }
      },
      chunks);
  // Second pass: the ring's hits bound each sphere too; a vertex whose ring traced fewer samples
  // than it would have traces its other classes itself. Each vertex reads and writes only its
  // own result (its neighbours' come in through their hits), so it is updated in place.
  parallel_ranges_reporting(
      n, progress.tail(0.6),
      [&](std::size_t begin, std::size_t end) {
        RayBlock block;
        for (std::size_t i = begin; i != end; ++i) {
          const std::size_t v = order[i];
          const Vec3 normal = frame.normal(i);
          if (!has_sphere(normal, max_radius)) continue;
          const Vec3 p = frame.position(i);
          double best = result[v];
          int traced = hits.traced[i];
          for (std::uint32_t u : frame.ring(i)) {
            traced += hits.traced[u];
            const HitPoint* x = hits.points.data() + hits.start[u];
            for (int h = 0; h < hits.count[u]; ++h)
              best = std::min(best, sphere_bound_through(p, normal, Vec3{x[h].x, x[h].y, x[h].z}));
          }
          if (traced < rays) {
            const RayOrigin o = origin_at(i);
            const HemisphereSampler sampler(o.n, rays, seed, v);
            const int k = frame.factor(i);
            for (int c = 0; c < k; ++c) {
              if (c == frame.own_class(i)) continue;
              best = trace_samples(scene, sampler, o, tnear, best, c, k, RaySharing::class_size(c, k, rays), block,
                                   no_hit_kept);
            }
          }
          result[v] = static_cast<float>(best);
        }
      },
      chunks);
  return result;
}

}  // namespace corrode
