#include "core/appearance/blender_noise.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace corrode {
namespace {

NoiseTextureSettings settings(double scale, double detail, double roughness, bool wrap = true) {
  NoiseTextureSettings s;
  s.scale = scale;
  s.detail = detail;
  s.roughness = roughness;
  s.wrap_coordinates = wrap;
  return s;
}

struct Reference {
  Vec3 position;
  double scale, detail, roughness;
  double fac;
};

// Read from Blender 3.4 EMIT bakes (Cycles, 1 sample) of a plane whose material feeds the Noise
// Texture's Fac (Object coordinates) into an Emission shader; the positions are the texel centres'
// Object coordinates from a second bake of the same plane, so they are the exact float inputs.
constexpr Reference kBlender34[] = {
    {{-0.753093719, 0.528187454, 0.370000005}, 7.3, 3.5, 0.6, 0.4433116},
    {{-1.12809372, 1.46568751, 0.370000005}, 7.3, 3.5, 0.6, 0.5118023},
    {{1.92973435, -0.570218801, 1.10000002}, 2.9, 0.0, 0.5, 0.5883205},
    {{701.390625, -349.359314, 123.25}, 7.3, 3.5, 0.6, 0.3620244},
    // From here on some octave's |position * scale * 2^octave| >= 100000: 4.x differs, below.
    {{1000.39069, -1498.95312, 400}, 7.3, 3.5, 0.6, 0.5252364},
    {{60001.5781, -69999.7656, 50000}, 30.0, 0.0, 0.6, 0.6334524},
};

// The last two points above, read the same way from Blender 4.3 bakes.
constexpr Reference kBlender43Wrapped[] = {
    {{1000.39069, -1498.95312, 400}, 7.3, 3.5, 0.6, 0.5199070},
    {{60001.5781, -69999.7656, 50000}, 30.0, 0.0, 0.6, 0.5418441},
};

TEST(BlenderNoise, MatchesBlender34Bake) {
  for (const Reference& r : kBlender34) {
    EXPECT_NEAR(noise_texture_fac(r.position, settings(r.scale, r.detail, r.roughness, false)), r.fac, 2e-6)
        << r.position.x << " " << r.position.y << " " << r.position.z;
  }
  // Where no octave reaches 100000 the 4.x behaviour gives the same.
  for (int i = 0; i < 4; ++i) {
    const Reference& r = kBlender34[i];
    EXPECT_NEAR(noise_texture_fac(r.position, settings(r.scale, r.detail, r.roughness, true)), r.fac, 2e-6);
  }
}

TEST(BlenderNoise, MatchesBlender43BakeWhereTheVersionsDiffer) {
  for (const Reference& r : kBlender43Wrapped) {
    EXPECT_NEAR(noise_texture_fac(r.position, settings(r.scale, r.detail, r.roughness, true)), r.fac, 2e-6);
    EXPECT_GT(std::fabs(noise_texture_fac(r.position, settings(r.scale, r.detail, r.roughness, false)) - r.fac),
              1e-3);
  }
}

TEST(BlenderNoise, VersionsAgreeBelowTheWrap) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coordinate(-600.0, 600.0);
  const NoiseTextureSettings wrapped = settings(10.0, 3.5, 0.7, true), plain = settings(10.0, 3.5, 0.7, false);
  // 600 * 10 * 2^4 = 96000 < 100000.
  for (int i = 0; i < 20000; ++i) {
    const Vec3 p{coordinate(rng), coordinate(rng), coordinate(rng)};
    ASSERT_EQ(noise_texture_fac(p, wrapped), noise_texture_fac(p, plain));
  }
}

