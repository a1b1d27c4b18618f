#include "core/bake/texel_map_sampler.h"

#include <gtest/gtest.h>

#include <vector>

#include "core/util/errors.h"

namespace corrode {
namespace {

TEST(TexelMapSampler, SameSizeReadsTheTexelItself) {
  const std::vector<float> v{1, 2, 3, 4, 5, 6};
  const TexelLayer layer{"loss", 3, 2, v};
  const TexelMapSampler s(layer, nullptr, 3, 2);
  EXPECT_EQ(s.at(0, 0), 1.f);
  EXPECT_EQ(s.at(2, 1), 6.f);
}

TEST(TexelMapSampler, UpsamplingIsBilinearForLayersAndNearestForAgeAndHole) {
  const std::vector<float> v{0, 1};  // 2 x 1
  const TexelLayer loss_layer{"loss", 2, 1, v};  // the sampler refers to the layer: it must outlive it
  const TexelMapSampler loss(loss_layer, nullptr, 4, 1);
  // Bake texel centres at map x = 0.5, 1.0, 1.5, 2.0 -> offsets -0 .. clamped.
  EXPECT_FLOAT_EQ(loss.at(0, 0), 0.f);
  EXPECT_FLOAT_EQ(loss.at(1, 0), 0.25f);
  EXPECT_FLOAT_EQ(loss.at(2, 0), 0.75f);
  EXPECT_FLOAT_EQ(loss.at(3, 0), 1.f);
  const TexelLayer age_layer{"age", 2, 1, v};
  const TexelMapSampler age(age_layer, nullptr, 4, 1);
  EXPECT_EQ(age.at(1, 0), 0.f);
  EXPECT_EQ(age.at(2, 0), 1.f);
  EXPECT_EQ(resampling_for("hole"), Resampling::nearest);
  EXPECT_EQ(resampling_for("hematite"), Resampling::bilinear);
}

TEST(TexelMapSampler, CoverageKeepsValuesOffTheSurfaceOut) {
  const std::vector<float> v{0, 8}, on{0, 1};
  const TexelLayer layer{"hematite", 2, 1, v}, coverage{"coverage", 2, 1, on};
  const TexelMapSampler s(layer, &coverage, 4, 1);
  EXPECT_FLOAT_EQ(s.at(1, 0), 8.f);  // the off-surface 0 does not darken the border
}

TEST(TexelMapSampler, NearestTakesATexelOnTheSurfaceAtAnIslandsBorder) {
  // 3 x 1: the first texel off the surface (its age 0 is no rust), then ages 5 and 7.
  const std::vector<float> v{0, 5, 7}, on{0, 1, 1};
  const TexelLayer age{"age", 3, 1, v}, coverage{"coverage", 3, 1, on};
  const TexelMapSampler s(age, &coverage, 6, 1);
  EXPECT_EQ(s.at(1, 0), 5.f);  // map x 0.75: nearest is the off-surface texel, its neighbour is taken
  EXPECT_EQ(s.at(2, 0), 5.f);
  EXPECT_EQ(s.at(5, 0), 7.f);
  const TexelMapSampler without(age, nullptr, 6, 1);
  EXPECT_EQ(without.at(1, 0), 0.f);  // without a coverage map, the nearest as it is
}

TEST(TexelMapSampler, RefusesInconsistentMaps) {
  const std::vector<float> v{0, 1, 2};
  EXPECT_THROW(TexelMapSampler(TexelLayer{"loss", 2, 2, v}, nullptr, 4, 4), InvalidInput);
  const std::vector<float> two{0, 1};
  const TexelLayer layer{"loss", 2, 1, two}, coverage{"coverage", 1, 2, two};
  EXPECT_THROW(TexelMapSampler(layer, &coverage, 4, 4), InvalidInput);
}

}  // namespace
}  // namespace corrode
