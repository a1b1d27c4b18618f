#include "core/fields/ray_sharing.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <vector>

#include "core/fields/accessibility.h"
#include "core/fields/current.h"
#include "core/mesh/shape_generators.h"
#include "core/mesh/spatial_order.h"
#include "core/util/errors.h"

namespace corrode {
namespace {

RaySharing plan_for(const SurfaceMesh& mesh, double scale) {
  return plan_ray_sharing(mesh, spatial_order(mesh), scale);
}

VertexRow accessibility(const SurfaceMesh& mesh, const RayScene& scene, double cap,
                                 const RaySharing* sharing, std::uint64_t seed = 1) {
  Progress progress;
  return compute_accessibility(mesh, scene, cap, 32, seed, Progress::Span(progress, 0, 1, "a"), {},
                               sharing);
}

VertexRow current(const SurfaceMesh& mesh, const RayScene& scene, const Current& c,
                           const RaySharing* sharing, std::uint64_t seed = 1, int samples = 16) {
  Progress progress;
  return compute_current(mesh, scene, c, samples, seed, Progress::Span(progress, 0, 1, "c"), {}, sharing);
}

double mean_abs_difference(const VertexRow& a, const VertexRow& b) {
  double sum = 0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += std::abs(a[i] - b[i]);
  return sum / static_cast<double>(a.size());
}

TEST(RaySharing, TheFactorFollowsTheRingAgainstTheScale) {
  EXPECT_EQ(sharing_factor(0.2, 1.0), 1);     // ring at a fifth of the scale
  EXPECT_EQ(sharing_factor(0.125, 1.0), 2);   // an eighth
  EXPECT_EQ(sharing_factor(0.07, 1.0), 2);
  EXPECT_EQ(sharing_factor(0.0625, 1.0), 4);  // a sixteenth
  EXPECT_EQ(sharing_factor(0.001, 1.0), 4);
  EXPECT_EQ(sharing_factor(0.01, 0.0), 1);    // no scale: no sharing
  EXPECT_EQ(sharing_factor(0.0, 1.0), 1);     // isolated vertex
}

TEST(RaySharing, EachVertexsFactorIsThatOfItsMeanRingEdge) {
  // A UV sphere's rings run from long edges at the equator to short ones at the poles, and a
  // slotted block's from square cells to long strips: the plan may settle a factor from the
  // longest edge alone, but it must be the factor of the mean edge.
  for (const SurfaceMesh& mesh : {shapes::ellipsoid(0.5, 0.5, 0.3, 40, 120), shapes::slotted_block(0.1, 0.2, 0.6, 0.01)}) {
    for (double scale : {0.05, 0.2, 0.6}) {
      const RaySharing plan = plan_for(mesh, scale);
      for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
        double sum = 0;
        const auto ring = mesh.vertex_neighbours(v);
        for (std::uint32_t u : ring) sum += length(mesh.position(u) - mesh.position(v));
        const double mean = ring.empty() ? 0.0 : sum / static_cast<double>(ring.size());
        ASSERT_EQ(plan.factor[v], sharing_factor(mean, scale)) << "vertex " << v << ", scale " << scale;
      }
    }
  }
}

TEST(RaySharing, ACoarseMeshSharesNothing) {
  // The bench's 10k torus: edges about a third of 5 % of its diagonal.
  const SurfaceMesh torus = shapes::torus(1.0, 0.35, 100, 50);
  const RaySharing plan = plan_for(torus, 0.05 * torus.bounding_diagonal());
  EXPECT_FALSE(plan.active());
  EXPECT_DOUBLE_EQ(own_sample_share(plan), 1.0);
  for (std::size_t v = 0; v < torus.vertex_count(); ++v) EXPECT_TRUE(plan.traces(v, 5));
}

TEST(RaySharing, EachVertexTracesOneClassAndTheRingsHoldEveryClass) {
  const SurfaceMesh plane = shapes::plane(1.0, 100);  // edges of 0.01 against a scale of 0.2
  const RaySharing plan = plan_for(plane, 0.2);
  ASSERT_TRUE(plan.active());
  EXPECT_NEAR(own_sample_share(plan), 0.25, 1e-12);
  std::size_t full_rings = 0, inner = 0;
  for (std::size_t v = 0; v < plane.vertex_count(); ++v) {
    ASSERT_EQ(plan.factor[v], 4);
    // own_count / own_sample list exactly the samples traces() says.
    std::vector<int> own;
    for (int s = 0; s < 30; ++s)
      if (plan.traces(v, s)) own.push_back(s);
    ASSERT_EQ(plan.own_count(v, 30), static_cast<int>(own.size()));
    for (std::size_t i = 0; i < own.size(); ++i) ASSERT_EQ(plan.own_sample(v, static_cast<int>(i)), own[i]);
    unsigned classes = 1u << plan.colour[v];
    for (std::uint32_t u : plane.vertex_neighbours(v)) classes |= 1u << plan.colour[u];
    if (plane.is_boundary_vertex(v)) continue;
    ++inner;
    full_rings += classes == 0xf;
  }
  // Least-held colours spread the classes: nearly every inner ring holds all four (random
  // colours would leave a class out of about half of them).
  EXPECT_GT(static_cast<double>(full_rings), 0.95 * static_cast<double>(inner));
  EXPECT_THROW(plan_ray_sharing(plane, std::vector<std::uint32_t>(3), 0.2), InvalidInput);
}

TEST(RaySharing, AnInactivePlanGivesTheUnsharedFieldsBitForBit) {
  const SurfaceMesh torus = shapes::torus(1.0, 0.35, 60, 30);
  const SurfaceMesh sphere = shapes::icosphere(0.5, 3);
  const RayScene scene(torus, {sphere});
  const RaySharing plan = plan_for(torus, 0.1);
  ASSERT_FALSE(plan.active());
  EXPECT_EQ(accessibility(torus, scene, 0.3, &plan), accessibility(torus, scene, 0.3, nullptr));
  const Current c{{1, 0, -0.2}, 1.0, 15.0};
  EXPECT_EQ(current(torus, scene, c, &plan), current(torus, scene, c, nullptr));
}

TEST(RaySharing, SharedAccessibilityStillReadsTheSlotAndDiffersFromTracingAllByLessThanNoise) {
  // A dense slotted block: the slot floor's sphere is half the width, the flanges reach the cap.
  const double w = 0.1, depth = 0.2, length = 0.6, cap = 0.2;
  const SurfaceMesh block = shapes::slotted_block(w, depth, length, 0.005);
  const RayScene scene(block, {});
  const RaySharing plan = plan_for(block, cap);
  ASSERT_TRUE(plan.active());
  const VertexRow shared = accessibility(block, scene, cap, &plan);
  const VertexRow all = accessibility(block, scene, cap, nullptr);
  const VertexRow other_seed = accessibility(block, scene, cap, nullptr, 2);
  int centre = 0;
  double centre_sum = 0;
  for (std::size_t v = 0; v < block.vertex_count(); ++v) {
    ASSERT_GE(shared[v], 0.0f);
    ASSERT_LE(shared[v], static_cast<float>(cap));
    const Vec3& p = block.position(v);
    if (std::abs(p.y) > 0.15 || std::abs(p.x) > 1e-9 || std::abs(p.z) > 1e-9) continue;
    ++centre;
    EXPECT_GE(shared[v], 0.5 * w * 0.999) << "centre vertex " << v;
    EXPECT_LE(shared[v], 0.5 * w * 1.15) << "centre vertex " << v;  // the tail of 8 rays' own
    centre_sum += shared[v];
  }
  EXPECT_GT(centre, 10);
  EXPECT_LT(centre_sum / centre, 0.5 * w * 1.03);  // on the whole, as close as all 32 rays (1.015)
  // Tracing a class and borrowing the ring's hits moves a vertex about as much as another seed
  // of the full set of rays does.
  const double noise = mean_abs_difference(all, other_seed);
  EXPECT_LT(mean_abs_difference(shared, all), 1.5 * noise + 1e-4 * cap);
}

TEST(RaySharing, SharedCurrentKeepsTheShadowAndItsMean) {
  // A dense ground plane under a box that shades part of it from a current coming down at it.
  const SurfaceMesh ground = shapes::plane(2.0, 160);
  const SurfaceMesh box = shapes::translated(shapes::box(0.4, 0.4, 0.4, 4), {0, 0, 0.4});
  const RayScene scene(ground, {box});
  const RaySharing plan = plan_for(ground, 0.1 * ground.bounding_diagonal());
  ASSERT_TRUE(plan.active());
  const Current c{{0.3, 0.0, -1.0}, 1.0, 10.0};
  // 16, 32 and 48 samples: the first pass keeps which samples each vertex traced in 16 bits up to
  // 16 samples, in 32 up to 32, in 64 above.
  for (int samples : {16, 32, 48}) {
    SCOPED_TRACE(samples);
    const VertexRow shared = current(ground, scene, c, &plan, 1, samples);
    const VertexRow all = current(ground, scene, c, nullptr, 1, samples);
    const VertexRow other_seed = current(ground, scene, c, nullptr, 2, samples);
    double mean_shared = 0, mean_all = 0;
    std::size_t shadow_shared = 0, shadow_all = 0;
    for (std::size_t v = 0; v < ground.vertex_count(); ++v) {
      mean_shared += shared[v];
      mean_all += all[v];
      shadow_shared += shared[v] < 0.5f * all[0];  // vertex 0, a corner, sees the whole disk
      shadow_all += all[v] < 0.5f * all[0];
  }
  const double n = static_cast<double>(ground.vertex_count());
  EXPECT_GT(shadow_all, ground.vertex_count() / 50);  // the box does shade the plane
  EXPECT_NEAR(mean_shared / n, mean_all / n, 0.01 * all[0]);
  EXPECT_NEAR(static_cast<double>(shadow_shared), static_cast<double>(shadow_all), 0.05 * static_cast<double>(shadow_all));
  EXPECT_LT(mean_abs_difference(shared, all), mean_abs_difference(all, other_seed) + 1e-6);
  }
}

TEST(RaySharing, SharedCurrentAtAPoleOfHundredsOfNeighboursStaysAMean) {
  // The poles of a fine UV sphere have 1200 neighbours, 300 of each class, and a screen above
  // its top half with its edge over the pole puts the pole on the shadow edge of its samples:
  // the ring's mean of each sample's visibility must count all 300 (it once counted in bytes).
  const SurfaceMesh sphere = shapes::ellipsoid(0.5, 0.5, 0.5, 30, 1200);
  const SurfaceMesh screen = shapes::translated(shapes::box(1.0, 2.0, 0.02, 2), {-0.5, 0, 1.0});
  const RayScene scene(sphere, {screen});
  const RaySharing plan = plan_for(sphere, 1.0);
  std::size_t pole = 0;
  for (std::size_t v = 1; v < sphere.vertex_count(); ++v)
    if (sphere.position(v).z > sphere.position(pole).z) pole = v;
  ASSERT_GE(sphere.vertex_neighbours(pole).size(), 1200u);
  ASSERT_EQ(plan.factor[pole], 4);
  const Current c{{0, 0, -1}, 1.0, 20.0};
  const VertexRow shared = current(sphere, scene, c, &plan);
  double all = 0;  // the unshared pole's value, averaged over seeds
  constexpr int kSeeds = 4;
  for (int seed = 1; seed <= kSeeds; ++seed) all += current(sphere, scene, c, nullptr, seed)[pole];
  all /= kSeeds;
  EXPECT_GT(all, 0.3);  // about half the disk reaches the pole
  EXPECT_LT(all, 0.7);
  // Within 0.035 here; counting in bytes gave 0.68.
  EXPECT_NEAR(shared[pole], all, 0.08);
}

TEST(RaySharing, SharedFieldsAreTheSameOnOneAndTwoThreads) {
  const SurfaceMesh torus = shapes::torus(1.0, 0.35, 400, 160);
  const SurfaceMesh sphere = shapes::icosphere(0.5, 3);
  const RayScene scene(torus, {sphere});
  const RaySharing plan = plan_for(torus, 0.05 * torus.bounding_diagonal());
  ASSERT_TRUE(plan.active());
  const Current c{{1, 0, -0.2}, 1.0, 15.0};
  VertexRow a1, c1, a2, c2;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    a1 = accessibility(torus, scene, 0.2, &plan);
    c1 = current(torus, scene, c, &plan);
  }
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    a2 = accessibility(torus, scene, 0.2, &plan);
    c2 = current(torus, scene, c, &plan);
  }
  EXPECT_EQ(a1, a2);
  EXPECT_EQ(c1, c2);
}

TEST(RaySharing, APlanForAnotherMeshIsRefused) {
  const SurfaceMesh small = shapes::plane(1.0, 4), large = shapes::plane(1.0, 8);
  const RayScene scene(small, {});
  const RaySharing plan = plan_for(large, 1.0);
  EXPECT_THROW(accessibility(small, scene, 0.1, &plan), InvalidInput);
  EXPECT_THROW(current(small, scene, Current{}, &plan), InvalidInput);
}

}  // namespace
}  // namespace corrode
