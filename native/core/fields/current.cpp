#include "core/fields/current.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "core/fields/ray_sampling.h"
#include "core/fields/progress_chunks.h"
#include "core/mesh/spatial_order.h"
#include "core/util/errors.h"
#include "core/util/parallel.h"

namespace corrode {

namespace {

constexpr int kBlock = 16;  // shadow rays per scene call, in packets within the narrow cone

bool finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

}  // namespace

std::vector<float> compute_current(const SurfaceMesh& mesh, const RayScene& scene,
                                   const Current& current, int samples, std::uint64_t seed,
                                   Progress::Span progress,
                                   std::span<const std::uint32_t> visit_order_given) {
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

  std::vector<std::uint32_t> order_storage;
  const std::span<const std::uint32_t> order = visit_order(mesh, visit_order_given, order_storage);
  const ConeSampler cone(axis, cos_max, count, seed);
  std::vector<float> result(mesh.vertex_count(), 0.0f);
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

}  // namespace corrode
