#include "core/math/angle_from_cosine.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <vector>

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

// The batched form gives angle_from_cosine's bits for every input, in every lane and in the
// remainder past the last four.
TEST(AngleFromCosine, ManyAtOnceGiveTheSameBits) {
  std::vector<double> x = {1.0, -1.0, 0.0, -0.0, 1.0 + 1e-15, -1.0 - 1e-15, 2.0, -3.0, 1e-310, -1e-310,
                           std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity()};
  for (int i = -100000; i <= 100000; ++i) x.push_back(i / 1e5 + i * 1e-12);
  for (const int count : {static_cast<int>(x.size()), 1, 3, 5, 6, 7}) {
    std::vector<double> angles(static_cast<std::size_t>(count));
    angles_from_cosines(x.data(), count, angles.data());
    for (int k = 0; k < count; ++k) {
      const double want = angle_from_cosine(x[static_cast<std::size_t>(k)]);
      ASSERT_EQ(std::memcmp(&angles[static_cast<std::size_t>(k)], &want, sizeof want), 0)
          << "x = " << x[static_cast<std::size_t>(k)] << " of " << count;
    }
  }
}

}  // namespace
}  // namespace corrode