TEST(BlenderNoise, RangeAndMean) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> coordinate(-40.0, 40.0);
  for (double detail : {0.0, 2.5, 15.0}) {
    for (double roughness : {0.0, 0.5, 1.0}) {
      const NoiseTextureSettings s = settings(4.0, detail, roughness);
      double sum = 0, lo = 1, hi = 0;
      constexpr int kCount = 40000;
      for (int i = 0; i < kCount; ++i) {
        const double v = noise_texture_fac({coordinate(rng), coordinate(rng), coordinate(rng)}, s);
        ASSERT_TRUE(v >= 0.0 && v <= 1.0) << v;
        sum += v;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
      EXPECT_NEAR(sum / kCount, 0.5, 0.01) << "detail " << detail << " roughness " << roughness;
      EXPECT_LT(lo, 0.4);  // not flat
      EXPECT_GT(hi, 0.6);
    }
  }
}

TEST(BlenderNoise, ZeroOnTheLattice) {
  // Perlin noise vanishes at integer points, negative ones included (Fac 0.5).
  for (const Vec3& p : {Vec3{0, 0, 0}, Vec3{3, -2, 7}, Vec3{-5, -1, -9}, Vec3{12, 40, -33}})
    EXPECT_DOUBLE_EQ(noise_texture_fac(p, settings(1.0, 0.0, 0.5)), 0.5);
}

TEST(BlenderNoise, Continuous) {
  // Along a line crossing many lattice cells (negative and positive), in steps of 2e-5 units.
  const NoiseTextureSettings s = settings(5.0, 3.0, 0.6);
  const Vec3 start{-2.1, -0.73, 0.4}, direction = Vec3{1.0, 0.61, -0.37} * 2e-5;
  double previous = noise_texture_fac(start, s), largest = 0;
  for (int i = 1; i <= 200000; ++i) {
    const double v = noise_texture_fac(start + direction * i, s);
    largest = std::max(largest, std::fabs(v - previous));
    previous = v;
  }
  EXPECT_LT(largest, 2e-3);
  // Fractional detail blends continuously into the next octave.
  const Vec3 p{0.31, -0.77, 1.9};
  EXPECT_NEAR(noise_texture_fac(p, settings(5.0, 2.9999, 0.6)), noise_texture_fac(p, settings(5.0, 3.0, 0.6)), 1e-4);
  EXPECT_NEAR(noise_texture_fac(p, settings(5.0, 3.0001, 0.6)), noise_texture_fac(p, settings(5.0, 3.0, 0.6)), 1e-4);
}

TEST(BlenderNoise, DeterministicAndClamped) {
  const Vec3 p{0.123, 4.56, -7.89};
  EXPECT_EQ(noise_texture_fac(p, settings(6.0, 4.2, 0.55)), noise_texture_fac(p, settings(6.0, 4.2, 0.55)));
  // Detail is clamped to [0, 15], roughness to [0, 1], as the node does.
  EXPECT_EQ(noise_texture_fac(p, settings(6.0, 40.0, 0.5)), noise_texture_fac(p, settings(6.0, 15.0, 0.5)));
  EXPECT_EQ(noise_texture_fac(p, settings(6.0, -1.0, 0.5)), noise_texture_fac(p, settings(6.0, 0.0, 0.5)));
  EXPECT_EQ(noise_texture_fac(p, settings(6.0, 3.0, 2.0)), noise_texture_fac(p, settings(6.0, 3.0, 1.0)));
  // Roughness 0 leaves only the first octave, whatever the detail.
  EXPECT_EQ(noise_texture_fac(p, settings(6.0, 7.5, 0.0)), noise_texture_fac(p, settings(6.0, 0.0, 0.0)));
  // Scale and position enter only as their product.
  EXPECT_NEAR(noise_texture_fac(p * 2.0, settings(3.0, 3.0, 0.5)), noise_texture_fac(p, settings(6.0, 3.0, 0.5)), 1e-6);
}

}  // namespace
}  // namespace corrode

