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

// The share a texel on the surface shows: its holes' share, raised to kThinnedShare x the metal
// thinned round them (loss / thickness).
inline float through_share(float holes, float thinned) {
  return std::max(std::clamp(holes, 0.0f, 1.0f), kThinnedShare * std::clamp(thinned, 0.0f, 1.0f));
}

// The walk's hole indicator (hole x coverage) smoothed along x into `along_x`, then along y
// into `through`, divided by the coverage smoothed the same way (the taps off the surface left
// out) and raised to kThinnedShare x thinned, which `through` holds until its texel is written.
// The coverage's x pass is redone column by column rather than kept, so the run's maps get one
// map more at most (along_x), not two.
void smooth_holes(std::vector<float>& through, const std::vector<float>& hole, const std::vector<float>& coverage,
                  int width, int height, const std::vector<float>& kernel) {
  const int radius = static_cast<int>(kernel.size() / 2);
  const auto at = [&](int x, int y) { return static_cast<std::size_t>(y) * width + x; };
  std::vector<float> along_x(through.size());
  tbb::parallel_for(0, height, [&](int y) {
    for (int x = 0; x < width; ++x) {
      float sum = 0;
      for (int k = -radius; k <= radius; ++k) {
        const int j = x + k;
        if (j < 0 || j >= width) continue;
        sum += kernel[k + radius] * (hole[at(j, y)] * coverage[at(j, y)]);
      }
      along_x[at(x, y)] = sum;
    }
  });
  tbb::parallel_for(0, width, [&](int x) {
    std::vector<float> weight_x(height);
    for (int y = 0; y < height; ++y) {
      float total = 0;
      for (int k = -radius; k <= radius; ++k) {
        const int j = x + k;
        if (j < 0 || j >= width) continue;
        total += kernel[k + radius] * coverage[at(j, y)];
      }
      weight_x[y] = total;
    }
    std::vector<float> column(height);
    for (int y = 0; y < height; ++y) column[y] = along_x[at(x, y)];
    for (int y = 0; y < height; ++y) {
      float sum = 0, total = 0;
      for (int k = -radius; k <= radius; ++k) {
        const int j = y + k;
        if (j < 0 || j >= height) continue;
        sum += kernel[k + radius] * column[j];
        total += kernel[k + radius] * weight_x[j];
      }
      const std::size_t i = at(x, y);
      through[i] = coverage[i] > 0 ? through_share(total > 1e-12f ? sum / total : 0.0f, through[i]) : 0.0f;
    }
  });
}

// Scraps of metal (through <= 1/2) smaller than max_texels that holes enclose, with the sheet's
// edges for the rest of their border, become holes: beside no surface (off the map or off the
// islands) is the sheet's edge, except from a texel on a seam, where the metal may go on in
// another island and the scrap stays. A scrap bordered more by the edge than by holes is a small
// part of its own, not a scrap in a hole: it stays too.
void drop_loose_scraps(std::vector<float>& through, const std::vector<float>& coverage, int width, int height,
                       std::size_t max_texels, const std::vector<std::uint32_t>& seam_texels) {
  const auto on_seam = [&](std::uint32_t i) { return std::binary_search(seam_texels.begin(), seam_texels.end(), i); };
  const std::size_t n = through.size();
  std::vector<std::uint8_t> seen(n, 0);
  std::vector<std::uint32_t> stack, scrap;
  const auto metal = [&](std::size_t i) { return coverage[i] > 0 && through[i] <= 0.5f; };
  for (std::size_t start = 0; start < n; ++start) {
    if (seen[start] || !metal(start)) continue;
    bool enclosed = true;
    std::size_t to_hole = 0, to_edge = 0;  // steps across the scrap's border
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
          if (on_seam(i)) enclosed = false;
          ++to_edge;
          continue;
        }
        const std::size_t j = static_cast<std::size_t>(ny[k]) * width + nx[k];
        if (coverage[j] <= 0) {
          if (on_seam(i)) enclosed = false;
          ++to_edge;
        } else if (!metal(j)) {
          ++to_hole;
        }
        if (!seen[j] && metal(j)) {
          seen[j] = 1;
          stack.push_back(static_cast<std::uint32_t>(j));
        }
      }
    }
    if (enclosed && to_hole > 0 && to_hole >= to_edge && scrap.size() <= max_texels)
      for (const std::uint32_t i : scrap) through[i] = 1.0f;
  }
}

}  // namespace

void through_field(std::vector<float>& through, const std::vector<float>& hole, const std::vector<float>& coverage,
                   int width, int height, double sigma_texels, double texel_area,
                   const std::vector<std::uint32_t>& seam_texels) {
  const std::size_t n = through.size();
  if (sigma_texels > 0.25) {
    smooth_holes(through, hole, coverage, width, height, gaussian(sigma_texels));
  } else {  // texels larger than the smoothing: the indicator as it is
    for (std::size_t i = 0; i < n; ++i)
      through[i] = coverage[i] > 0 ? through_share(hole[i], through[i]) : 0.0f;
  }
  drop_loose_scraps(through, coverage, width, height,
                    static_cast<std::size_t>(kLooseScrap / std::max(texel_area, 1e-18)), seam_texels);
}

}  // namespace corrode
