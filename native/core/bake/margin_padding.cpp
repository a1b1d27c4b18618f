#include "core/bake/margin_padding.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <string>

#include "core/util/errors.h"
#include "core/util/large_buffer.h"

namespace corrode {

namespace {

// The 8-neighbourhood in a fixed order (bit k of PaddingPlan::neighbours is offset k).
constexpr int kDx[8] = {-1, 0, 1, -1, 1, -1, 0, 1};
constexpr int kDy[8] = {-1, -1, -1, 0, 0, 1, 1, 1};

std::uint8_t filled_neighbours(const LargeVector<std::uint8_t>& filled, int w, int h, int x, int y) {
  std::uint8_t mask = 0;
  for (int k = 0; k < 8; ++k) {
    const int nx = x + kDx[k], ny = y + kDy[k];
    if (nx >= 0 && ny >= 0 && nx < w && ny < h && filled[static_cast<std::size_t>(ny) * w + nx])
      mask = static_cast<std::uint8_t>(mask | (1u << k));
  }
  return mask;
}

}  // namespace

PaddingPlan plan_padding(const TexelCoverage& coverage, int margin) {
  if (margin < 0 || margin > 4096) throw InvalidInput("margin must be in [0, 4096] texels, got " + std::to_string(margin));
  const int w = coverage.width, h = coverage.height;
  PaddingPlan plan;
  plan.width = w;
  plan.height = h;
  plan.pass_start.push_back(0);
  if (margin == 0) return plan;
  LargeVector<std::uint8_t> filled(coverage.triangle.size());  // every byte written here
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, filled.size(), 1 << 16), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) filled[i] = coverage.triangle[i] >= 0;
  });

  // Pass 0: empty texels beside the islands, found row by row in parallel, kept in row order.
  std::vector<std::vector<std::uint32_t>> rows(static_cast<std::size_t>(h));
  tbb::parallel_for(0, h, [&](int y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      if (!filled[i] && filled_neighbours(filled, w, h, x, y)) rows[static_cast<std::size_t>(y)].push_back(static_cast<std::uint32_t>(i));
    }
  });
  std::vector<std::uint32_t> ring;
  for (const auto& row : rows) ring.insert(ring.end(), row.begin(), row.end());

  for (int pass = 0; pass < margin && !ring.empty(); ++pass) {
    const std::size_t start = plan.texel.size();
    plan.texel.insert(plan.texel.end(), ring.begin(), ring.end());
    plan.neighbours.resize(plan.texel.size());
    tbb::parallel_for(start, plan.texel.size(), [&](std::size_t r) {
      const int x = static_cast<int>(plan.texel[r] % static_cast<std::uint32_t>(w));
      const int y = static_cast<int>(plan.texel[r] / static_cast<std::uint32_t>(w));
      plan.neighbours[r] = filled_neighbours(filled, w, h, x, y);
    });
    for (std::size_t r = start; r < plan.texel.size(); ++r) filled[plan.texel[r]] = 1;
    plan.pass_start.push_back(plan.texel.size());
    // The next ring: empty neighbours of this one (each texel once, ascending).
    std::vector<std::uint32_t> next;
    for (std::size_t r = start; r < plan.texel.size(); ++r) {
      const int x = static_cast<int>(plan.texel[r] % static_cast<std::uint32_t>(w));
      const int y = static_cast<int>(plan.texel[r] / static_cast<std::uint32_t>(w));
      for (int k = 0; k < 8; ++k) {
        const int nx = x + kDx[k], ny = y + kDy[k];
        if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
        const std::size_t j = static_cast<std::size_t>(ny) * w + nx;
        if (!filled[j]) next.push_back(static_cast<std::uint32_t>(j));
      }
    }
    std::sort(next.begin(), next.end());
    next.erase(std::unique(next.begin(), next.end()), next.end());
    ring = std::move(next);
  }
  return plan;
}

void apply_padding(const PaddingPlan& plan, std::span<float> plane) {
  const int w = plan.width;
  if (plane.size() != static_cast<std::size_t>(plan.width) * static_cast<std::size_t>(plan.height))
    throw InvalidInput("apply_padding: the plane does not match the plan's size");
  for (std::size_t pass = 0; pass + 1 < plan.pass_start.size(); ++pass) {
    // Texels of one pass read only texels filled before it: safe to write in place, in parallel.
    tbb::parallel_for(plan.pass_start[pass], plan.pass_start[pass + 1], [&](std::size_t r) {
      const std::uint32_t i = plan.texel[r];
      const int x = static_cast<int>(i % static_cast<std::uint32_t>(w)), y = static_cast<int>(i / static_cast<std::uint32_t>(w));
      double sum = 0;
      int count = 0;
      for (int k = 0; k < 8; ++k)
        if (plan.neighbours[r] & (1u << k)) {
          sum += plane[static_cast<std::size_t>(y + kDy[k]) * w + (x + kDx[k])];
          ++count;
        }
      plane[i] = static_cast<float>(sum / count);
    });
  }
}

void dilate(TexelImage& image, const TexelCoverage& coverage, int margin) {
  const PaddingPlan plan = plan_padding(coverage, margin);
  for (auto& plane : image.channels) apply_padding(plan, plane);
}

}  // namespace corrode
