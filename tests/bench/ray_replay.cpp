#include "ray_replay.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>

#include "core/fields/accessibility.h"
#include "core/fields/ray_sampling.h"

namespace corrode::bench {

namespace {

// The rays per scene call of each stage (kBlock in accessibility.cpp and current.cpp).
constexpr int kAccessibilityBlock = 16;
constexpr int kCurrentBlock = 16;
constexpr std::size_t kRaysPerChunk = std::size_t{1} << 20;  // bounds the replay's memory

// Time spent in body(i) for i in [0, n), run in parallel like the stages' loops.
template <class Body>
Seconds timed_parallel(std::size_t n, Body&& body) {
  const Stopwatch watch;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 64),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) body(i);
                    });
  return watch.elapsed();
}

template <class Body>
void parallel(std::size_t n, Body&& body) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) body(i);
                    });
}

}  // namespace

Replay replay_accessibility(const SurfaceMesh& mesh, const RayScene& scene, double max_radius,
                            int rays, std::uint64_t seed, std::span<const std::uint32_t> order) {
  Replay out;
  out.field.assign(mesh.vertex_count(), 0.0f);
  if (max_radius == 0) return out;
  const double eps = ray_epsilon(mesh);
  const float tnear = static_cast<float>(eps);
  // No larger than the mesh: small meshes would otherwise clear buffers for a million rays.
  const std::size_t chunk = std::clamp<std::size_t>(kRaysPerChunk / kAccessibilityBlock, 1,
                                                    mesh.vertex_count());
  std::vector<Vec3> origins(chunk * kAccessibilityBlock), directions(chunk * kAccessibilityBlock);
  std::vector<double> cos_theta(chunk * kAccessibilityBlock), best(chunk), lift(chunk);
  std::vector<float> tfar(chunk * kAccessibilityBlock), distance(chunk * kAccessibilityBlock);
  const std::unique_ptr<bool[]> occluded(new bool[chunk * kAccessibilityBlock]);
  std::vector<char> active(chunk);

  for (std::size_t first = 0; first < mesh.vertex_count(); first += chunk) {
    const std::size_t n = std::min(chunk, mesh.vertex_count() - first);
    for (std::size_t i = 0; i < n; ++i) {
      active[i] = length_squared(mesh.vertex_normal(order[first + i])) > 0;
      best[i] = max_radius;
      lift[i] = accessibility_lift(mesh, order[first + i], eps);
    }
    for (int start = 0; start < rays; start += kAccessibilityBlock) {
      const int m = std::min(kAccessibilityBlock, rays - start);
      parallel(n, [&](std::size_t i) {
        if (!active[i]) return;
        const std::size_t v = order[first + i];
        const Vec3& normal = mesh.vertex_normal(v);
        const HemisphereSampler sampler(normal, rays, seed, v);
        for (int k = 0; k < m; ++k) {
          const std::size_t j = i * kAccessibilityBlock + k;
          origins[j] = mesh.position(v) + normal * lift[i];
          directions[j] = sampler.direction(start + k, cos_theta[j]);
          tfar[j] = static_cast<float>(accessibility_reach(best[i], cos_theta[j], lift[i]));
        }
      });
      out.closest += timed_parallel(n, [&](std::size_t i) {
        if (!active[i]) return;
        const std::size_t j = i * kAccessibilityBlock;
        scene.intersect(static_cast<std::size_t>(m), &origins[j], &directions[j], tnear, &tfar[j],
                        &distance[j]);
      });
      out.occluded += timed_parallel(n, [&](std::size_t i) {
        if (!active[i]) return;
        const std::size_t j = i * kAccessibilityBlock;
        scene.occluded(static_cast<std::size_t>(m), &origins[j], &directions[j], tnear, &tfar[j],
                       &occluded[j]);
      });
      for (std::size_t i = 0; i < n; ++i) {
        if (!active[i]) continue;
        out.rays += static_cast<std::size_t>(m);
        for (int k = 0; k < m; ++k) {
          const std::size_t j = i * kAccessibilityBlock + k;
          if (std::isfinite(distance[j]))
            best[i] = std::min(best[i], tangent_sphere_bound(distance[j], cos_theta[j], lift[i]));
        }
      }
    }
    for (std::size_t i = 0; i < n; ++i)
      if (active[i]) out.field[order[first + i]] = static_cast<float>(best[i]);
  }
  return out;
}

