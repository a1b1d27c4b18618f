#include "core/fields/visit_frame.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <vector>

#include "core/fields/accessibility.h"
#include "core/fields/current.h"
#include "core/mesh/shape_generators.h"
#include "core/mesh/spatial_order.h"
#include "core/util/errors.h"

namespace corrode {
namespace {

TEST(VisitFrame, HoldsEachVertexsDataAtItsPlaceInTheOrder) {
  const SurfaceMesh torus = shapes::torus(1.0, 0.35, 120, 48);
  const LargeVector<std::uint32_t> order = spatial_order(torus);
  const RaySharing plan = plan_ray_sharing(torus, order, 0.05 * torus.bounding_diagonal());
  const VisitFrame frame(torus, order, plan);
  ASSERT_EQ(frame.size(), torus.vertex_count());
  std::vector<std::uint32_t> rank(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) rank[order[i]] = static_cast<std::uint32_t>(i);
  for (std::size_t i = 0; i < order.size(); ++i) {
    const std::size_t v = order[i];
    // The same bits as the mesh's.
    EXPECT_EQ(frame.position(i).x, torus.position(v).x);
    EXPECT_EQ(frame.position(i).y, torus.position(v).y);
    EXPECT_EQ(frame.position(i).z, torus.position(v).z);
    EXPECT_EQ(frame.normal(i).x, torus.vertex_normal(v).x);
    EXPECT_EQ(frame.normal(i).z, torus.vertex_normal(v).z);
    EXPECT_EQ(frame.factor(i), plan.factor[v]);
    EXPECT_EQ(frame.own_class(i), plan.colour[v] % plan.factor[v]);
    std::vector<std::uint32_t> want;
    for (std::uint32_t u : torus.vertex_neighbours(v)) want.push_back(rank[u]);
    const auto got = frame.ring(i);
    ASSERT_TRUE(std::equal(got.begin(), got.end(), want.begin(), want.end())) << "vertex " << v;
  }
}

TEST(VisitFrame, PlanMadeWithTheFrameIsThePlanAndFrameMadeApart) {
  // The plan coloured from the frame's rings: the same factors and colours as from the mesh's,
  // and the frame the one made from that plan; on a torus in ring order and renumbered at random.
  for (const SurfaceMesh& mesh : {shapes::torus(1.0, 0.35, 240, 96),
                                  shapes::with_shuffled_vertices(shapes::torus(1.0, 0.35, 240, 96))}) {
    const LargeVector<std::uint32_t> order = spatial_order(mesh);
    const double cap = 0.05 * mesh.bounding_diagonal();
    const RaySharing apart = plan_ray_sharing(mesh, order, cap);
    ASSERT_TRUE(apart.active());
    std::optional<VisitFrame> frame;
    const RaySharing with = plan_ray_sharing(mesh, order, cap, &frame);
    EXPECT_EQ(with.factor, apart.factor);
    EXPECT_EQ(with.colour, apart.colour);
    ASSERT_TRUE(frame.has_value());
    const VisitFrame expected(mesh, order, apart);
    ASSERT_EQ(frame->size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) {
      ASSERT_EQ(frame->factor(i), expected.factor(i)) << i;
      ASSERT_EQ(frame->own_class(i), expected.own_class(i)) << i;
      ASSERT_EQ(frame->position(i).x, expected.position(i).x) << i;
      const auto a = frame->ring(i), b = expected.ring(i);
      ASSERT_TRUE(std::equal(a.begin(), a.end(), b.begin(), b.end())) << i;
    }
  }
  // Nothing shared (a coarse torus at a small scale): no frame. An order that is no
  // permutation is refused.
  const SurfaceMesh coarse = shapes::torus(1.0, 0.35, 24, 12);
  const LargeVector<std::uint32_t> coarse_order = spatial_order(coarse);
  std::optional<VisitFrame> frame;
  EXPECT_FALSE(plan_ray_sharing(coarse, coarse_order, 0.01, &frame).active());
  EXPECT_FALSE(frame.has_value());
  const SurfaceMesh torus = shapes::torus(1.0, 0.35, 240, 96);
  const LargeVector<std::uint32_t> torus_order = spatial_order(torus);
  std::vector<std::uint32_t> repeated(torus_order.begin(), torus_order.end());
  repeated[2] = repeated[1];
  EXPECT_THROW(plan_ray_sharing(torus, repeated, 0.05 * torus.bounding_diagonal(), &frame), InvalidInput);
}

TEST(VisitFrame, RefusesAnOrderThatIsNoPermutationAndAForeignPlan) {
  const SurfaceMesh torus = shapes::torus(1.0, 0.35, 40, 16);
  const LargeVector<std::uint32_t> order = spatial_order(torus);
  const RaySharing plan = plan_ray_sharing(torus, order, 1.0);
  std::vector<std::uint32_t> repeated(order.begin(), order.end());
  repeated.back() = repeated.front();
  EXPECT_THROW(VisitFrame(torus, repeated, plan), InvalidInput);
  std::vector<std::uint32_t> out_of_range(order.begin(), order.end());
  out_of_range[3] = static_cast<std::uint32_t>(torus.vertex_count());
  EXPECT_THROW(VisitFrame(torus, out_of_range, plan), InvalidInput);
  EXPECT_THROW(VisitFrame(torus, std::span(repeated).first(5), plan), InvalidInput);
  const SurfaceMesh other = shapes::torus(1.0, 0.35, 30, 12);
  EXPECT_THROW(VisitFrame(torus, order, plan_ray_sharing(other, spatial_order(other), 1.0)),
               InvalidInput);
  RaySharing broken = plan_ray_sharing(torus, order, 1.0);
  broken.factor[7] = 0;
  EXPECT_THROW(VisitFrame(torus, order, broken), InvalidInput);
}

TEST(VisitFrame, RayStagesGivenTheFrameGiveTheBitsTheyGiveWithTheirOwn) {
  const SurfaceMesh torus = shapes::torus(1.0, 0.35, 240, 96);
  const RayScene scene(torus, {});
  const LargeVector<std::uint32_t> order = spatial_order(torus);
  const double cap = 0.05 * torus.bounding_diagonal();
  const RaySharing plan = plan_ray_sharing(torus, order, cap);
  ASSERT_TRUE(plan.active());
  const VisitFrame frame(torus, order, plan);
  Progress progress;
  const Progress::Span span(progress, 0, 1, "stage");
  EXPECT_EQ(compute_accessibility(torus, scene, cap, 32, 5, span, order, &plan, &frame),
            compute_accessibility(torus, scene, cap, 32, 5, span, order, &plan));
  const std::vector<Current> currents = {{{1, 0.2, -0.3}, 1.0, 20.0}, {{0, 0, -1}, 2.0, 0.0}};
  const std::vector<std::uint64_t> seeds = {4, 5};
  EXPECT_EQ(compute_currents(torus, scene, currents, 16, seeds, span, order, &plan, &frame),
            compute_currents(torus, scene, currents, 16, seeds, span, order, &plan));
  // A frame of another mesh is refused before it is read.
  const SurfaceMesh other = shapes::torus(1.0, 0.35, 60, 24);
  const LargeVector<std::uint32_t> other_order = spatial_order(other);
  const VisitFrame other_frame(other, other_order, plan_ray_sharing(other, other_order, cap));
  EXPECT_THROW(compute_accessibility(torus, scene, cap, 32, 5, span, order, &plan, &other_frame),
               InvalidInput);
  EXPECT_THROW(compute_currents(torus, scene, currents, 16, seeds, span, order, &plan, &other_frame),
               InvalidInput);
}

}  // namespace
}  // namespace corrode
