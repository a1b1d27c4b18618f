#include "core/bake/tangent_frames.h"

#include <gtest/gtest.h>

#include "core/atmospheric/surface/uv_test_meshes.h"
#include "core/util/errors.h"

namespace corrode {
namespace {

Vec3 tangent_of(const CornerFrames& f, std::size_t corner) {
  return {f.tangents[4 * corner], f.tangents[4 * corner + 1], f.tangents[4 * corner + 2]};
}

TEST(TangentFrames, PlanarUvsGiveTheUAxisAndTheVAxisAsBitangent) {
  const uv_test::UvMesh plane = uv_test::uv_plane(2.0, 4);
  const CornerFrames f = corner_frames(plane.mesh, plane.uvs, {}, {});
  for (std::size_t c = 0; c < plane.mesh.triangle_count() * 3; ++c) {
    const Vec3 t = tangent_of(f, c);
    EXPECT_NEAR(t.x, 1, 1e-6);
    EXPECT_NEAR(t.y, 0, 1e-6);
    const Vec3 n{f.normals[3 * c], f.normals[3 * c + 1], f.normals[3 * c + 2]};
    const Vec3 b = cross(n, t) * f.tangents[4 * c + 3];
    EXPECT_NEAR(b.y, 1, 1e-6) << "the bitangent follows +v";
  }
}

TEST(TangentFrames, MirroredIslandsFlipTheTangentAndSeamsSplitIt) {
  // With a seam the right half is mirrored in u: its tangent points along -x, the left's along +x,
  // and the vertices on the seam carry one of each.
  const uv_test::UvMesh plane = uv_test::uv_plane(1.0, 4, true);
  const CornerFrames f = corner_frames(plane.mesh, plane.uvs, {}, {});
  for (std::size_t t = 0; t < plane.mesh.triangle_count(); ++t) {
    const bool right = plane.uvs[t * 6] > 0.5f || plane.uvs[t * 6 + 2] > 0.5f || plane.uvs[t * 6 + 4] > 0.5f;
    for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(tangent_of(f, t * 3 + k).x, right ? -1 : 1, 1e-6) << t;
  }
}

TEST(TangentFrames, GivenFramesAreKeptAndCheckedForSize) {
  const uv_test::UvMesh plane = uv_test::uv_plane(1.0, 1);
  const std::size_t m = plane.mesh.triangle_count();
  std::vector<float> tangents(m * 12, 0.f), normals(m * 9, 0.f);
  for (std::size_t c = 0; c < m * 3; ++c) {
    tangents[4 * c + 1] = 1;
    tangents[4 * c + 3] = -0.5f;  // only its sign counts
    normals[3 * c + 2] = 2;       // normalized
  }
  const CornerFrames f = corner_frames(plane.mesh, plane.uvs, normals, tangents);
  EXPECT_EQ(f.tangents[1], 1.f);
  EXPECT_EQ(f.tangents[3], -1.f);
  EXPECT_EQ(f.normals[2], 1.f);
  EXPECT_THROW(corner_frames(plane.mesh, plane.uvs, {}, std::vector<float>(5)), InvalidInput);
  EXPECT_THROW(corner_frames(plane.mesh, plane.uvs, std::vector<float>(5), {}), InvalidInput);
  tangents[0] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(corner_frames(plane.mesh, plane.uvs, {}, tangents), InvalidInput);
}

}  // namespace
}  // namespace corrode
