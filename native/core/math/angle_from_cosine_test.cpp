#include "core/math/angle_from_cosine.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include "core/math/vec3.h"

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

TEST(AngleFromCosine, AnglesBetweenPairsGiveTheBitsOfVec3sCorner) {
  // What a mesh's corner computed before: Vec3's dot and lengths, then the angle.
  std::vector<Vec3> a, b;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> coordinate(-2.0, 2.0);
  for (int i = 0; i < 5000; ++i) {
    a.push_back({coordinate(rng), coordinate(rng), coordinate(rng)});
    b.push_back({coordinate(rng), coordinate(rng), coordinate(rng)});
  }
  // Parallel, opposite, at right angles, a zero edge (a degenerate corner), slivers, extreme scales.
  const Vec3 u{0.3, -0.2, 0.9};
  for (const auto& [p, q] : std::vector<std::pair<Vec3, Vec3>>{
           {u, u * 2.0}, {u, -u}, {{1, 0, 0}, {0, 1, 0}}, {{0, 0, 0}, u}, {{0, 0, 0}, {0, 0, 0}},
           {{1, 1e-9, 0}, {1, -1e-9, 0}}, {u * 1e-150, u * 1e150}, {{1e-300, 0, 0}, {0, 1e-300, 0}}}) {
    a.push_back(p);
    b.push_back(q);
  }
  std::vector<double> c[6];
  for (std::size_t i = 0; i < a.size(); ++i) {
    c[0].push_back(a[i].x), c[1].push_back(a[i].y), c[2].push_back(a[i].z);
    c[3].push_back(b[i].x), c[4].push_back(b[i].y), c[5].push_back(b[i].z);
  }
  const VectorPairs pairs{c[0].data(), c[1].data(), c[2].data(), c[3].data(), c[4].data(), c[5].data()};
  for (const int count : {static_cast<int>(a.size()), 1, 3, 4, 5, 7, 16}) {
    std::vector<double> angles(static_cast<std::size_t>(count));
    angles_between(pairs, count, angles.data());
    for (int k = 0; k < count; ++k) {
      const std::size_t i = static_cast<std::size_t>(k);
      const double want = angle_from_cosine(dot(a[i], b[i]) / (std::sqrt(length_squared(a[i])) * std::sqrt(length_squared(b[i]))));
      ASSERT_EQ(std::memcmp(&angles[i], &want, sizeof want), 0) << "pair " << k << " of " << count;
    }
  }
}

}  // namespace
}  // namespace corrode