namespace corrode {
namespace {

TEST(BlenderNoise, CachedRowEvaluatorIsBitIdentical) {
  // Along rows (cells shared, the cache's case), then random jumps, negative and huge coordinates
  // (cells change every call), with fractional detail using the extra octave.
  for (const double detail : {0.0, 3.0, 2.5, 15.0}) {
    NoiseTextureSettings s;
    s.scale = 37.0;
    s.detail = detail;
    s.roughness = 0.55;
    NoiseTexture row(s);
    std::mt19937 random(11);
    std::uniform_real_distribution<double> jump(-3e5, 3e5);
    for (int i = 0; i < 4000; ++i) {
      const Vec3 p = i < 2000 ? Vec3{-0.4 + 1e-3 * i, 0.25, -0.1} : Vec3{jump(random), jump(random) * 1e-4, jump(random)};
      const double cached = row.fac(p), fresh = noise_texture_fac(p, s);
      ASSERT_EQ(cached, fresh) << "detail " << detail << " at call " << i;
    }
  }
}

// Every build of the 16 lanes the CPU runs gives fac()'s bits: along rows (every lane in one
// cell at the coarse octaves, neighbouring cells at the fine ones), scattered points, negative
// coordinates and lattice points, whole and fractional detail, roughness at its ends; and the
// lanes refuse, writing nothing, where a coordinate is beyond their exact range or not a number.
TEST(BlenderNoise, LanesGiveTheScalarBitsInEveryBuild) {
  NoiseLanesBuild builds[3];
  const int build_count = noise_lanes_builds(builds);
  ASSERT_GE(build_count, 1);
  EXPECT_STREQ(builds[build_count - 1].name, "baseline");
  constexpr int n = 4096;
  std::vector<float> x(n), y(n), z(n);
  std::mt19937 random(5);
  std::uniform_real_distribution<float> anywhere(-3.0f, 3.0f);
  for (int i = 0; i < n; ++i) {
    if (i < n / 2) {  // a row of texels 0.25 mm apart
      x[i] = -0.3f + 2.5e-4f * static_cast<float>(i), y[i] = 0.125f, z[i] = -0.07f;
    } else if (i < n / 2 + 64) {  // lattice points and their neighbours
      x[i] = static_cast<float>(i % 4) - 1.0f, y[i] = static_cast<float>(i % 3), z[i] = i % 2 ? 0.0f : -2.0f;
    } else {
      x[i] = anywhere(random), y[i] = anywhere(random), z[i] = anywhere(random);
    }
  }
  for (const double scale : {5.0, 37.0, 1000.0})
    for (const double detail : {0.0, 2.0, 2.5, 5.0, 15.0})
      for (const double roughness : {0.0, 0.5, 0.6, 1.0}) {
        const NoiseTextureSettings s = settings(scale, detail, roughness);
        NoiseTexture scalar(s);
        std::vector<float> expected(n);
        for (int i = 0; i < n; ++i) expected[i] = static_cast<float>(scalar.fac(Vec3{x[i], y[i], z[i]}));
        {  // through NoiseTexture, with an odd count so the padded tail runs too
          NoiseTexture lanes(s);
          std::vector<float> out(n - 5);
          lanes.fac(x.data(), y.data(), z.data(), out.data(), out.size());
          for (std::size_t i = 0; i < out.size(); ++i)
            ASSERT_EQ(out[i], expected[i]) << "NoiseTexture, scale " << scale << " detail " << detail << " at " << i;
        }
        for (int b = 0; b < build_count; ++b) {
          // Each build on its own, 16 points a call, a fresh cell cache as a new texture has.
          NoiseTexture planned(s);
          std::vector<NoiseLanesCell> cells(17);
          for (int i = 0; i + kNoiseLanes <= n; i += kNoiseLanes) {
            float out[kNoiseLanes];
            const bool exact = builds[b].kernel(&x[i], &y[i], &z[i], out, planned.lanes_plan(), cells.data());
            if (scale * 3.0 * std::pow(2.0, detail + 1) < 1e5) {
              ASSERT_TRUE(exact) << builds[b].name;
            }
            if (!exact) continue;
            for (int k = 0; k < kNoiseLanes; ++k)
              ASSERT_EQ(out[k], expected[i + k]) << builds[b].name << ", scale " << scale << " detail " << detail
                                                 << " roughness " << roughness << " at " << i + k;
          }
        }
      }
  // Beyond the exact range (and for NaN) each build refuses; fac() then takes the scalar path.
  NoiseTexture wide(settings(30.0, 0.0, 0.6));
  float far_x[kNoiseLanes], zeros[kNoiseLanes] = {}, out[kNoiseLanes];
  for (int k = 0; k < kNoiseLanes; ++k) far_x[k] = k == 7 ? 60001.5781f : 0.5f;
  for (int b = 0; b < build_count; ++b) {
    std::vector<NoiseLanesCell> cells(17);
    std::fill(out, out + kNoiseLanes, -1.0f);
    EXPECT_FALSE(builds[b].kernel(far_x, zeros, zeros, out, wide.lanes_plan(), cells.data())) << builds[b].name;
    EXPECT_EQ(out[0], -1.0f) << builds[b].name;
    far_x[7] = std::nanf("");
    EXPECT_FALSE(builds[b].kernel(far_x, zeros, zeros, out, wide.lanes_plan(), cells.data())) << builds[b].name;
    far_x[7] = 60001.5781f;
  }
  wide.fac(far_x, zeros, zeros, out, kNoiseLanes);
  EXPECT_EQ(out[7], static_cast<float>(noise_texture_fac(Vec3{60001.5781f, 0.0, 0.0}, settings(30.0, 0.0, 0.6))));
  EXPECT_EQ(out[0], static_cast<float>(noise_texture_fac(Vec3{0.5, 0.0, 0.0}, settings(30.0, 0.0, 0.6))));
}

// The band limit leaves out the octaves finer than the length it is given: none when it is below
// the finest octave's cell (the same bits as without it), all when it is above the coarsest (the
// mean, 0.5, everywhere), and the variation falls as it grows; the lanes honour it bit for bit.
TEST(BlenderNoise, BandLimitLeavesOutTheOctavesFinerThanItsLength) {
  constexpr int n = 2048;
  std::vector<float> x(n), y(n), z(n);
  for (int i = 0; i < n; ++i) x[i] = 1e-4f * static_cast<float>(i), y[i] = 0.01f * std::sin(0.1f * static_cast<float>(i)), z[i] = 0.3f;
  const auto deviation = [&](const std::vector<float>& v) {
    double mean = 0, square = 0;
    for (const float f : v) mean += f, square += static_cast<double>(f) * f;
    mean /= n;
    return std::sqrt(std::max(0.0, square / n - mean * mean));
  };
  // Scale 100: octave i's cell is 10 mm / 2^i; detail 4.5 reaches 0.3125 mm.
  NoiseTextureSettings s = settings(100.0, 4.5, 0.55);
  double previous = 1e9;
  for (const double finest : {0.0, 1e-4, 0.5e-3, 1.5e-3, 4e-3, 30e-3}) {
    s.finest_length = finest;
    NoiseTexture lanes(s), scalar(s), unlimited(settings(100.0, 4.5, 0.55));
    std::vector<float> out(n);
    lanes.fac(x.data(), y.data(), z.data(), out.data(), n);
    for (int i = 0; i < n; ++i) {
      const float one = static_cast<float>(scalar.fac(Vec3{x[i], y[i], z[i]}));
      ASSERT_EQ(out[i], one) << "finest " << finest << " at " << i;
      if (finest <= 1e-4) {
        ASSERT_EQ(one, static_cast<float>(unlimited.fac(Vec3{x[i], y[i], z[i]})));
      }
      if (finest >= 30e-3) {
        ASSERT_EQ(one, 0.5f);
      }
    }
    const double d = deviation(out);
    if (finest >= 0.5e-3 && finest < 30e-3) {  // from here on each drops octaves
      EXPECT_LT(d, previous) << "finest " << finest;
    }
    previous = d;
  }
}

}  // namespace
}  // namespace corrode
