#include "core/bake/height_to_normal.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/atmospheric/surface/uv_test_meshes.h"

namespace corrode {
namespace {

TexelFrame plane_frame(double metres_per_u, double metres_per_v) {
  TexelFrame f;
  f.normal = {0, 0, 1};
  f.tangent = {1, 0, 0};
  f.bitangent = {0, 1, 0};
  f.dpdu = {metres_per_u, 0, 0};
  f.dpdv = {0, metres_per_v, 0};
  return f;
}

TEST(HeightToNormal, ARampAlongUTiltsTheNormalTowardsMinusX) {
  const Vec3 n = tangent_space_normal(0.5, 0, plane_frame(1, 1));
  EXPECT_NEAR(n.x, -0.5 / std::sqrt(1.25), 1e-12);
  EXPECT_NEAR(n.y, 0, 1e-12);
  const Vec3 up = tangent_space_normal(0, 0.5, plane_frame(1, 1));
  EXPECT_LT(up.y, 0);
}

TEST(HeightToNormal, SlopesAreMeasuredInMetresOnTheSurface) {
  // The same height change per unit of u over twice the distance is half the slope.
  const Vec3 n = tangent_space_normal(1.0, 0, plane_frame(2, 1));
  EXPECT_NEAR(n.x / n.z, -0.5, 1e-12);
}

TEST(HeightToNormal, FlatHeightIsStraightUpAndARampIsSeenEverywhereOnTheIsland) {
  const uv_test::UvMesh plane = uv_test::uv_plane(2.0, 4);  // 2 m per unit of u and v
  Progress progress;
  const int res = 16;
  const TexelCoverage coverage = rasterize_uvs(plane.mesh, plane.uvs, res, res, Progress::Span(progress, 0, 1, "r"));
  const CornerFrames frames = corner_frames(plane.mesh, plane.uvs, {}, {});
  const TexelGeometry geometry(plane.mesh, plane.uvs, frames);
  std::array<FloatPlane, 3> rgb;
  height_to_normal(std::vector<float>(res * res, 0.3f), coverage, geometry, rgb, Progress::Span(progress, 0, 1, "n"));
  for (std::size_t i = 0; i < rgb[0].size(); ++i) {
    EXPECT_EQ(rgb[0][i], 0.5f);
    EXPECT_EQ(rgb[1][i], 0.5f);
    EXPECT_EQ(rgb[2][i], 1.0f);
  }
  // Height rising 0.1 m per texel along u: 0.1 m per 2/16 m = slope 0.8, one-sided at the borders too.
  std::vector<float> ramp(res * res);
  for (int y = 0; y < res; ++y)
    for (int x = 0; x < res; ++x) ramp[static_cast<std::size_t>(y * res + x)] = 0.1f * static_cast<float>(x);
  height_to_normal(ramp, coverage, geometry, rgb, Progress::Span(progress, 0, 1, "n"));
  const double expected = 0.5 - 0.5 * 0.8 / std::sqrt(1 + 0.64);
  for (std::size_t i = 0; i < rgb[0].size(); ++i) {
    EXPECT_NEAR(rgb[0][i], expected, 1e-5) << i;
    EXPECT_NEAR(rgb[1][i], 0.5, 1e-6);
  }
}

}  // namespace
}  // namespace corrode
