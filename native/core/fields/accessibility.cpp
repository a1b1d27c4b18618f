#include "core/fields/accessibility.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/fields/ray_sampling.h"
#include "core/fields/progress_chunks.h"
#include "core/mesh/spatial_order.h"
#include "core/util/errors.h"
#include "core/util/parallel.h"

namespace corrode {

namespace {

// Rays per scene call, all from the vertex (packets share the origin). Between blocks the
// segments shrink to the best sphere so far, so later blocks traverse less of the scene
// (blocks of 8 measured no faster: most rays on open surfaces hit nothing).
constexpr int kBlock = 16;
static_assert(kBlock <= kSampleBatch);

}  // namespace

double accessibility_lift(const SurfaceMesh& mesh, std::size_t v, double epsilon) {
  const auto ring = mesh.vertex_neighbours(v);
  double sum = 0;
  for (std::uint32_t w : ring) sum += length(mesh.position(w) - mesh.position(v));
  const double mean_edge = ring.empty() ? 0.0 : sum / static_cast<double>(ring.size());
  return std::max(epsilon, 0.1 * mean_edge);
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

std::vector<float> compute_accessibility(const SurfaceMesh& mesh, const RayScene& scene,
                                         double max_radius, int rays, std::uint64_t seed,
                                         Progress::Span progress,
                                         std::span<const std::uint32_t> visit_order_given) {
  if (!std::isfinite(max_radius) || max_radius < 0)
    throw InvalidInput("accessibility: max_radius must be finite and >= 0, got " +
                       std::to_string(max_radius));
  if (rays < 1)
    throw InvalidInput("accessibility: rays must be >= 1, got " + std::to_string(rays));

  std::vector<std::uint32_t> order_storage;
  const std::span<const std::uint32_t> order = visit_order(mesh, visit_order_given, order_storage);
  std::vector<float> result(mesh.vertex_count(), 0.0f);
  const double eps = ray_epsilon(mesh);
  const float tnear = static_cast<float>(eps);
  // Few chunks: each ends in a join where threads wait for the slowest's last vertices, which
  // at 1k vertices per chunk cost a tenth of the stage on 10k-100k triangle meshes.
  const std::size_t chunks = progress_chunks(mesh.vertex_count(), kRayVerticesPerChunk);
  // One block of rays, set up once per range of vertices rather than zeroed for every vertex.
  struct RayBlock {
    Vec3 origins[kBlock], directions[kBlock];
    double cos_theta[kBlock];
    float tfar[kBlock], distance[kBlock];
  };
  const auto at_vertex = [&](std::size_t v, RayBlock& b) {
    const Vec3& n = mesh.vertex_normal(v);
    if (length_squared(n) == 0 || max_radius == 0) return;  // isolated vertex: no sphere
    const HemisphereSampler sampler(n, rays, seed, v);
    const double lift = accessibility_lift(mesh, v, eps);
    std::fill(b.origins, b.origins + kBlock, mesh.position(v) + n * lift);
    double best = max_radius;
    for (int start = 0; start < rays; start += kBlock) {
      const int m = std::min(kBlock, rays - start);
      sampler.directions(start, m, b.directions, b.cos_theta);
      for (int k = 0; k < m; ++k)
        b.tfar[k] = static_cast<float>(accessibility_reach(best, b.cos_theta[k], lift));
      scene.intersect(static_cast<std::size_t>(m), b.origins, b.directions, tnear, b.tfar,
                      b.distance);
      for (int k = 0; k < m; ++k)
        if (std::isfinite(b.distance[k]))
          best = std::min(best, tangent_sphere_bound(b.distance[k], b.cos_theta[k], lift));
    }
    result[v] = static_cast<float>(best);
  };
  parallel_ranges_reporting(
      mesh.vertex_count(), progress,
      [&](std::size_t begin, std::size_t end) {
        RayBlock block;
        for (std::size_t i = begin; i != end; ++i) at_vertex(order[i], block);
      },
      chunks);
  return result;
}

}  // namespace corrode
