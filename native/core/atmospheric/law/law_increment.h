// The law's increment over one time step from a given loss: g(w) = W(T(w) + Δt) - w, with T the
// law's inverse (seed 001 "calculating δ": a texel that has lost w is at local time T(w), and the
// next step removes what the law removes from there). The walk asks for it at every visit, tens
// of millions of times in a 10-year run, and each exact value costs two pow() calls: a quarter
// of the run's time (`perf record -e cpu-clock corrode_bench_atmospheric`).
//
// So it is tabulated: a cubic per segment, 64 segments per binade of w (the top six bits of the
// mantissa pick the segment, so finding it costs a shift), each interpolating g at four
// Chebyshev nodes and checked against the exact g at 16 more points when the table is made.
// Where a cubic misses by more than kTolerance of g (across the ISO 9224 knee at 20 years, say),
// and for masses outside the table, the exact formula answers.
#pragma once

#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/atmospheric/law/corrosion_law.h"

namespace corrode {

class LawIncrement {
 public:
  // Relative error allowed of a cubic against the exact increment; the law's own constants are
  // known to two or three digits.
  static constexpr double kTolerance = 1e-9;

  // g for this law and time step (years, > 0), tabulated for masses up to max_mass (g/m^2,
  // > 0: the most a texel can lose) down to 2^-30 of it. Throws InvalidInput otherwise.
  LawIncrement(const CorrosionLaw& law, double time_step, double max_mass);

  // The increment at `mass` (g/m^2, >= 0), from the table where it has a cubic.
  double operator()(double mass) const {
    const std::uint64_t key = std::bit_cast<std::uint64_t>(mass) >> kShift;
    // Negative masses, NaN and infinities have keys past the table too, and `exact` refuses them.
    if (key < first_key_ || key - first_key_ >= cubics_.size()) return exact(mass);
    const Cubic& c = cubics_[key - first_key_];
    if (std::isnan(c[0])) return exact(mass);
    const double d = mass - std::bit_cast<double>(key << kShift);  // exact: same binade
    return c[0] + d * (c[1] + d * (c[2] + d * c[3]));
  }

  // The increment from the law itself: W(T(mass) + time_step) - mass.
  double exact(double mass) const { return law_.mass_per_area(law_.years_for_mass(mass) + time_step_) - mass; }

  std::size_t segment_count() const { return cubics_.size(); }
  std::size_t tabulated_segment_count() const;

 private:
  static constexpr int kSegmentBits = 6;  // 64 segments per binade
  static constexpr int kShift = 52 - kSegmentBits;
  using Cubic = std::array<double, 4>;  // in powers of (mass - segment start); NaN: use exact()

  CorrosionLaw law_;
  double time_step_;
  std::uint64_t first_key_ = 0;
  std::vector<Cubic> cubics_;
};

}  // namespace corrode
