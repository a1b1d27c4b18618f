// PointGrid: every point in the cells around a query, in the documented order (cells by z, y, x,
// then the later insertions first), which callers that sum over the points rely on for their bits.
#include "core/seawater/environment/point_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <tuple>
#include <vector>

#include "core/util/random.h"

namespace corrode {
namespace {

struct Placed {
  std::array<std::int64_t, 3> cell;
  std::uint32_t id;
  std::size_t inserted;
};

TEST(PointGrid, VisitsTheCellsAroundAQueryInOrder) {
  const Vec3 lo(-1, -2, 0), hi(3, 1, 0.5);
  const double cell = 0.1;
  PointGrid grid(lo, hi, cell);
  ASSERT_EQ(grid.cell_size(), cell);  // few enough cells: no widening
  const auto dims = [&](int a) { return std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil((hi[a] - lo[a]) / cell))); };
  Random random(11, 0, 0);
  std::vector<Placed> placed;
  std::vector<Vec3> points;
  for (std::uint32_t i = 0; i < 3000; ++i) {
    // Clustered on a few planes, as a surface would be, so many blocks stay empty.
    const Vec3 p(lo.x + 4 * random.uniform(), lo.y + 3 * random.uniform(), 0.1 * std::floor(5 * random.uniform()));
    const std::uint32_t id = i % 7 == 0 ? i / 2 : i;  // ids may repeat
    grid.insert(id, p);
    points.push_back(p);
    std::array<std::int64_t, 3> c{};
    for (int a = 0; a < 3; ++a) c[a] = std::clamp(static_cast<std::int64_t>(std::floor((p[a] - lo[a]) / cell)), std::int64_t{0}, dims(a) - 1);
    placed.push_back({c, id, i});
  }
  for (const Vec3& q : {Vec3(0.55, -0.3, 0.2), Vec3(-1, -2, 0), Vec3(2.97, 0.98, 0.45), Vec3(1, 0, 5)}) {
    const double r = 0.23;
    std::vector<Placed> expected;
    for (const Placed& p : placed) {
      bool near = true;
      for (int a = 0; a < 3; ++a) {
        const auto from = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor((q[a] - r - lo[a]) / cell)), 0, dims(a) - 1);
        const auto to = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor((q[a] + r - lo[a]) / cell)), 0, dims(a) - 1);
        near = near && p.cell[a] >= from && p.cell[a] <= to;
      }
      if (near) expected.push_back(p);
    }
    std::sort(expected.begin(), expected.end(), [](const Placed& a, const Placed& b) {
      return std::tie(a.cell[2], a.cell[1], a.cell[0], b.inserted) < std::tie(b.cell[2], b.cell[1], b.cell[0], a.inserted);
    });
    std::vector<std::uint32_t> want, got;
    for (const Placed& p : expected) want.push_back(p.id);
    grid.for_each_near(q, r, [&](std::uint32_t id) { got.push_back(id); });
    EXPECT_EQ(got, want);
    if (q.z < 1) {
      EXPECT_GT(got.size(), 10u);
    }
  }
}

}  // namespace
}  // namespace corrode
