#include "ray_replay.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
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
constexpr std::size_t kCurrentGroup = 8;  // kGroup in current.cpp: vertices whose shared rays go together
constexpr std::size_t kCurrentFillGroup = 64;  // kFillGroup: the same in the second pass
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


namespace {

struct Rays {
  std::vector<Vec3> origins, directions;
  std::vector<float> tfar;
  std::vector<double> cos_theta;  // accessibility: per ray; currents: unused
  void push(const Vec3& o, const Vec3& d, float far, double c = 0) {
    origins.push_back(o);
    directions.push_back(d);
    tfar.push_back(far);
    cos_theta.push_back(c);
  }
};

}  // namespace

Replay replay_accessibility_shared(const SurfaceMesh& mesh, const RayScene& scene, double max_radius,
                                   int rays, std::uint64_t seed, std::span<const std::uint32_t> order,
                                   const RaySharing& plan) {
  Replay out;
  const std::size_t n = mesh.vertex_count();
  out.field.assign(n, 0.0f);
  if (max_radius == 0) return out;
  const double eps = ray_epsilon(mesh);
  const float tnear = static_cast<float>(eps);
  std::vector<double> best(n, max_radius), lift(n, 0);
  std::vector<char> active(n);
  std::vector<std::vector<std::array<float, 3>>> hits(n);  // in float, as the stage keeps them
  for (std::size_t v = 0; v < n; ++v) {
    active[v] = length_squared(mesh.vertex_normal(v)) > 0;
    if (active[v]) lift[v] = accessibility_lift(mesh, v, eps);
  }
  // Traces sample lists of the given vertices block by block as the stage does (each block's
  // segments cut by the vertex's best so far); only the scene calls are timed.
  const auto trace = [&](const std::vector<std::uint32_t>& vertices,
                         const std::function<int(std::size_t v, int i)>& sample_of,
                         const std::function<int(std::size_t v)>& count_of, bool keep_hits) {
    const std::size_t m = vertices.size();
    std::vector<Vec3> origins(m * kAccessibilityBlock), directions(m * kAccessibilityBlock);
    std::vector<double> cos_theta(m * kAccessibilityBlock);
    std::vector<float> tfar(m * kAccessibilityBlock), distance(m * kAccessibilityBlock);
    int most = 0;
    for (std::uint32_t v : vertices) most = std::max(most, count_of(v));
    for (int start = 0; start < most; start += kAccessibilityBlock) {
      std::vector<int> lanes(m, 0);
      parallel(m, [&](std::size_t i) {
        const std::size_t v = vertices[i];
        const int count = std::min(kAccessibilityBlock, count_of(v) - start);
        if (count <= 0) return;
        lanes[i] = count;
        const Vec3& normal = mesh.vertex_normal(v);
        const HemisphereSampler sampler(normal, rays, seed, v);
        for (int k = 0; k < count; ++k) {
          const std::size_t j = i * kAccessibilityBlock + k;
          origins[j] = mesh.position(v) + normal * lift[v];
          directions[j] = sampler.direction(sample_of(v, start + k), cos_theta[j]);
          tfar[j] = static_cast<float>(accessibility_reach(best[v], cos_theta[j], lift[v]));
        }
      });
      out.closest += timed_parallel(m, [&](std::size_t i) {
        if (lanes[i] == 0) return;
        const std::size_t j = i * kAccessibilityBlock;
        scene.intersect(static_cast<std::size_t>(lanes[i]), &origins[j], &directions[j], tnear,
                        &tfar[j], &distance[j]);
      });
      for (std::size_t i = 0; i < m; ++i) {
        const std::size_t v = vertices[i];
        out.rays += static_cast<std::size_t>(lanes[i]);
        for (int k = 0; k < lanes[i]; ++k) {
          const std::size_t j = i * kAccessibilityBlock + k;
          if (!std::isfinite(distance[j])) continue;
          best[v] = std::min(best[v], tangent_sphere_bound(distance[j], cos_theta[j], lift[v]));
          if (!keep_hits) continue;
          const Vec3 x = origins[j] + directions[j] * static_cast<double>(distance[j]);
          hits[v].push_back({static_cast<float>(x.x), static_cast<float>(x.y), static_cast<float>(x.z)});
        }
      }
    }
  };
  std::vector<std::uint32_t> all;
  for (std::uint32_t v : order)
    if (active[v]) all.push_back(v);
  trace(all, [&](std::size_t v, int i) { return plan.own_sample(v, i); },
        [&](std::size_t v) { return plan.own_count(v, rays); }, true);
  std::vector<std::uint32_t> short_rings;
  for (std::uint32_t v : all) {
    best[v] = static_cast<float>(best[v]);
    int traced = plan.own_count(v, rays);
    for (std::uint32_t u : mesh.vertex_neighbours(v)) {
      if (active[u]) traced += plan.own_count(u, rays);
      for (const std::array<float, 3>& x : hits[u])
        best[v] = std::min(best[v], sphere_bound_through(mesh.position(v), mesh.vertex_normal(v), Vec3{x[0], x[1], x[2]}));
    }
    if (traced < rays) short_rings.push_back(v);
  }
  // Vertices whose ring traced too few samples trace their other classes, one class after another.
  for (int c = 0; c < 4; ++c) {
    std::vector<std::uint32_t> these;
    for (std::uint32_t v : short_rings)
      if (c < plan.factor[v] && c != plan.own_sample(v, 0)) these.push_back(v);
    trace(these, [&](std::size_t v, int i) { return c + i * plan.factor[v]; },
          [&](std::size_t v) { return RaySharing::class_size(c, plan.factor[v], rays); }, false);
  }
  for (std::uint32_t v : all) out.field[v] = static_cast<float>(best[v]);
  return out;
}

