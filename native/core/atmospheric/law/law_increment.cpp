#include "core/atmospheric/law/law_increment.h"

#include <algorithm>
#include <limits>
#include <numbers>
#include <string>

#include "core/util/errors.h"

namespace corrode {

namespace {

constexpr int kNodes = 4;
constexpr int kChecks = 16;
constexpr int kBinades = 30;  // the table reaches down to 2^-30 of the largest mass

// The cubic through (t[i], f[i]), i < 4, as coefficients of powers of t (Newton's divided
// differences, then expanded).
std::array<double, 4> cubic_through(const std::array<double, kNodes>& t, std::array<double, kNodes> f) {
  for (int level = 1; level < kNodes; ++level)
    for (int i = kNodes - 1; i >= level; --i) f[i] = (f[i] - f[i - 1]) / (t[i] - t[i - level]);
  // Horner on the Newton form: p = f0 + (t - t0)(f1 + (t - t1)(f2 + (t - t2) f3)).
  std::array<double, 4> p{f[3], 0, 0, 0};
  for (int i = kNodes - 2; i >= 0; --i) {
    // p <- p * (t - t[i]) + f[i]
    std::array<double, 4> q{};
    for (int k = 0; k < 3; ++k) {
      q[k + 1] += p[k];
      q[k] -= p[k] * t[i];
    }
    q[0] += f[i];
    p = q;
  }
  return p;
}

}  // namespace

LawIncrement::LawIncrement(const CorrosionLaw& law, double time_step, double max_mass)
    : law_(law), time_step_(time_step) {
  if (!(std::isfinite(time_step) && time_step > 0))
    throw InvalidInput("law increment: the time step must be finite and > 0 years");
  if (!(std::isfinite(max_mass) && max_mass > 0))
    throw InvalidInput("law increment: the largest mass must be finite and > 0 g/m^2");
  const double min_mass = std::ldexp(max_mass, -kBinades);
  first_key_ = std::bit_cast<std::uint64_t>(min_mass) >> kShift;
  const std::uint64_t end_key = (std::bit_cast<std::uint64_t>(max_mass) >> kShift) + 1;
  cubics_.resize(end_key - first_key_);

  std::array<double, kNodes> node{};  // Chebyshev nodes on [0, 1]
  for (int i = 0; i < kNodes; ++i) node[i] = 0.5 - 0.5 * std::cos((2 * i + 1) * std::numbers::pi / (2 * kNodes));
  for (std::size_t s = 0; s < cubics_.size(); ++s) {
    const std::uint64_t key = first_key_ + s;
    const double start = std::bit_cast<double>(key << kShift);
    const double width = std::bit_cast<double>((key + 1) << kShift) - start;
    std::array<double, kNodes> value{};
    for (int i = 0; i < kNodes; ++i) value[i] = exact(start + node[i] * width);
    const std::array<double, 4> in_t = cubic_through(node, value);
    Cubic c{};
    for (int k = 0; k < 4; ++k) c[k] = in_t[k] / std::pow(width, k);
    cubics_[s] = c;
    bool close = true;
    for (int j = 0; j < kChecks && close; ++j) {
      const double mass = start + (j + 0.5) / kChecks * width;
      const double want = exact(mass);
      close = std::abs((*this)(mass) - want) <= kTolerance * std::abs(want);
    }
    if (!close) cubics_[s][0] = std::numeric_limits<double>::quiet_NaN();
  }
}

std::size_t LawIncrement::tabulated_segment_count() const {
  return static_cast<std::size_t>(std::count_if(cubics_.begin(), cubics_.end(), [](const Cubic& c) { return !std::isnan(c[0]); }));
}

}  // namespace corrode