Replay replay_current(const SurfaceMesh& mesh, const RayScene& scene, const Current& current,
                      int samples, std::uint64_t seed, std::span<const std::uint32_t> order) {
  Replay out;
  out.field.assign(mesh.vertex_count(), 0.0f);
  const Vec3 axis = -normalized(current.direction);
  const double cos_max = std::cos(current.spread_degrees * std::numbers::pi / 180.0);
  const int count = current.spread_degrees == 0 ? 1 : samples;
  const double sin_max = std::sqrt(std::max(0.0, 1.0 - cos_max * cos_max));
  const double mean_cos = (1.0 + cos_max) / 2.0;
  const double eps = ray_epsilon(mesh);
  const float tnear = static_cast<float>(eps);
  const std::size_t stride = static_cast<std::size_t>(count);
  const std::size_t chunk = std::clamp<std::size_t>(kRaysPerChunk / stride, 1, mesh.vertex_count());
  std::vector<Vec3> origins(chunk * stride), directions(chunk * stride);
  std::vector<double> weighted(chunk * stride), away(chunk);
  const std::vector<float> tfar(chunk * stride, std::numeric_limits<float>::infinity());
  const std::unique_ptr<bool[]> occluded(new bool[chunk * stride]);
  std::vector<int> traced(chunk);

  const ConeSampler cone(axis, cos_max, count, seed);
  for (std::size_t first = 0; first < mesh.vertex_count(); first += chunk) {
    const std::size_t n = std::min(chunk, mesh.vertex_count() - first);
    parallel(n, [&](std::size_t i) {
      const std::size_t v = order[first + i];
      const Vec3& normal = mesh.vertex_normal(v);
      traced[i] = 0;
      away[i] = 0;
      if (length_squared(normal) == 0) return;
      const double facing = dot(axis, normal);
      if (facing <= -sin_max) {  // the disk lies wholly behind the surface: no rays
        away[i] = current.intensity * facing * mean_cos;
        return;
      }
      const ConeSampler::Vertex sampler = cone.at(v);
      for (int s = 0; s < count; ++s) {
        double weight;
        const Vec3 d = sampler.direction(s, weight);
        const double c = dot(d, normal);
        if (c <= 0) {
          away[i] += weight * current.intensity * c;
          continue;
        }
        const std::size_t j = i * stride + static_cast<std::size_t>(traced[i]++);
        origins[j] = mesh.position(v) + normal * eps;
        directions[j] = d;
        weighted[j] = weight * current.intensity * c;
      }
    });
    out.occluded += timed_parallel(n, [&](std::size_t i) {
      for (int s = 0; s < traced[i]; s += kCurrentBlock) {
        const std::size_t j = i * stride + static_cast<std::size_t>(s);
        scene.occluded(static_cast<std::size_t>(std::min(kCurrentBlock, traced[i] - s)), &origins[j],
                       &directions[j], tnear, &tfar[j], &occluded[j]);
      }
    });
    for (std::size_t i = 0; i < n; ++i) {
      double field = away[i];
      for (int s = 0; s < traced[i]; ++s) {
        const std::size_t j = i * stride + static_cast<std::size_t>(s);
        if (!occluded[j]) field += weighted[j];
      }
      out.rays += static_cast<std::size_t>(traced[i]);
      out.field[order[first + i]] = static_cast<float>(field);
    }
  }
  return out;
}

}  // namespace corrode::bench