Replay replay_current_shared(const SurfaceMesh& mesh, const RayScene& scene, const Current& current,
                             int samples, std::uint64_t seed, std::span<const std::uint32_t> order,
                             const RaySharing& plan) {
  Replay out;
  const std::size_t n = mesh.vertex_count();
  out.field.assign(n, 0.0f);
  const Vec3 axis = -normalized(current.direction);
  const double cos_max = std::cos(current.spread_degrees * std::numbers::pi / 180.0);
  const int count = current.spread_degrees == 0 ? 1 : samples;
  const double sin_max = std::sqrt(std::max(0.0, 1.0 - cos_max * cos_max));
  const double mean_cos = (1.0 + cos_max) / 2.0;
  const double eps = ray_epsilon(mesh);
  const float tnear = static_cast<float>(eps);
  const ConeSampler cone(axis, cos_max, count, seed);
  const std::size_t groups = (n + kCurrentGroup - 1) / kCurrentGroup;
  const auto faces_away = [&](const Vec3& normal) {
    return length_squared(normal) == 0 || dot(axis, normal) <= -sin_max;
  };
  // Each group's rays in the stage's order, cut into its scene calls (at most a block, never
  // across groups), then traced with only the calls timed.
  struct Call {
    std::size_t first;
    int count;
  };
  const auto run = [&](const Rays& r, const std::vector<Call>& calls, std::vector<char>& lit) {
    const std::unique_ptr<bool[]> occluded(new bool[std::max<std::size_t>(1, r.origins.size())]);
    out.occluded += timed_parallel(calls.size(), [&](std::size_t c) {
      scene.occluded(static_cast<std::size_t>(calls[c].count), &r.origins[calls[c].first],
                     &r.directions[calls[c].first], tnear, &r.tfar[calls[c].first], &occluded[calls[c].first]);
    });
    lit.resize(r.origins.size());
    for (std::size_t j = 0; j < r.origins.size(); ++j) lit[j] = !occluded[j];
    out.rays += r.origins.size();
  };
  const auto cut = [](std::vector<Call>& calls, std::size_t group_start, std::size_t end) {
    for (std::size_t at = group_start; at < end; at += kCurrentBlock)
      calls.push_back({at, static_cast<int>(std::min<std::size_t>(kCurrentBlock, end - at))});
  };
  const float far = std::numeric_limits<float>::infinity();
  // First pass.
  Rays own;
  std::vector<Call> own_calls;
  struct Term {
    std::uint32_t vertex;
    int sample;
    double weighted;
  };
  std::vector<Term> own_of;  // per ray
  std::vector<double> own_still(n, 0.0), own_lit(n, 0.0);
  for (std::size_t g = 0; g < groups; ++g) {
    const std::size_t group_start = own.origins.size();
    for (std::size_t i = g * kCurrentGroup; i < std::min(n, (g + 1) * kCurrentGroup); ++i) {
      const std::size_t v = order[i];
      const Vec3& normal = mesh.vertex_normal(v);
      if (faces_away(normal)) continue;
      const ConeSampler::Vertex sampler = cone.at(v);
      for (int j = 0, k = plan.own_count(v, count); j < k; ++j) {
        const int s = plan.own_sample(v, j);
        double weight;
        const Vec3 d = sampler.direction(s, weight);
        const double c = dot(d, normal);
        const double weighted = weight * current.intensity * c;
        if (c <= 0) {
          own_still[v] += weighted;
          continue;
        }
        own.push(mesh.position(v) + normal * eps, d, far);
        own_of.push_back({static_cast<std::uint32_t>(v), s, weighted});
      }
    }
    cut(own_calls, group_start, own.origins.size());
  }
  std::vector<char> lit;
  run(own, own_calls, lit);
  std::vector<std::uint64_t> traced(n, 0), open(n, 0);
  for (std::size_t j = 0; j < own_of.size(); ++j) {
    const Term& t = own_of[j];
    traced[t.vertex] |= std::uint64_t{1} << t.sample;
    if (!lit[j]) continue;
    open[t.vertex] |= std::uint64_t{1} << t.sample;
    own_lit[t.vertex] += t.weighted;
  }
  // Second pass: the other classes' samples, borrowed from the ring, then those no one traced.
  std::vector<double> field(n, 0);
  Rays fill;
  std::vector<Call> fill_calls;
  std::vector<std::pair<std::uint32_t, double>> fill_of;  // (vertex, weighted term)
  const std::size_t fill_groups = (n + kCurrentFillGroup - 1) / kCurrentFillGroup;
  for (std::size_t g = 0; g < fill_groups; ++g) {
    const std::size_t group_start = fill.origins.size();
    for (std::size_t i = g * kCurrentFillGroup; i < std::min(n, (g + 1) * kCurrentFillGroup); ++i) {
      const std::size_t v = order[i];
      const Vec3& normal = mesh.vertex_normal(v);
      if (length_squared(normal) > 0 && dot(axis, normal) <= -sin_max)
        field[v] = current.intensity * dot(axis, normal) * mean_cos;
      if (faces_away(normal)) continue;
      field[v] = own_still[v] + own_lit[v];
      const ConeSampler::Vertex sampler = cone.at(v);
      const int k = plan.factor[v];
      // The borrowed samples in sample order (the stage's order of rays), each weighed by
      // the cosine at its cell's centre. The stage sums them by subsets (the same terms).
      for (int s = 0; s < count; ++s) {
        if (s % k == plan.own_sample(v, 0)) continue;
        double weight;
        const double c = dot(cone.centre(s, weight), normal);
        const std::uint64_t bit = std::uint64_t{1} << s;
        int seen = 0, shone = 0;
        for (std::uint32_t u : mesh.vertex_neighbours(v)) {
          seen += (traced[u] & bit) != 0;
          shone += (open[u] & bit) != 0;
        }
        if (c <= 0) {
          field[v] += weight * current.intensity * c;
        } else if (seen > 0) {
          field[v] += weight * current.intensity * c * (static_cast<double>(shone) / seen);
        } else {
          const Vec3 d = sampler.direction(s, weight);  // v's own sample
          const double own_c = dot(d, normal);
          if (own_c <= 0) {
            field[v] += weight * current.intensity * own_c;
            continue;
          }
          fill.push(mesh.position(v) + normal * eps, d, far);
          fill_of.emplace_back(static_cast<std::uint32_t>(v), weight * current.intensity * own_c);
        }
      }
    }
    cut(fill_calls, group_start, fill.origins.size());
  }
  run(fill, fill_calls, lit);
  std::vector<double> filled(n, 0);  // summed apart, as the stage does
  for (std::size_t j = 0; j < fill_of.size(); ++j)
    if (lit[j]) filled[fill_of[j].first] += fill_of[j].second;
  for (std::size_t v = 0; v < n; ++v) out.field[v] = static_cast<float>(field[v] + filled[v]);
  return out;
}

}  // namespace corrode::bench
