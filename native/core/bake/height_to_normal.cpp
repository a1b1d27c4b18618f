#include "core/bake/height_to_normal.h"

#include <cmath>

#include "core/util/parallel.h"

namespace corrode {

Vec3 tangent_space_normal(double h_u, double h_v, const TexelFrame& f) {
  const double a = dot(f.dpdu, f.dpdu), b = dot(f.dpdu, f.dpdv), c = dot(f.dpdv, f.dpdv);
  const double det = a * c - b * b;
  if (!(det > 0) || !std::isfinite(det)) return {0, 0, 1};
  const double alpha = (c * h_u - b * h_v) / det, beta = (a * h_v - b * h_u) / det;
  const Vec3 g = f.dpdu * alpha + f.dpdv * beta;
  return normalized(Vec3{-dot(g, f.tangent), -dot(g, f.bitangent), 1.0});
}

void height_to_normal(std::span<const float> height, const TexelCoverage& coverage, const TexelGeometry& geometry,
                      std::array<FloatPlane, 3>& rgb, Progress::Span progress) {
  const int w = coverage.width, h = coverage.height;
  const std::size_t texels = coverage.triangle.size();
  for (FloatPlane& plane : rgb) plane.resize(texels);
  // A neighbour counts when it lies on the same surface, next to the texel in space as in UV:
  // islands packed side by side in UV, or the two sides of a seam laid next to each other, are
  // other parts of the object with heights of their own, and a difference across the gap would
  // draw a cliff. A neighbour on the texel's own triangle always counts.
  const auto covered = [&](int x, int y, std::int32_t t, const Vec3& here, double step) {
    if (x < 0 || y < 0 || x >= w || y >= h) return false;
    const std::size_t j = static_cast<std::size_t>(y) * w + x;
    const std::int32_t other = coverage.triangle[j];
    if (other < 0) return false;
    if (other == t) return true;
    return length(geometry.position(other, &coverage.barycentric[3 * j]) - here) <= 2.5 * step;
  };
  // Slope per texel step along one axis from the neighbours that lie on an island.
  const auto slope = [&](std::size_t i, bool before, bool after, std::size_t step) -> double {
    if (before && after) return 0.5 * (static_cast<double>(height[i + step]) - height[i - step]);
    if (after) return static_cast<double>(height[i + step]) - height[i];
    if (before) return static_cast<double>(height[i]) - height[i - step];
    return 0.0;
  };
  parallel_for_reporting(static_cast<std::size_t>(h), progress, [&](std::size_t row) {
    const int y = static_cast<int>(row);
    std::int32_t derivatives_of = -1;  // the triangle whose derivatives are at hand
    SurfaceDerivatives derivatives;
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      const std::int32_t t = coverage.triangle[i];
      rgb[0][i] = 0.5f, rgb[1][i] = 0.5f, rgb[2][i] = 1.0f;  // flat: (0, 0, 1) exactly
      if (t < 0) continue;
      if (t != derivatives_of) {
        derivatives = geometry.derivatives(t);
        derivatives_of = t;
      }
      const Vec3 here = geometry.position(t, &coverage.barycentric[3 * i]);
      const double step_u = length(derivatives.dpdu) / w, step_v = length(derivatives.dpdv) / h;
      const double h_u = slope(i, covered(x - 1, y, t, here, step_u), covered(x + 1, y, t, here, step_u), 1) * w;
      const double h_v = slope(i, covered(x, y - 1, t, here, step_v), covered(x, y + 1, t, here, step_v),
                               static_cast<std::size_t>(w)) * h;
      if (h_u == 0 && h_v == 0) continue;
      const Vec3 n = tangent_space_normal(h_u, h_v, geometry.frame(t, &coverage.barycentric[3 * i], derivatives));
      rgb[0][i] = static_cast<float>(n.x * 0.5 + 0.5);
      rgb[1][i] = static_cast<float>(n.y * 0.5 + 0.5);
      rgb[2][i] = static_cast<float>(n.z * 0.5 + 0.5);
    }
  });
}

}  // namespace corrode
