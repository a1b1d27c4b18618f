#include "core/atmospheric/simulation/rust_constituents.h"

#include <algorithm>
#include <cmath>


namespace corrode {

std::array<float, kConstituentCount> rust_constituents(double age_years, double depth_share) {
  const double age = std::max(0.0, age_years);
  const double depth = std::clamp(depth_share, 0.0, 1.0);
  const double aged = 1.0 - std::exp(-age / 5.0);  // lepidocrocite -> goethite over some years
  std::array<double, kConstituentCount> w{};
  w[static_cast<int>(Constituent::Magnetite)] = 0.05 + 0.35 * depth;
  w[static_cast<int>(Constituent::Hematite)] = 0.06;
  w[static_cast<int>(Constituent::Goethite)] = 0.20 + 0.40 * aged;
  w[static_cast<int>(Constituent::Lepidocrocite)] = 0.10 + 0.45 * (1.0 - aged);
  w[static_cast<int>(Constituent::Maghemite)] = 0.05;
  double sum = 0;
  for (double x : w) sum += x;
  std::array<float, kConstituentCount> out{};
  for (std::size_t k = 0; k < kConstituentCount; ++k) out[k] = static_cast<float>(w[k] / sum);
  return out;
}

}  // namespace corrode
