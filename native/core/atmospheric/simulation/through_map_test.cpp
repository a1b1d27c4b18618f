#include "core/atmospheric/simulation/through_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace corrode {
namespace {

// A 40 x 40 map of 1 mm texels (kLooseScrap: 30 of them), all on the surface unless told, with
// the walk's holes over columns 0..9 of rows 5..20 but for a 3 x 3 scrap of metal at the map's
// left edge (columns 0..2, rows 10..12); texels too large for the smoothing, so the indicator is
// the field as it is.
struct Sheet {
  static constexpr int kSide = 40;
  std::vector<float> through = std::vector<float>(kSide * kSide, 0.0f), thinned = through,
                     coverage = std::vector<float>(kSide * kSide, 1.0f);  // through: the walk's holes here
  Sheet() {
    for (int y = 5; y <= 20; ++y)
      for (int x = 0; x < 10; ++x) through[index(x, y)] = in_scrap(x, y) ? 0.0f : 1.0f;
  }
  static bool in_scrap(int x, int y) { return x <= 2 && y >= 10 && y <= 12; }
  static std::size_t index(int x, int y) { return static_cast<std::size_t>(y) * kSide + x; }
  void run(const std::vector<std::uint32_t>& seams = {}) {
    std::vector<float> hole = through;
    through = thinned;
    through_field(through, hole, coverage, kSide, kSide, 0.1, 1e-6, seams);
  }
  bool scrap_fell_out() const {
    for (int y = 10; y <= 12; ++y)
      for (int x = 0; x <= 2; ++x)
        if (through[index(x, y)] <= 0.5f) return false;
    return true;
  }
};

TEST(ThroughMap, AScrapHeldOnlyByTheSheetsEdgeFallsOut) {
  Sheet sheet;
  sheet.run();
  EXPECT_TRUE(sheet.scrap_fell_out());
  EXPECT_EQ(sheet.through[Sheet::index(30, 30)], 0.0f);  // the sheet's body stays
  EXPECT_EQ(sheet.through[Sheet::index(0, 30)], 0.0f);   // and its edge below the holes
}

TEST(ThroughMap, AScrapAtAnIslandsEdgeFallsOutToo) {
  // The same scrap, the map's edge replaced by texels off the surface (the island ends there).
  Sheet sheet;
  for (int y = 0; y < Sheet::kSide; ++y) sheet.coverage[Sheet::index(0, y)] = 0.0f, sheet.through[Sheet::index(0, y)] = 0.0f;
  sheet.run();
  for (int y = 10; y <= 12; ++y)
    for (int x = 1; x <= 2; ++x) EXPECT_GT(sheet.through[Sheet::index(x, y)], 0.5f) << x << ", " << y;
  EXPECT_EQ(sheet.through[Sheet::index(0, 11)], 0.0f);  // off the surface stays 0
}

TEST(ThroughMap, AScrapOnASeamStays) {
  // Its edge texels link across a seam: the metal may go on in another island.
  Sheet sheet;
  sheet.run({static_cast<std::uint32_t>(Sheet::index(0, 11))});
  for (int y = 10; y <= 12; ++y)
    for (int x = 0; x <= 2; ++x) EXPECT_EQ(sheet.through[Sheet::index(x, y)], 0.0f) << x << ", " << y;
}

TEST(ThroughMap, ALargerPieceAtTheEdgeStays) {
  // 6 x 6 texels (36 mm^2) is above kLooseScrap: it stays where holes and the edge enclose it.
  Sheet sheet;
  for (int y = 5; y <= 20; ++y)
    for (int x = 0; x < 10; ++x) sheet.through[Sheet::index(x, y)] = (x <= 5 && y >= 8 && y <= 13) ? 0.0f : 1.0f;
  sheet.run();
  EXPECT_EQ(sheet.through[Sheet::index(3, 10)], 0.0f);
}

TEST(ThroughMap, ASmallPartOfItsOwnStays) {
  // A 4 x 4 mm island (16 mm^2, under kLooseScrap) with one hole at a corner: bordered by its
  // edge more than by the hole, it is a part, not a scrap in a hole.
  constexpr int side = 10;
  std::vector<float> hole(side * side, 0.0f), coverage(side * side, 0.0f), through(side * side, 0.0f);
  for (int y = 3; y < 7; ++y)
    for (int x = 3; x < 7; ++x) coverage[static_cast<std::size_t>(y) * side + x] = 1.0f;
  hole[3 * side + 3] = 1.0f;
  through_field(through, hole, coverage, side, side, 0.1, 1e-6, {});
  EXPECT_EQ(through[3 * side + 3], 1.0f);
  for (int y = 3; y < 7; ++y)
    for (int x = 3; x < 7; ++x) {
      if (x != 3 || y != 3) {
        EXPECT_EQ(through[static_cast<std::size_t>(y) * side + x], 0.0f) << x << ", " << y;
      }
    }
}

// Smoothed (sigma 2 texels), through is the holes' share weighted by the surface around each
// texel, (G * hole x coverage) / (G * coverage) with G the 2D Gaussian, raised to 0.45 x the
// thinned share: checked against that sum taken directly over a map with an island's edge.
TEST(ThroughMap, TheSmoothedShareIsTheGaussianOverTheSurface) {
  constexpr int w = 24, h = 20;
  std::vector<float> hole(w * h), coverage(w * h), thinned(w * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      coverage[i] = x < 19 ? 1.0f : 0.0f;
      hole[i] = coverage[i] > 0 && (x - 9) * (x - 9) + (y - 8) * (y - 8) < 20 ? 1.0f : 0.0f;
      thinned[i] = coverage[i] * static_cast<float>(x) / 40.0f;
    }
  std::vector<float> through = thinned;
  through_field(through, hole, coverage, w, h, 2.0, 1e-12, {});
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      double sum = 0, total = 0;
      for (int dy = -6; dy <= 6; ++dy)
        for (int dx = -6; dx <= 6; ++dx) {
          const int u = x + dx, v = y + dy;
          if (u < 0 || v < 0 || u >= w || v >= h) continue;
          const std::size_t j = static_cast<std::size_t>(v) * w + u;
          const double g = std::exp(-0.5 * (dx * dx + dy * dy) / 4.0);
          sum += g * hole[j] * coverage[j];
          total += g * coverage[j];
        }
      const double expected = coverage[i] > 0 ? std::max(sum / total, 0.45 * thinned[i]) : 0.0;
      EXPECT_NEAR(through[i], expected, 1e-5) << x << ", " << y;
    }
}

}  // namespace
}  // namespace corrode
