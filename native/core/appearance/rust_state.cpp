#include "core/appearance/rust_state.h"

#include <algorithm>
#include <cmath>

namespace corrode {

namespace {

double total(const PhaseShares& shares) {
  double sum = 0;
  for (double s : shares) sum += std::max(0.0, s);
  return sum;
}

}  // namespace

LinearRgb rust_color(const PhaseShares& shares, const RustCircumstances& c) {
  const double sum = total(shares);
  LinearRgb color = ferrihydrite_color();
  if (sum > 0) {
    color = {};
    for (std::size_t k = 0; k < kConstituentCount; ++k)
      color = color + constituent_color(static_cast<Constituent>(k)) * (std::max(0.0, shares[k]) / sum);
  }
  const double age = std::max(0.0, c.age_years);
  color = mix(color, akaganeite_color(), 0.5 * std::clamp(c.chloride, 0.0, 1.0));
  color = mix(color, ferrihydrite_color(), 0.45 * std::exp(-age / 0.5));
  // Cemented, compacted rust: lightness falls to a little over a quarter in a few years (Munsell
  // value about 5 fresh, 3 after a few years, 2 after ten: rust-look.md), its hue turns redder
  // and its chroma drops a little; the fitted constants put the expert readings' middle ranges.
  const double grey = 0.2126 * color.r + 0.7152 * color.g + 0.0722 * color.b;
  color = mix(color, LinearRgb{grey, grey, grey}, 0.15 * (1.0 - std::exp(-age / 4.0)));
  const double redder = 0.5 * (1.0 - std::exp(-age / 3.0));
  color = {color.r * (1 + 0.18 * redder), color.g * (1 - 0.12 * redder), color.b * (1 - 0.28 * redder)};
  const double value = 0.28 + 0.72 * std::exp(-age / 2.0);
  const double shelter = 1.0 - 0.25 * std::max(0.0, -std::clamp(c.up, -1.0, 1.0));
  return color * (value * shelter);
}

double rust_expansion(const PhaseShares& shares) {
  static constexpr std::array<double, kConstituentCount> kPillingBedworth = {2.1, 2.15, 3.0, 3.0, 2.2};
  const double sum = total(shares);
  double ratio = 3.0;  // FeOOH, the bulk of atmospheric rust, when nothing is said
  if (sum > 0) {
    ratio = 0;
    for (std::size_t k = 0; k < kConstituentCount; ++k) ratio += kPillingBedworth[k] * std::max(0.0, shares[k]) / sum;
  }
  return ratio / (1.0 - kRustBulkPorosity);
}

}  // namespace corrode
