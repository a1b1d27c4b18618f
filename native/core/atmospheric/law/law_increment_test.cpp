#include "core/atmospheric/law/law_increment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/util/errors.h"
#include "core/util/random.h"

namespace corrode {
namespace {

constexpr double kMaxMass = 1.2e-3 * kIronDensity;  // the walk's default 1.2 mm of steel

struct Case {
  const char* law;
  double time_step;
};
const std::vector<Case> kCases = {{"medium", 1.0}, {"very high", 0.36}, {"C4", 1.0}, {"CX", 0.05}, {"C2", 7.5}};

// Masses spread evenly in log over the table (every segment's neighbourhood) and beyond it.
std::vector<double> sample_masses(std::size_t count, std::uint64_t seed) {
  Random random(seed, 0x1a3);
  std::vector<double> out;
  for (std::size_t i = 0; i < count; ++i) out.push_back(kMaxMass * std::exp2(-34.0 * random.uniform()));
  return out;
}

TEST(LawIncrement, MatchesTheLawWithinTheTolerance) {
  for (const Case& c : kCases) {
    const CorrosionLaw law = CorrosionLaw::named(c.law);
    const LawIncrement g(law, c.time_step, kMaxMass);
    double worst = 0;
    for (const double mass : sample_masses(200000, 7)) {
      const double want = law.mass_per_area(law.years_for_mass(mass) + c.time_step) - mass;
      ASSERT_GT(want, 0);
      worst = std::max(worst, std::abs(g(mass) - want) / want);
    }
    EXPECT_LE(worst, LawIncrement::kTolerance) << c.law;
    EXPECT_GT(worst, 0) << c.law << ": no mass was answered from the table";
  }
}

TEST(LawIncrement, AlmostEverySegmentIsACubic) {
  for (const Case& c : kCases) {
    const LawIncrement g(CorrosionLaw::named(c.law), c.time_step, kMaxMass);
    EXPECT_GE(g.segment_count(), 30u * 64u) << c.law;
    EXPECT_GE(g.tabulated_segment_count(), g.segment_count() * 95 / 100) << c.law;
  }
}

TEST(LawIncrement, TheIsoKneeStaysExactEnough) {
  // ISO 9224 turns linear at 20 years: g has a kink where T(w) + dt crosses 20 and another where
  // T(w) does. The segments across them fall back to the exact formula.
  const CorrosionLaw law = CorrosionLaw::named("C5");
  const double dt = 1.0;
  const LawIncrement g(law, dt, kMaxMass);
  EXPECT_LT(g.tabulated_segment_count(), g.segment_count());
  const double lo = law.mass_per_area(20 - dt) * 0.98, hi = law.mass_per_area(20) * 1.02;
  ASSERT_LT(hi, kMaxMass);
  for (int i = 0; i <= 100000; ++i) {
    const double mass = lo + (hi - lo) * i / 100000.0;
    const double want = g.exact(mass);
    ASSERT_LE(std::abs(g(mass) - want), LawIncrement::kTolerance * want) << mass;
  }
}

TEST(LawIncrement, OutsideTheTableItIsTheLawItself) {
  const LawIncrement g(CorrosionLaw::named("C4"), 1.0, kMaxMass);
  for (const double mass : {0.0, std::ldexp(kMaxMass, -31), std::ldexp(kMaxMass, -60), 2 * kMaxMass, 1e9})
    EXPECT_EQ(g(mass), g.exact(mass)) << mass;
  EXPECT_EQ(g(0.0), CorrosionLaw::named("C4").mass_per_area(1.0));
  EXPECT_THROW(g(-1.0), InvalidInput);
  EXPECT_THROW(g(std::numeric_limits<double>::quiet_NaN()), InvalidInput);
  EXPECT_THROW(g(std::numeric_limits<double>::infinity()), InvalidInput);
}

TEST(LawIncrement, RefusesABadTimeStepOrLargestMass) {
  const CorrosionLaw law = CorrosionLaw::named("C3");
  EXPECT_THROW(LawIncrement(law, 0.0, kMaxMass), InvalidInput);
  EXPECT_THROW(LawIncrement(law, std::numeric_limits<double>::infinity(), kMaxMass), InvalidInput);
  EXPECT_THROW(LawIncrement(law, 1.0, 0.0), InvalidInput);
  EXPECT_THROW(LawIncrement(law, 1.0, std::numeric_limits<double>::quiet_NaN()), InvalidInput);
}

}  // namespace
}  // namespace corrode
