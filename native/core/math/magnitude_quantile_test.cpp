#include "core/math/magnitude_quantile.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

namespace corrode {
namespace {

// What the tendencies took before: nth_element on a copy of the magnitudes.
float reference(const std::vector<float>& values, std::size_t k) {
  std::vector<float> m(values.size());
  std::transform(values.begin(), values.end(), m.begin(), [](float x) { return std::fabs(x); });
  std::nth_element(m.begin(), m.begin() + static_cast<std::ptrdiff_t>(k), m.end());
  return m[k];
}

void expect_same_bits(const std::vector<float>& values, std::size_t k) {
  const float want = reference(values, k);
  for (int threads : {1, 2}) {
    const float got = tbb::task_arena(threads).execute([&] { return kth_smallest_magnitude(values, k); });
    EXPECT_EQ(std::bit_cast<std::uint32_t>(got), std::bit_cast<std::uint32_t>(want))
        << "n " << values.size() << " k " << k << " threads " << threads << ": " << got << " vs " << want;
  }
}

// Curvature-like rows: signed, spread over several octaves, some exactly zero.
std::vector<float> curvature_like(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> spread(0.f, 3.f);
  std::vector<float> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = i % 97 == 0 ? (i % 2 ? -0.f : 0.f) : std::exp(spread(rng)) * (rng() % 2 ? 1.f : -1.f);
  return v;
}

TEST(KthSmallestMagnitude, TheSameBitsAsSelectingOnACopy) {
  // Below and above the length from which it counts bits, at the ends and at the 95th percentile.
  for (std::size_t n : {1u, 7u, 5000u, 32767u, 32768u, 50000u, 500000u}) {
    const std::vector<float> v = curvature_like(n, static_cast<unsigned>(n));
    for (std::size_t k : {std::size_t{0}, n / 2, static_cast<std::size_t>(0.95 * static_cast<double>(n - 1)), n - 1})
      expect_same_bits(v, k);
  }
}

TEST(KthSmallestMagnitude, RowsOfOneValueAndOfFewValues) {
  // A flat plate's curvature is 0 everywhere: the whole row falls in one prefix.
  expect_same_bits(std::vector<float>(100000, 0.f), 95000);
  expect_same_bits(std::vector<float>(100000, -2.5f), 3);
  std::vector<float> few(200000);
  for (std::size_t i = 0; i < few.size(); ++i) few[i] = static_cast<float>(i % 5) - 2.f;
  for (std::size_t k : {0u, 79999u, 80000u, 159999u, 160000u, 199999u}) expect_same_bits(few, k);
}

TEST(KthSmallestMagnitude, NeighbouringFloatsAndInfinitiesAreTold) {
  // Magnitudes one ulp apart share every counted prefix bit and differ only in the low bits.
  std::vector<float> v(100000);
  float x = 1.f;
  for (std::size_t i = 0; i < v.size(); ++i) {
    v[i] = i % 2 ? -x : x;
    x = std::nextafter(x, 2.f);
  }
  v[17] = std::numeric_limits<float>::infinity();
  v[18] = -std::numeric_limits<float>::infinity();
  std::shuffle(v.begin(), v.end(), std::mt19937(5));
  for (std::size_t k : {0u, 1u, 50000u, 95000u, 99998u, 99999u}) expect_same_bits(v, k);
  EXPECT_EQ(kth_smallest_magnitude(v, 99999), std::numeric_limits<float>::infinity());
}

TEST(KthSmallestMagnitude, RefusesARankPastTheEnd) {
  const std::vector<float> v = {1.f, 2.f};
  EXPECT_THROW(kth_smallest_magnitude(v, 2), std::out_of_range);
  EXPECT_THROW(kth_smallest_magnitude(std::vector<float>{}, 0), std::out_of_range);
}

}  // namespace
}  // namespace corrode
