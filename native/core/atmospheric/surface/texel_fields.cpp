#include "core/atmospheric/surface/texel_fields.h"

#include <algorithm>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/appearance/blender_noise.h"
#include "core/atmospheric/surface/texel_front.h"
#include "core/util/random.h"

namespace corrode {

namespace {

// Standard deviation of the Noise Texture's Fac at Roughness 0.5 by Detail (its mean is 0.5;
// tests/python/test_look.py measures the same numbers for the look).
constexpr double kDeviation[] = {0.1323, 0.0987, 0.0867, 0.0814};

// The inverse of the standard normal's upper tail: z with P(Z > z) = p (Acklam's rational fit,
// |error| < 1.2e-9), for the pit sites' threshold.
double upper_quantile(double p) {
  p = std::clamp(p, 1e-12, 1 - 1e-12);
  const double q = 1 - p;  // the lower-tail probability
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                                 1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                                 6.680131188771972e+01,  -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                                 -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                                 3.754408661907416e+00};
  const auto tail = [&](double x) {
    const double t = std::sqrt(-2 * std::log(x));
    return (((((c[0] * t + c[1]) * t + c[2]) * t + c[3]) * t + c[4]) * t + c[5]) /
           ((((d[0] * t + d[1]) * t + d[2]) * t + d[3]) * t + 1);
  };
  if (q < 0.02425) return tail(q);
  if (q > 1 - 0.02425) return -tail(1 - q);
  const double r = q - 0.5, r2 = r * r;
  return (((((a[0] * r2 + a[1]) * r2 + a[2]) * r2 + a[3]) * r2 + a[4]) * r2 + a[5]) * r /
         (((((b[0] * r2 + b[1]) * r2 + b[2]) * r2 + b[3]) * r2 + b[4]) * r2 + 1);
}

}  // namespace

TexelFields::TexelFields(const SurfaceMesh& mesh, const TexelSurface& surface, const TexelFieldSettings& s)
    : low_(1 - s.susceptibility_spread), step_(2 * s.susceptibility_spread / 127) {
  const std::size_t n = surface.count();
  cells_.resize(n);
  if (!s.wetness.empty()) wet_.resize(n);
  // The seed moves the fields by metres, so two seeds give unrelated patterns.
  Random random(s.seed, 0x7e1f);
  const Vec3 shift{random.uniform() * 40 - 20, random.uniform() * 40 - 20, random.uniform() * 40 - 20};
  const double pit_threshold = upper_quantile(s.pit_share);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const tbb::blocked_range<std::size_t>& range) {
    NoiseTexture patches({1 / s.susceptibility_length, 3, 0.5}), sites({1 / s.pit_length, 1, 0.5}),
        clusters({1 / s.cluster_length, 1, 0.5});
    for (std::size_t k = range.begin(); k != range.end(); ++k) {
      const Vec3 p = texel_centre(mesh, surface, k) + shift;
      const double z = (patches.fac(p) - 0.5) / kDeviation[3];
      const int level = static_cast<int>(std::lround(63.5 + 63.5 * std::clamp(z / 2.5, -1.0, 1.0)));
      std::uint8_t cell = static_cast<std::uint8_t>(std::clamp(level, 0, 127));
      if (s.pit_share > 0) {
        const double site = (sites.fac(p + Vec3{7.3, -2.9, 4.1}) - 0.5) / kDeviation[1];
        const double cluster = (clusters.fac(p + Vec3{-6.2, 8.4, -1.7}) - 0.5) / kDeviation[1];
        if ((site + 0.8 * cluster) / std::sqrt(1 + 0.64) > pit_threshold) cell |= 0x80;
      }
      cells_[k] = cell;
      if (!s.wetness.empty()) {
        const Triangle& tri = mesh.triangle(surface.triangle(k));
        const float* b = surface.barycentric(k);
        double k_wet = 0;
        for (int c = 0; c < 3; ++c) k_wet += std::max(0.0f, b[c]) * s.wetness[tri[c]];
        wet_[k] = static_cast<std::uint8_t>(std::clamp(std::lround(16 * std::log2(std::max(1.0, k_wet))), 0l, 64l));
      }
    }
  });
}

}  // namespace corrode
