#include "core/fields/ray_sampling.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <utility>
#include <vector>

#include "core/mesh/shape_generators.h"

namespace corrode {
namespace {

TEST(RaySampling, HemisphereHasOneUnitDirectionPerStratum) {
  const Vec3 n = normalized(Vec3{0.3, -0.5, 0.8});
  for (int count : {1, 5, 32}) {
    const HemisphereSampler sampler(n, count, 5, 17);
    for (int i = 0; i < count; ++i) {
      double c;
      const Vec3 d = sampler.direction(i, c);
      EXPECT_NEAR(length(d), 1.0, 1e-8);  // polynomial sine and cosine, good to ~2e-9
      EXPECT_NEAR(dot(d, n), c, 1e-12);
      EXPECT_GT(c, 1.0 - (i + 1.0) / count - 1e-12);
      EXPECT_LE(c, 1.0 - static_cast<double>(i) / count + 1e-12);
    }
  }
}

TEST(RaySampling, HemisphereIsAPureFunctionOfSeedAndVertex) {
  const Vec3 n{0, 0, 1};
  double c1, c2;
  const Vec3 a = HemisphereSampler(n, 8, 1, 2).direction(3, c1);
  const Vec3 b = HemisphereSampler(n, 8, 1, 2).direction(3, c2);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.z, b.z);
  const Vec3 other = HemisphereSampler(n, 8, 1, 3).direction(3, c2);
  EXPECT_NE(a.x, other.x);
}

TEST(RaySampling, ConeStaysInsideItsHalfAngleAndWeightsSumToOne) {
  const Vec3 axis = normalized(Vec3{-1, 2, 0.5});
  const double cos_max = std::cos(25 * std::numbers::pi / 180);
  for (int count : {1, 2, 7, 16, 30}) {
    const ConeSampler cone(axis, cos_max, count, 8);
    const ConeSampler::Vertex sampler = cone.at(4);
    double total = 0;
    for (int i = 0; i < count; ++i) {
      double w;
      const Vec3 d = sampler.direction(i, w);
      EXPECT_NEAR(length(d), 1.0, 1e-8);  // polynomial sine and cosine, good to ~2e-9
      EXPECT_GE(dot(d, axis), cos_max - 1e-12);
      if (count == 16) {
        EXPECT_DOUBLE_EQ(w, 1.0 / 16);
      }
      total += w;
    }
    EXPECT_NEAR(total, 1.0, 1e-12) << count << " samples";
  }
}

TEST(RaySampling, ConeCentresAreWhereTheirCellsJitteredSamplesAverage) {
  // cos(theta) is linear in the row jitter and the azimuth in the column jitter, so over many
  // vertices a cell's samples average to its centre's cos(theta), and (a cell being symmetric
  // about its middle azimuth) their mean across the axis points at the centre's azimuth.
  const Vec3 axis = normalized(Vec3{0.3, -1, 0.4});
  const double cos_max = std::cos(20 * std::numbers::pi / 180);
  const auto across = [&](const Vec3& d) { return d - axis * dot(d, axis); };
  for (int count : {1, 7, 16}) {
    const ConeSampler cone(axis, cos_max, count, 3);
    for (int i = 0; i < count; ++i) {
      double centre_weight;
      const Vec3 centre = cone.centre(i, centre_weight);
      EXPECT_NEAR(length(centre), 1.0, 1e-8);
      EXPECT_GE(dot(centre, axis), cos_max);
      Vec3 across_sum{0, 0, 0};
      double cos_sum = 0;
      constexpr int kVertices = 4000;
      for (int v = 0; v < kVertices; ++v) {
        double weight;
        const Vec3 d = cone.at(static_cast<std::size_t>(v)).direction(i, weight);
        EXPECT_EQ(weight, centre_weight);
        across_sum = across_sum + across(d);
        cos_sum += dot(d, axis);
      }
      EXPECT_NEAR(cos_sum / kVertices, dot(centre, axis), 0.02 * (1.0 - cos_max)) << count << " samples, " << i;
      if (count > 1) {  // one cell is the whole turn: no azimuth to point at
        EXPECT_GT(dot(normalized(across_sum), normalized(across(centre))), std::cos(0.03)) << count << " samples, " << i;
      }
    }
  }
}

TEST(RaySampling, ConeOfZeroSpreadIsItsAxis) {
  const Vec3 axis = normalized(Vec3{1, 1, 1});
  double w;
  const ConeSampler cone(axis, 1.0, 1, 0);
  const Vec3 d = cone.at(0).direction(0, w);
  EXPECT_EQ(d.x, axis.x);
  EXPECT_EQ(d.y, axis.y);
  EXPECT_EQ(d.z, axis.z);
  EXPECT_EQ(w, 1.0);
}

// The batched forms (two samples at a time with SSE2) must give the per-sample bits: the fields
// are compared bit for bit across builds and thread counts.
void expect_same_bits(const Vec3& a, const Vec3& b, const char* what, int i) {
  EXPECT_EQ(std::memcmp(&a, &b, sizeof(Vec3)), 0)
      << what << " sample " << i << ": " << a.x << " " << a.y << " " << a.z << " against " << b.x
      << " " << b.y << " " << b.z;
}

TEST(RaySampling, HemisphereBatchesGiveThePerSampleBits) {
  for (const Vec3& normal : {Vec3{0, 0, 1}, normalized(Vec3{0.3, -0.5, 0.8}), Vec3{-1, 0, 0}}) {
    for (int count : {1, 3, 16, 32, 37, 500}) {
      const HemisphereSampler sampler(normal, count, 11, 1234);
      for (int first = 0; first < count; first += kSampleBatch) {
        const int n = std::min(kSampleBatch, count - first);
        Vec3 batch[kSampleBatch];
        double cos_batch[kSampleBatch];
        sampler.directions(first, n, batch, cos_batch);
        for (int k = 0; k < n; ++k) {
          double c;
          expect_same_bits(batch[k], sampler.direction(first + k, c), "hemisphere", first + k);
          EXPECT_EQ(std::memcmp(&c, &cos_batch[k], sizeof c), 0);
        }
      }
    }
  }
}

TEST(RaySampling, ConeBatchesGiveThePerSampleBits) {
  const Vec3 axis = normalized(Vec3{-1, 2, 0.5});
  for (double degrees : {0.0, 5.0, 15.0, 60.0}) {
    for (int count : {1, 2, 7, 16, 30}) {
      const ConeSampler cone(axis, std::cos(degrees * std::numbers::pi / 180), count, 8);
      for (std::size_t vertex : {0u, 4u, 99999u}) {
        const ConeSampler::Vertex sampler = cone.at(vertex);
        for (int first = 0; first < count; first += kSampleBatch) {
          const int n = std::min(kSampleBatch, count - first);
          Vec3 batch[kSampleBatch];
          double weights[kSampleBatch];
          sampler.directions(first, n, batch, weights);
          for (int k = 0; k < n; ++k) {
            double w;
            expect_same_bits(batch[k], sampler.direction(first + k, w), "cone", first + k);
            EXPECT_EQ(w, weights[k]);
          }
        }
      }
    }
  }
}

TEST(RaySampling, StridedBatchesGiveThePerSampleBits) {
  // A class of samples (first, first + k, ...), as shared rays take them (ray_sharing.h).
  const HemisphereSampler hemisphere(normalized(Vec3{0.3, -0.5, 0.8}), 37, 11, 1234);
  const ConeSampler cone_of_vertices(normalized(Vec3{-1, 2, 0.5}), std::cos(0.3), 30, 8);
  const ConeSampler::Vertex cone = cone_of_vertices.at(77);
  for (int stride : {2, 4}) {
    for (int first = 0; first < stride; ++first) {
      Vec3 batch[kSampleBatch];
      double value[kSampleBatch];
      const int n = std::min(kSampleBatch, (30 - 1 - first) / stride + 1);
      hemisphere.directions(first, n, batch, value, stride);
      for (int k = 0; k < n; ++k) {
        double c;
        expect_same_bits(batch[k], hemisphere.direction(first + k * stride, c), "hemisphere", first + k * stride);
        EXPECT_EQ(std::memcmp(&c, &value[k], sizeof c), 0);
      }
      cone.directions(first, n, batch, value, stride);
      for (int k = 0; k < n; ++k) {
        double w;
        expect_same_bits(batch[k], cone.direction(first + k * stride, w), "cone", first + k * stride);
        EXPECT_EQ(w, value[k]);
      }
    }
  }
}

TEST(RaySampling, ConeDrawsOfManyVerticesGiveThePerSampleBits) {
  // Samples of several vertices in one call, as the shared currents draw a group's own samples:
  // more than the call's internal chunk of 64, in an order of vertices and samples not sorted.
  const ConeSampler cone(normalized(Vec3{-1, 2, 0.5}), std::cos(0.4), 30, 8);
  std::vector<ConeSampler::Draw> draws;
  std::vector<std::pair<std::size_t, int>> which;
  for (std::size_t vertex : {7u, 3u, 99999u, 7u, 12u})
    for (int s = 29; s >= 0; s -= 2) {
      draws.push_back(cone.at(vertex).draw(s));
      which.emplace_back(vertex, s);
    }
  ASSERT_GT(draws.size(), 64u);
  std::vector<Vec3> out(draws.size());
  std::vector<double> weights(draws.size());
  cone.directions(draws.data(), static_cast<int>(draws.size()), out.data(), weights.data());
  for (std::size_t k = 0; k < draws.size(); ++k) {
    double w;
    const Vec3 alone = cone.at(which[k].first).direction(which[k].second, w);
    expect_same_bits(out[k], alone, "cone draw", which[k].second);
    EXPECT_EQ(w, weights[k]);
  }
}

TEST(RaySampling, EpsilonIsFarBelowTheEdgesAndAboveFloatRounding) {
  const SurfaceMesh plane = shapes::plane(1.0, 10);
  const double eps = ray_epsilon(plane);
  EXPECT_LT(eps, 1e-3 * plane.mean_edge_length());
  EXPECT_GT(eps, 8 * 1.2e-7 * 0.5);
}

}  // namespace
}  // namespace corrode
