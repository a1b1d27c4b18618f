#include "core/fields/salt_noise.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "core/mesh/shape_generators.h"
#include "core/util/errors.h"
#include "core/util/random.h"

namespace corrode {
namespace {

VertexRow salt_of(const SurfaceMesh& mesh, double scale, std::uint64_t seed) {
  Progress progress;
  return compute_salt(mesh, scale, seed, Progress::Span(progress, 0, 1, "salt"));
}

SurfaceMesh scaled(const SurfaceMesh& mesh, double k) {
  std::vector<Vec3> positions = mesh.positions();
  for (Vec3& p : positions) p *= k;
  return SurfaceMesh(positions, mesh.triangles());
}

// Pearson correlation of two samples.
double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) ma += a[i], mb += b[i];
  ma /= static_cast<double>(a.size());
  mb /= static_cast<double>(b.size());
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

TEST(SaltNoise, SameSeedIsBitIdenticalDifferentSeedsDiffer) {
  const SurfaceMesh mesh = shapes::icosphere(1.0, 4);
  const VertexRow a = salt_of(mesh, 0.3, 7);
  const VertexRow b = salt_of(mesh, 0.3, 7);
  EXPECT_EQ(a, b);
  VertexRow serial;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    serial = salt_of(mesh, 0.3, 7);
  }
  EXPECT_EQ(a, serial);
  const VertexRow c = salt_of(mesh, 0.3, 8);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) differ += a[i] != c[i];
  EXPECT_GT(differ, a.size() * 9 / 10);
  std::vector<double> da(a.begin(), a.end()), dc(c.begin(), c.end());
  EXPECT_LT(std::abs(correlation(da, dc)), 0.2);
}

TEST(SaltNoise, GradientNoiseIsZeroOnTheLatticeAndBounded) {
  const SolidNoise noise(3);
  EXPECT_EQ(noise.gradient({0, 0, 0}), 0.0);
  EXPECT_EQ(noise.gradient({5, -2, 17}), 0.0);
  Random random(1, 2);
  for (int i = 0; i < 100000; ++i) {
    const Vec3 p{random.uniform() * 600 - 300, random.uniform() * 600 - 300, random.uniform() * 600 - 300};
    const double g = noise.gradient(p), f = noise.fractal(p);
    ASSERT_GE(g, -1.0);
    ASSERT_LE(g, 1.0);
    ASSERT_GE(f, -1.0);
    ASSERT_LE(f, 1.0);
  }
}

TEST(SaltNoise, FractalIsTheSameOnEveryBuildOfIt) {
  // fractal() runs an AVX2 build of its body where the CPU has one; gradient() is the baseline
  // build. The fBm summed here from gradient() must give fractal()'s bits, far from the origin
  // and beyond the lattice clamp (4e15 cells) too.
  const SolidNoise noise(11);
  Random random(11, 3);
  for (int i = 0; i < 20000; ++i) {
    const double reach = i % 3 == 0 ? 1e3 : (i % 3 == 1 ? 1e-2 : 1e16);
    const Vec3 p{(random.uniform() - 0.5) * reach, (random.uniform() - 0.5) * reach, (random.uniform() - 0.5) * reach};
    double sum = 0, amplitude = 1, frequency = 1, total = 0;
    for (int o = 0; o < 5; ++o) {
      sum += amplitude * noise.gradient(p * frequency + noise.octave_offset(o));
      total += amplitude;
      amplitude *= 0.5;
      frequency *= 2.0;
    }
    const double expected = sum / total, got = noise.fractal(p);
    ASSERT_EQ(std::memcmp(&expected, &got, sizeof got), 0) << i << ": " << expected << " against " << got;
  }
}

TEST(SaltNoise, FillsTheUnitRangeWithLittleClipping) {
  const SurfaceMesh mesh = shapes::icosphere(10.0, 6);  // 40962 vertices over many features
  VertexRow s = salt_of(mesh, 1.0, 11);
  double mean = 0;
  std::size_t clipped = 0;
  for (float x : s) {
    ASSERT_GE(x, 0.0f);
    ASSERT_LE(x, 1.0f);
    mean += x;
    clipped += x == 0.0f || x == 1.0f;
  }
  mean /= static_cast<double>(s.size());
  std::sort(s.begin(), s.end());
  const float p05 = s[s.size() / 20], p95 = s[s.size() * 19 / 20];
  EXPECT_NEAR(mean, 0.5, 0.05);
  EXPECT_LT(p05, 0.25f);
  EXPECT_GT(p95, 0.75f);
  EXPECT_LT(static_cast<double>(clipped) / static_cast<double>(s.size()), 0.05);
}

TEST(SaltNoise, NearbyPointsAgreeFarPointsDecorrelate) {
  const SolidNoise noise(5);
  Random random(9, 1);
  std::vector<double> base, near, far;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 p{random.uniform() * 100, random.uniform() * 100, random.uniform() * 100};
    const Vec3 dir = normalized(Vec3{random.uniform() - 0.5, random.uniform() - 0.5, random.uniform() - 0.5});
    base.push_back(noise.fractal(p));
    near.push_back(noise.fractal(p + dir * 0.01));
    far.push_back(noise.fractal(p + dir * 10.0));
  }
  EXPECT_GT(correlation(base, near), 0.95);
  EXPECT_LT(std::abs(correlation(base, far)), 0.05);
}

TEST(SaltNoise, ScalingMeshAndScaleTogetherChangesNothing) {
  const SurfaceMesh mesh = shapes::torus(2.0, 0.5, 64, 24);
  const VertexRow base = salt_of(mesh, 0.4, 21);
  // A power of two scales exactly, so the values are bit-identical.
  EXPECT_EQ(salt_of(scaled(mesh, 4.0), 1.6, 21), base);
  // Other factors agree to rounding.
  const VertexRow other = salt_of(scaled(mesh, 0.037), 0.4 * 0.037, 21);
  for (std::size_t i = 0; i < base.size(); ++i) ASSERT_NEAR(other[i], base[i], 1e-5f);
}

TEST(SaltNoise, AbsurdlySmallScalesStayFiniteAndInRange) {
  // A scale of 1e-30 m puts the points ~1e28 cells out: the noise saturates rather than
  // turning into NaN (found by fuzzing, tests/fuzz).
  const SurfaceMesh mesh = shapes::plane(0.1, 4);
  for (const double scale : {1e-30, 1e-300, 5e-324}) {
    for (const float s : salt_of(mesh, scale, 4)) {
      ASSERT_TRUE(std::isfinite(s)) << scale;
      ASSERT_GE(s, 0.0f);
      ASSERT_LE(s, 1.0f);
    }
  }
  const SolidNoise noise(4);
  EXPECT_TRUE(std::isfinite(noise.fractal({1e300, -1e300, 3e20})));
}

TEST(SaltNoise, RejectsBadScaleAndSettings) {
  const SurfaceMesh mesh = shapes::plane(1, 2);
  EXPECT_THROW(salt_of(mesh, 0, 1), InvalidInput);
  EXPECT_THROW(salt_of(mesh, -2, 1), InvalidInput);
  EXPECT_THROW(salt_of(mesh, std::nan(""), 1), InvalidInput);
  EXPECT_THROW(SolidNoise(1, 0), InvalidInput);
  EXPECT_THROW(SolidNoise(1, 4, 2.0, 1.5), InvalidInput);
}

}  // namespace
}  // namespace corrode
