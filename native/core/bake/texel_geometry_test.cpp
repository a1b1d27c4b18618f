#include "core/bake/texel_geometry.h"

#include <gtest/gtest.h>

namespace corrode {
namespace {

TEST(TexelGeometry, PositionFrameAndSurfaceDistancePerUvUnit) {
  // One triangle of a plane 3 m along x and 1 m along y mapped onto the unit UV square.
  const SurfaceMesh mesh({{0, 0, 0}, {3, 0, 0}, {0, 1, 0}}, {{{0, 1, 2}}});
  const std::vector<float> uvs{0, 0, 1, 0, 0, 1};
  const CornerFrames frames = corner_frames(mesh, uvs, {}, {});
  const TexelGeometry geometry(mesh, uvs, frames);
  const float w[3] = {0.5f, 0.25f, 0.25f};
  const Vec3 p = geometry.position(0, w);
  EXPECT_NEAR(p.x, 0.75, 1e-6);
  EXPECT_NEAR(p.y, 0.25, 1e-6);
  const TexelFrame f = geometry.frame(0, w);
  EXPECT_NEAR(f.normal.z, 1, 1e-9);
  EXPECT_NEAR(f.tangent.x, 1, 1e-6);
  EXPECT_NEAR(f.bitangent.y, 1, 1e-6);
  EXPECT_NEAR(f.dpdu.x, 3, 1e-6);
  EXPECT_NEAR(f.dpdv.y, 1, 1e-6);
  EXPECT_NEAR(dot(f.tangent, f.normal), 0, 1e-9);
}

}  // namespace
}  // namespace corrode
