// corner_terms: every batch size gives the bits of the one-ring's per-corner formulas written out
// with Vec3 arithmetic, including corners without area.
#include "core/fields/corner_terms.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

namespace corrode {
namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(CornerTerms, EveryBatchSizeGivesTheFormulasBits) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> coordinate(-2.0, 2.0);
  const auto point = [&] { return Vec3{coordinate(random), coordinate(random), coordinate(random)}; };
  for (int count = 1; count <= kCornerBatch; ++count) {
    for (int trial = 0; trial < 50; ++trial) {
      const Vec3 p = point();
      CornerBatch batch;
      std::vector<Vec3> qs, rs;
      for (int k = 0; k < count; ++k) {
        Vec3 q = point(), r = point();
        if (k == trial % count) q = r = p;  // a corner without area
        if (k == (trial + 1) % count && count > 2) r = q;
        qs.push_back(q);
        rs.push_back(r);
        batch.qx[k] = q.x, batch.qy[k] = q.y, batch.qz[k] = q.z;
        batch.rx[k] = r.x, batch.ry[k] = r.y, batch.rz[k] = r.z;
      }
      corner_terms(p, count, batch);
      for (int k = 0; k < count; ++k) {
        const Vec3 pq = qs[k] - p, pr = rs[k] - p, qr = rs[k] - qs[k];
        const double twice_area = length(cross(pq, pr));
        const double dot_p = dot(pq, pr), dot_q = -dot(pq, qr), dot_r = dot(pr, qr);
        const double cot_q = dot_q / twice_area, cot_r = dot_r / twice_area;
        const Vec3 lap = cot_r * (p - qs[k]) + cot_q * (p - rs[k]);
        const double voronoi = (length_squared(pr) * cot_q + length_squared(pq) * cot_r) / 8;
        SCOPED_TRACE(testing::Message() << "count " << count << " corner " << k);
        ASSERT_TRUE(same_bits(batch.twice_area[k], twice_area));
        ASSERT_TRUE(same_bits(batch.dot_p[k], dot_p));
        ASSERT_TRUE(same_bits(batch.dot_q[k], dot_q));
        ASSERT_TRUE(same_bits(batch.dot_r[k], dot_r));
        if (!(twice_area > 0)) continue;  // the rest divide by zero: never read
        ASSERT_TRUE(same_bits(batch.lap_x[k], lap.x));
        ASSERT_TRUE(same_bits(batch.lap_y[k], lap.y));
        ASSERT_TRUE(same_bits(batch.lap_z[k], lap.z));
        ASSERT_TRUE(same_bits(batch.voronoi[k], voronoi));
      }
    }
  }
}

}  // namespace
}  // namespace corrode
