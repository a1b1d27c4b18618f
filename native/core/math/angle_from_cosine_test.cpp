#include "core/math/angle_from_cosine.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace corrode {
namespace {

TEST(AngleFromCosine, WithinTheBoundOfStdAcosOverTheWholeRange) {
  double worst = 0;
  for (int i = -2000000; i <= 2000000; ++i) {
    const double x = i / 2e6;
    worst = std::max(worst, std::abs(angle_from_cosine(x) - std::acos(x)));
  }
  EXPECT_LT(worst, 2.3e-8);
  EXPECT_GT(worst, 1e-9);  // it is the approximation, not std::acos
}

TEST(AngleFromCosine, SmallAnglesKeepTheirRelativeAccuracyNearZero) {
  // Sliver corners: acos(1 - e) ~ sqrt(2 e), read to about 1e-8 of itself (near pi only the
  // absolute bound holds: the angle is pi less a small one).
  for (double angle : {1e-6, 1e-4, 1e-2}) {
    const double x = std::cos(angle);  // std::acos(x) is the reference: x itself is rounded
    EXPECT_NEAR(angle_from_cosine(x) / std::acos(x), 1.0, 2e-8) << angle;
    EXPECT_NEAR(angle_from_cosine(-x), std::acos(-x), 2.3e-8) << angle;
  }
}

TEST(AngleFromCosine, EndsAndOutOfRangeInputs) {
  EXPECT_EQ(angle_from_cosine(1.0), 0.0);
  EXPECT_DOUBLE_EQ(angle_from_cosine(-1.0), std::numbers::pi);
  EXPECT_NEAR(angle_from_cosine(0.0), std::numbers::pi / 2, 2.3e-8);
  // Rounding can push a normalised dot product just past 1: it reads as the end, never NaN.
  EXPECT_EQ(angle_from_cosine(1.0 + 1e-15), 0.0);
  EXPECT_DOUBLE_EQ(angle_from_cosine(-1.0 - 1e-15), std::numbers::pi);
  EXPECT_FALSE(std::isnan(angle_from_cosine(std::numeric_limits<double>::quiet_NaN())));
}

}  // namespace
}  // namespace corrode
