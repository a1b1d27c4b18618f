#include "core/bake/boundary_detail.h"

#include <gtest/gtest.h>

#include "core/util/errors.h"

namespace corrode {
namespace {

TEST(BoundaryDetail, ScalesFollowTheObjectsSizeUnlessGiven) {
  const BoundaryDetailSettings s = resolve_boundary_detail({}, 2.0);
  EXPECT_DOUBLE_EQ(s.noise_scale, kNoiseScalePerDiagonal / 2.0);
  EXPECT_DOUBLE_EQ(s.scale_bump_scale, kScaleBumpScaleFactor * s.noise_scale);
  BoundaryDetailSettings given;
  given.noise_scale = 3;
  given.scale_bump_scale = 5;
  EXPECT_DOUBLE_EQ(resolve_boundary_detail(given, 2.0).noise_scale, 3);
  EXPECT_DOUBLE_EQ(resolve_boundary_detail(given, 2.0).scale_bump_scale, 5);
}

TEST(BoundaryDetail, RefusesSettingsOutOfRange) {
  BoundaryDetailSettings s;
  s.edge_noise = 1.5;
  EXPECT_THROW(resolve_boundary_detail(s, 1), InvalidInput);
  s = {};
  s.edge_band = 0;
  EXPECT_THROW(resolve_boundary_detail(s, 1), InvalidInput);
  s = {};
  s.noise_detail = 20;
  EXPECT_THROW(resolve_boundary_detail(s, 1), InvalidInput);
}

TEST(BoundaryDetail, TheBoundaryLiesAtHalfCoverageWithoutNoiseAndMovesWithIt) {
  EXPECT_LT(boundary_value(0.49, 0.5, 0.5), 0);
  EXPECT_GT(boundary_value(0.51, 0.5, 0.5), 0);
  EXPECT_GT(boundary_value(0.4, 0.9, 0.5), 0);  // noise pushes rust out past the plain boundary
  EXPECT_LT(boundary_value(0.6, 0.1, 0.5), 0);
}

TEST(BoundaryDetail, TheRidgeIsASineInsideTheBandAndZeroElsewhere) {
  BoundaryDetailSettings s;
  s.edge_band = 0.2;
  s.edge_bump = 1e-5;
  EXPECT_EQ(edge_bump_height(-0.1, s), 0);
  EXPECT_NEAR(edge_bump_height(0.1, s), 1e-5, 1e-12);
  EXPECT_NEAR(edge_bump_height(0.05, s), 1e-5 * std::sqrt(0.5), 1e-12);
  EXPECT_EQ(edge_bump_height(0.2, s), 0);
  EXPECT_EQ(edge_bump_height(0.45, s), 0);
}

TEST(BoundaryDetail, FullyCoveredPointsNeedNoNoiseOnlyWhenTheyCannotReachTheRidge) {
  BoundaryDetailSettings s;
  s.edge_noise = 0.5;
  s.edge_band = 0.15;
  EXPECT_FALSE(interior_needs_edge_noise(s));  // f >= 0.25 > W
  // Checked against the rule itself: f(c = 1) over every noise value stays beyond the band.
  for (double n = 0; n <= 1.0; n += 0.01) EXPECT_GE(boundary_value(1.0, n, s.edge_noise), s.edge_band);
  s.edge_band = 0.3;
  EXPECT_TRUE(interior_needs_edge_noise(s));
  s.edge_band = 0.1;
  s.edge_noise = 1;
  EXPECT_TRUE(interior_needs_edge_noise(s));
}

}  // namespace
}  // namespace corrode
