#include "core/atmospheric/simulation/through_map.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <tbb/parallel_for.h>

namespace corrode {

namespace {

std::vector<float> gaussian(double sigma) {
  const int radius = std::max(1, static_cast<int>(std::ceil(3 * sigma)));
  std::vector<float> w(2 * radius + 1);
  for (int k = -radius; k <= radius; ++k) w[k + radius] = static_cast<float>(std::exp(-0.5 * k * k / (sigma * sigma)));
  return w;
}

// One separable pass along x or y of value x coverage and of coverage, in place: each line is
// copied out and convolved back, so the pass needs no second map (the run's maps are all alive).
void pass(std::vector<float>& value, std::vector<float>& weight, int width, int height, bool along_x,
          const std::vector<float>& kernel) {
  const int radius = static_cast<int>(kernel.size() / 2);
  const int lines = along_x ? height : width, length = along_x ? width : height;
  const auto index = [&](int line, int i) {
    return along_x ? static_cast<std::size_t>(line) * width + i : static_cast<std::size_t>(i) * width + line;
  };
  tbb::parallel_for(0, lines, [&](int line) {
    std::vector<float> v(length), w(length);
    for (int i = 0; i < length; ++i) v[i] = value[index(line, i)], w[i] = weight[index(line, i)];
    for (int i = 0; i < length; ++i) {
      float sum = 0, total = 0;
      for (int k = -radius; k <= radius; ++k) {
        const int j = i + k;
        if (j < 0 || j >= length) continue;
        sum += kernel[k + radius] * v[j];
        total += kernel[k + radius] * w[j];
      }
      value[index(line, i)] = sum;
      weight[index(line, i)] = total;
    }
  });
}

// Scraps of metal (through <= 1/2) that holes enclose on every side, smaller than max_texels,
// become holes. A scrap touching the map's edge or texels off the surface may go on across a
// seam, so it stays.
void drop_loose_scraps(std::vector<float>& through, const std::vector<float>& coverage, int width, int height,
                       std::size_t max_texels) {
  const std::size_t n = through.size();
  std::vector<std::uint8_t> seen(n, 0);
  std::vector<std::uint32_t> stack, scrap;
  const auto metal = [&](std::size_t i) { return coverage[i] > 0 && through[i] <= 0.5f; };
  for (std::size_t start = 0; start < n; ++start) {
    if (seen[start] || !metal(start)) continue;
    bool enclosed = true;
    scrap.clear();
    stack.assign(1, static_cast<std::uint32_t>(start));
    seen[start] = 1;
    while (!stack.empty()) {
      const std::uint32_t i = stack.back();
      stack.pop_back();
      if (scrap.size() <= max_texels) scrap.push_back(i);
      const int x = static_cast<int>(i % width), y = static_cast<int>(i / width);
      const int nx[4] = {x - 1, x + 1, x, x}, ny[4] = {y, y, y - 1, y + 1};
      for (int k = 0; k < 4; ++k) {
        if (nx[k] < 0 || ny[k] < 0 || nx[k] >= width || ny[k] >= height) {
          enclosed = false;
          continue;
        }
        const std::size_t j = static_cast<std::size_t>(ny[k]) * width + nx[k];
        if (coverage[j] <= 0) enclosed = false;
        if (!seen[j] && metal(j)) {
          seen[j] = 1;
          stack.push_back(static_cast<std::uint32_t>(j));
        }
      }
    }
    if (enclosed && scrap.size() <= max_texels)
      for (const std::uint32_t i : scrap) through[i] = 1.0f;
  }
}

}  // namespace

void through_field(std::vector<float>& through, const std::vector<float>& thinned, const std::vector<float>& coverage,
                   int width, int height, double sigma_texels, double texel_area) {
  const std::size_t n = through.size();
  if (sigma_texels > 0.25) {  // texels larger than the smoothing: the indicator as it is
    const std::vector<float> kernel = gaussian(sigma_texels);
    std::vector<float>& value = through;  // smoothed in place
    std::vector<float> weight(coverage);
    for (std::size_t i = 0; i < n; ++i) value[i] *= coverage[i];
    pass(value, weight, width, height, true, kernel);
    pass(value, weight, width, height, false, kernel);
    for (std::size_t i = 0; i < n; ++i)
      through[i] = coverage[i] > 0 && weight[i] > 1e-12f ? std::clamp(value[i] / weight[i], 0.0f, 1.0f) : 0.0f;
  }
  for (std::size_t i = 0; i < n; ++i)
    if (coverage[i] > 0) through[i] = std::max(through[i], kThinnedShare * std::clamp(thinned[i], 0.0f, 1.0f));
  drop_loose_scraps(through, coverage, width, height,
                    static_cast<std::size_t>(kLooseScrap / std::max(texel_area, 1e-18)));
}

}  // namespace corrode
