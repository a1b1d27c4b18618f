#include "core/bake/uv_rasterizer.h"

#include <gtest/gtest.h>

#include <limits>

#include "core/bake/margin_padding.h"
#include "core/util/errors.h"

namespace corrode {
namespace {

// A unit square in the plane, two triangles, with UVs covering the left half of the texture.
struct HalfSquare {
  SurfaceMesh mesh{{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {{{0, 1, 2}}, {{0, 2, 3}}}};
  std::vector<float> uvs{0, 0, 0.5f, 0, 0.5f, 1, /**/ 0, 0, 0.5f, 1, 0, 1};
};

TexelCoverage cover(const HalfSquare& s, int w, int h) {
  Progress progress;
  return rasterize_uvs(s.mesh, s.uvs, w, h, Progress::Span(progress, 0, 1, "bake"));
}

TEST(UvRasterizer, CoversExactlyTheIslandAndInterpolates) {
  const HalfSquare s;
  const TexelCoverage c = cover(s, 8, 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x) EXPECT_EQ(c.triangle[y * 8 + x] >= 0, x < 4) << x << "," << y;
  // A field equal to the vertex's x coordinate reads u * 2 inside the island.
  const std::vector<float> field{0, 1, 1, 0};
  const std::vector<float> baked = bake_vertex_field(s.mesh, c, field);
  for (int x = 0; x < 4; ++x) EXPECT_NEAR(baked[x], (x + 0.5) / 8 * 2, 1e-6);
}

TEST(UvRasterizer, UvsFarOutsideTheSquareCoverNothingAndDoNotOverflow) {
  HalfSquare s;
  s.uvs = {1e27f, 1e27f, 2e27f, 1e27f, 2e27f, 2e27f, /**/ -1e27f, -1e27f, 0.5f, 0.5f, -2e27f, 1e27f};
  const TexelCoverage c = cover(s, 8, 8);
  // The first triangle lies far off the square; the second one crosses it and covers texels.
  int covered_by_first = 0, covered_by_second = 0;
  for (std::int32_t t : c.triangle) {
    covered_by_first += t == 0;
    covered_by_second += t == 1;
  }
  EXPECT_EQ(covered_by_first, 0);
  EXPECT_GT(covered_by_second, 0);
}

TEST(UvRasterizer, RowZeroIsTheBottomOfTheImage) {
  // A field equal to the vertex's y coordinate (= v): small in row 0, large in the last row.
  const HalfSquare s;
  const TexelCoverage c = cover(s, 8, 4);
  const std::vector<float> baked = bake_vertex_field(s.mesh, c, std::vector<float>{0, 0, 1, 1});
  EXPECT_NEAR(baked[0], 0.125, 1e-6);
  EXPECT_NEAR(baked[3 * 8], 0.875, 1e-6);
}

TEST(UvRasterizer, MarginFillsTexelsOutsideTheIslandWithItsValues) {
  const HalfSquare s;
  const TexelCoverage c = cover(s, 8, 4);
  TexelImage image{8, 4, {"x"}, {bake_vertex_field(s.mesh, c, std::vector<float>{0, 1, 1, 0})}};
  dilate(image, c, 2);
  for (int y = 0; y < 4; ++y) {
    EXPECT_NEAR(image.channels[0][y * 8 + 4], image.channels[0][y * 8 + 3], 1e-6);  // copied outward
    EXPECT_GT(image.channels[0][y * 8 + 5], 0.f);                                    // second pass
    EXPECT_EQ(image.channels[0][y * 8 + 6], 0.f);                                    // beyond the margin
  }
}

TEST(UvRasterizer, OverlappingUvsKeepTheLowerTriangle) {
  SurfaceMesh mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{{0, 1, 2}}, {{0, 1, 3}}});
  const std::vector<float> uvs{0, 0, 1, 0, 0, 1, /**/ 0, 0, 1, 0, 0, 1};
  Progress progress;
  const TexelCoverage c = rasterize_uvs(mesh, uvs, 4, 4, Progress::Span(progress, 0, 1, "bake"));
  for (std::int32_t t : c.triangle) EXPECT_LE(t, 0);
}

TEST(UvRasterizer, RefusesBadInput) {
  const HalfSquare s;
  Progress progress;
  EXPECT_THROW(rasterize_uvs(s.mesh, std::vector<float>(5), 8, 8, Progress::Span(progress, 0, 1, "b")), InvalidInput);
  EXPECT_THROW(rasterize_uvs(s.mesh, s.uvs, 0, 8, Progress::Span(progress, 0, 1, "b")), InvalidInput);
  EXPECT_THROW(rasterize_uvs(s.mesh, s.uvs, 65536, 8, Progress::Span(progress, 0, 1, "b")), InvalidInput);
  std::vector<float> nan_uvs = s.uvs;
  nan_uvs[3] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(rasterize_uvs(s.mesh, nan_uvs, 8, 8, Progress::Span(progress, 0, 1, "b")), InvalidInput);
}

}  // namespace
}  // namespace corrode
