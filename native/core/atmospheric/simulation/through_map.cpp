#include "core/atmospheric/simulation/through_map.h"

#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>

namespace corrode {

namespace {

std::vector<float> gaussian(double sigma) {
  const int radius = std::max(1, static_cast<int>(std::ceil(3 * sigma)));
  std::vector<float> w(2 * radius + 1);
  for (int k = -radius; k <= radius; ++k) w[k + radius] = static_cast<float>(std::exp(-0.5 * k * k / (sigma * sigma)));
  return w;
}

// One separable pass along x (step 1) or y (step width) of value x coverage and of coverage.
void pass(const std::vector<float>& value, const std::vector<float>& weight, std::vector<float>& out_value,
          std::vector<float>& out_weight, int width, int height, bool along_x, const std::vector<float>& kernel) {
  const int radius = static_cast<int>(kernel.size() / 2);
  const int lines = along_x ? height : width, length = along_x ? width : height;
  tbb::parallel_for(0, lines, [&](int line) {
    for (int i = 0; i < length; ++i) {
      float sum = 0, total = 0;
      for (int k = -radius; k <= radius; ++k) {
        const int j = i + k;
        if (j < 0 || j >= length) continue;
        const std::size_t at = along_x ? static_cast<std::size_t>(line) * width + j : static_cast<std::size_t>(j) * width + line;
        sum += kernel[k + radius] * value[at];
        total += kernel[k + radius] * weight[at];
      }
      const std::size_t here = along_x ? static_cast<std::size_t>(line) * width + i : static_cast<std::size_t>(i) * width + line;
      out_value[here] = sum;
      out_weight[here] = total;
    }
  });
}

}  // namespace

void through_field(std::vector<float>& through, const std::vector<float>& thinned, const std::vector<float>& coverage,
                   int width, int height, double sigma_texels) {
  const std::size_t n = through.size();
  if (sigma_texels > 0.25) {  // texels larger than the smoothing: the indicator as it is
    const std::vector<float> kernel = gaussian(sigma_texels);
    std::vector<float> value(n), weight(n), value2(n), weight2(n);
    for (std::size_t i = 0; i < n; ++i) value[i] = through[i] * coverage[i];
    pass(value, coverage, value2, weight2, width, height, true, kernel);
    pass(value2, weight2, value, weight, width, height, false, kernel);
    for (std::size_t i = 0; i < n; ++i)
      if (coverage[i] > 0 && weight[i] > 1e-12f) through[i] = std::clamp(value[i] / weight[i], 0.0f, 1.0f);
  }
  for (std::size_t i = 0; i < n; ++i)
    if (coverage[i] > 0) through[i] = std::max(through[i], kThinnedShare * std::clamp(thinned[i], 0.0f, 1.0f));
}

}  // namespace corrode
