#include "core/seawater/tendency.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <limits>

#include "core/util/errors.h"

namespace corrode {
namespace {

EnvironmentFields three_vertices() {
  EnvironmentFields f;
  f.curvature_max = {-2.f, 0.f, 2.f};
  f.curvature_gaussian = {0.f, 0.f, 0.f};
  f.accessibility = {0.f, 0.05f, 0.1f};
  f.orientation = {1.f, 0.f, -1.f};
  f.current = {{-1.f, 0.f, 1.f}, {0.5f, 0.5f, 0.5f}};
  f.salt = {0.2f, 0.4f, 0.6f};
  return f;
}

TEST(Tendency, Table2RowsAreThePapers) {
  const auto w = table2_weights();
  EXPECT_DOUBLE_EQ(w[0][5], 0.15);   // Fe3O4 salts
  EXPECT_DOUBLE_EQ(w[1][3], -0.15);  // Fe2O3 orientation
  EXPECT_DOUBLE_EQ(w[3][4], -0.3);   // deposit current
  EXPECT_DOUBLE_EQ(w[5][1], 0.3);    // crack Gaussian curvature
}

TEST(Tendency, FactorsAreNormalisedAsDocumented) {
  const auto n = normalise_factors(three_vertices(), 0);
  EXPECT_FLOAT_EQ(n.factor[0][0], 0.f);   // most concave
  EXPECT_FLOAT_EQ(n.factor[0][1], 0.5f);  // flat
  EXPECT_FLOAT_EQ(n.factor[0][2], 1.f);   // most convex
  EXPECT_FLOAT_EQ(n.factor[1][1], 0.5f);  // no Gaussian curvature anywhere: neutral
  EXPECT_FLOAT_EQ(n.factor[2][1], 0.5f);  // accessibility over the largest
  EXPECT_FLOAT_EQ(n.factor[3][0], 0.f);   // topside
  EXPECT_FLOAT_EQ(n.factor[3][2], 1.f);   // underside
  EXPECT_FLOAT_EQ(n.factor[4][0], 0.f);   // still water
  EXPECT_FLOAT_EQ(n.factor[4][2], 1.f);   // facing the current
  EXPECT_FLOAT_EQ(n.factor[5][2], 0.6f);
  // The second current is weaker than the strongest |F| of all: its factor stays below 1.
  const auto second = normalise_factors(three_vertices(), 1);
  EXPECT_FLOAT_EQ(second.factor[4][0], 0.75f);
}

TEST(Tendency, WeightedSumPerType) {
  const auto factors = normalise_factors(three_vertices(), 0);
  const auto t = compute_tendencies(factors, table2_weights());
  const auto w = table2_weights();
  for (std::size_t type = 0; type < kRustTypeCount; ++type) {
    for (std::size_t v = 0; v < 3; ++v) {
      double expected = 0;
      for (std::size_t k = 0; k < kFactorCount; ++k) expected += w[type][k] * factors.factor[k][v];
      EXPECT_NEAR(t[type][v], expected, 1e-6) << "type " << type << " vertex " << v;
    }
  }
}

TEST(Tendency, NoCurrentsGiveANeutralCurrentFactor) {
  auto f = three_vertices();
  f.current.clear();
  const auto n = normalise_factors(f, 0);
  for (float x : n.factor[4]) EXPECT_FLOAT_EQ(x, 0.5f);
}

TEST(Tendency, FactorsOfDifferentLengthsAreRefused) {
  NormalisedFactors factors = normalise_factors(three_vertices(), 0);
  factors.factor[4].pop_back();
  EXPECT_THROW(compute_tendencies(factors, table2_weights()), InvalidInput);
}

// Fields of n vertices and `currents` current rows, each row to be filled by the test.
EnvironmentFields fields_of(std::size_t n, std::size_t currents) {
  EnvironmentFields f;
  for (auto* field : {&f.curvature_max, &f.curvature_gaussian, &f.accessibility, &f.orientation, &f.salt})
    field->resize(n);
  f.current.assign(currents, VertexRow(n));
  return f;
}

TEST(Tendency, SameOnOneThreadAsOnMany) {
  // Enough vertices for several parallel blocks, each field varied along them.
  const std::size_t n = 100000;
  EnvironmentFields f = fields_of(n, 1);
  for (std::size_t v = 0; v < n; ++v) {
    const float x = static_cast<float>(v) / n;
    f.curvature_max[v] = std::sin(40 * x) * 3;
    f.curvature_gaussian[v] = std::cos(70 * x);
    f.accessibility[v] = 0.1f * x;
    f.orientation[v] = 2 * x - 1;
    f.salt[v] = x;
    f.current[0][v] = std::sin(9 * x);
  }
  const auto many = compute_tendencies(normalise_factors(f, 0), table2_weights());
  const auto fused_many = tendencies(f, 0, table2_weights());
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  const auto serial = compute_tendencies(normalise_factors(f, 0), table2_weights());
  EXPECT_EQ(many, serial);
  EXPECT_EQ(fused_many, serial);
  EXPECT_EQ(tendencies(f, 0, table2_weights()), serial);
}

TEST(Tendency, WithoutFactorRowsTheSameBitsForEveryCurrentAndWeights) {
  // A length no slice or block divides, two currents, and weights with zeros and negatives.
  const std::size_t n = 40123;
  EnvironmentFields f = fields_of(n, 2);
  for (std::size_t v = 0; v < n; ++v) {
    const float x = static_cast<float>(v) / n;
    f.curvature_max[v] = std::tan(3 * x - 1.5f);
    f.curvature_gaussian[v] = -std::sin(33 * x);
    f.accessibility[v] = x * x;
    f.orientation[v] = std::cos(5 * x);
    f.salt[v] = 1 - x;
    f.current[0][v] = 2 * x - 0.3f;
    f.current[1][v] = -3 * std::sin(7 * x);
  }
  TendencyWeights weights = table2_weights();
  weights[2][4] = 0;
  weights[5][1] = -0.75;
  for (std::size_t current = 0; current < 2; ++current) {
    EXPECT_EQ(tendencies(f, current, weights), compute_tendencies(normalise_factors(f, current), weights)) << current;
    EXPECT_EQ(tendencies(f, current, table2_weights()),
              compute_tendencies(normalise_factors(f, current), table2_weights())) << current;
  }
  EXPECT_THROW(tendencies(f, 2, weights), InvalidInput);
  weights[0][0] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(tendencies(f, 0, weights), InvalidInput);
}

TEST(Tendency, RowsUsedAgainGetTheSameBitsAsFreshOnes) {
  // The seawater run's per-node form fills one row set current after current.
  const std::size_t n = 70001;  // above the length from which the curvature scales are counted (32768)
  EnvironmentFields f = fields_of(n, 2);
  for (std::size_t v = 0; v < n; ++v) {
    const float x = static_cast<float>(v) / n;
    f.curvature_max[v] = 2.8f + 0.1f * std::sin(50 * x);  // a torus-like, nearly even curvature
    f.curvature_gaussian[v] = std::sin(21 * x) * std::exp(4 * x);
    f.accessibility[v] = 0.02f * x;
    f.orientation[v] = std::sin(3 * x);
    f.salt[v] = x;
    f.current[0][v] = std::cos(11 * x);
    f.current[1][v] = -x;
  }
  std::array<VertexRow, kRustTypeCount> rows;
  for (auto& row : rows) row.assign(123, -7.f);  // another length, other values
  for (std::size_t current : {0u, 1u, 0u}) {
    tendencies(f, current, table2_weights(), rows);
    EXPECT_EQ(rows, tendencies(f, current, table2_weights())) << current;
    EXPECT_EQ(rows, compute_tendencies(normalise_factors(f, current), table2_weights())) << current;
  }
}

}  // namespace
}  // namespace corrode
