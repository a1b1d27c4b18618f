#include "core/fields/current.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <numbers>
#include <numeric>
#include <span>
#include <vector>

#include "core/fields/ray_sharing.h"
#include "core/mesh/shape_generators.h"
#include "core/mesh/spatial_order.h"
#include "core/util/errors.h"

namespace corrode {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

VertexRow current_field(const SurfaceMesh& mesh, const std::vector<SurfaceMesh>& occluders,
                                 const Current& current, int samples = 16, std::uint64_t seed = 3) {
  const RayScene scene(mesh, occluders);
  Progress progress;
  return compute_current(mesh, scene, current, samples, seed,
                         Progress::Span(progress, 0, 1, "current 1"));
}

// Mean of D . axis over the cone of half-angle theta_max, uniform in solid angle. Jittered
// strata reproduce it to a fraction of (1 - cos theta_max), hence the tolerances below.
double cone_mean_cos(double spread_degrees) { return (1 + std::cos(spread_degrees * kDegree)) / 2; }

TEST(Current, PlaneFacingTheCurrentGetsIntensityTimesCosine) {
  const SurfaceMesh plane = shapes::plane(1.0, 8);
  // Water flowing down at 30 degrees from the vertical onto a plane facing +Z.
  const double a = 30 * kDegree, intensity = 2.0;
  const Vec3 flow{std::sin(a), 0, -std::cos(a)};
  const VertexRow point = current_field(plane, {}, {flow, intensity, 0.0});
  for (float f : point) EXPECT_FLOAT_EQ(f, static_cast<float>(intensity * std::cos(a)));
  // A disk of directions averages to the cosine towards its centre times the disk's mean
  // cosine: each vertex to within the noise of 16 jittered samples, their mean much closer.
  const VertexRow disk = current_field(plane, {}, {flow, intensity, 15.0});
  const double expected = intensity * std::cos(a) * cone_mean_cos(15.0);
  double sum = 0;
  for (float f : disk) {
    EXPECT_NEAR(f, expected, 0.03 * intensity);
    sum += f;
  }
  EXPECT_NEAR(sum / static_cast<double>(disk.size()), expected, 0.003 * intensity);
}

TEST(Current, PlaneFacingAwayIsStillWater) {
  const SurfaceMesh plane = shapes::plane(1.0, 8);
  const VertexRow point = current_field(plane, {}, {{0, 0, 1}, 1.5, 0.0});
  for (float f : point) EXPECT_NEAR(f, -1.5, 1e-6);
  const VertexRow disk = current_field(plane, {}, {{0, 0, 1}, 1.5, 20.0});
  for (float f : disk) EXPECT_NEAR(f, -1.5 * cone_mean_cos(20.0), 0.01);
}

TEST(Current, GrazingFlowDoesNotSelfShadowFarFromTheOrigin) {
  // Water skimming a tilted flat plate at 2 degrees, the plate 3 km from the origin where float
  // spacing is 2e-4 m, so its vertices sit off their own triangles' planes by rounding: the ray
  // offset keeps every vertex lit by its own plate.
  const double tilt = 30 * kDegree, a = 2 * kDegree;
  std::vector<Vec3> positions = shapes::plane(10.0, 20).positions();
  for (Vec3& p : positions)
    p = Vec3{p.x, p.y * std::cos(tilt), p.y * std::sin(tilt)} + Vec3{3000, -2000, 1500};
  const SurfaceMesh plate(std::move(positions), shapes::plane(10.0, 20).triangles());
  const Vec3 n{0, -std::sin(tilt), std::cos(tilt)};  // the plate's normal
  const Vec3 along{0.6, 0.8 * std::cos(tilt), 0.8 * std::sin(tilt)};  // in the plate
  const Vec3 flow = -(along * std::cos(a) + n * std::sin(a));  // from 2 degrees above it
  const VertexRow f = current_field(plate, {}, {flow, 1.0, 0.0});
  for (float x : f) EXPECT_NEAR(x, std::sin(a), 1e-5);
}

TEST(Current, OccluderShadowsExactlyThePartBehindIt) {
  // A 0.6 m square at height 0.5 m over a 2 m plane, water falling straight down.
  const SurfaceMesh plane = shapes::plane(2.0, 40);
  const std::vector<SurfaceMesh> occluders = {shapes::translated(shapes::plane(0.6, 3), {0, 0, 0.5})};
  const VertexRow point = current_field(plane, occluders, {{0, 0, -1}, 1.0, 0.0});
  const VertexRow disk = current_field(plane, occluders, {{0, 0, -1}, 1.0, 5.0});
  int shadowed = 0, lit = 0;
  for (std::size_t v = 0; v < plane.vertex_count(); ++v) {
    const Vec3& p = plane.position(v);
    const double r = std::max(std::abs(p.x), std::abs(p.y));
    if (r < 0.29) {
      ++shadowed;
      EXPECT_EQ(point[v], 0.0f) << "vertex " << v;
    } else if (r > 0.31) {
      ++lit;
      EXPECT_NEAR(point[v], 1.0, 1e-6) << "vertex " << v;
    }
    // The 5 degree disk casts a penumbra of 0.5 tan 5 = 0.044 m about the edge.
    if (r < 0.25) {
      EXPECT_EQ(disk[v], 0.0f) << "vertex " << v;
    } else if (r > 0.35) {
      EXPECT_NEAR(disk[v], cone_mean_cos(5.0), 1e-3) << "vertex " << v;
    }
  }
  EXPECT_GT(shadowed, 100);
  EXPECT_GT(lit, 1000);
}

TEST(Current, BoxBackFacesAreStillWater) {
  // Water flowing along +X hits the -X face and leaves the +X face in its lee.
  const SurfaceMesh box = shapes::box(1.0, 1.0, 1.0, 8);
  const VertexRow f = current_field(box, {}, {{1, 0, 0}, 1.0, 15.0});
  int front = 0, back = 0;
  for (std::size_t v = 0; v < box.vertex_count(); ++v) {
    const Vec3& p = box.position(v);
    const bool interior = std::abs(p.y) < 0.45 && std::abs(p.z) < 0.45;
    if (!interior) continue;
    if (p.x < -0.49) {
      ++front;
      EXPECT_NEAR(f[v], cone_mean_cos(15.0), 0.01) << "vertex " << v;
    } else if (p.x > 0.49) {
      ++back;
      EXPECT_NEAR(f[v], -cone_mean_cos(15.0), 0.01) << "vertex " << v;
    }
  }
  EXPECT_GT(front, 20);
  EXPECT_GT(back, 20);
}

TEST(Current, SlotWallShadowsTheFloor) {
  // Water coming down at 45 degrees from -X: the upstream wall (depth 2w) shades the whole
  // floor of a slot of width w, while the flanges face it at cos 45.
  const double w = 0.1, depth = 0.2;
  const SurfaceMesh block = shapes::slotted_block(w, depth, 1.0, 0.0125);
  const Vec3 flow = normalized(Vec3{1, 0, -1});
  const VertexRow f = current_field(block, {}, {flow, 1.0, 0.0});
  int floor = 0, flange = 0;
  for (std::size_t v = 0; v < block.vertex_count(); ++v) {
    const Vec3& p = block.position(v);
    if (std::abs(p.y) > 0.3) continue;
    if (std::abs(p.z) < 1e-9 && std::abs(p.x) < 0.49 * w) {
      ++floor;
      EXPECT_EQ(f[v], 0.0f) << "floor vertex " << v;
    }
    if (std::abs(p.z - depth) < 1e-9 && std::abs(p.x) > 0.6 * w) {
      ++flange;
      EXPECT_NEAR(f[v], std::cos(45 * kDegree), 1e-6) << "flange vertex " << v;
    }
  }
  EXPECT_GT(floor, 50);
  EXPECT_GT(flange, 50);
}

TEST(Current, AnySampleCountIsUnbiased) {
  // Rows of unequal length when the count is not a square: their cells are weighted by area, so
  // the mean over many vertices (independent jitters) still converges to the disk's mean.
  const SurfaceMesh plane = shapes::plane(1.0, 30);
  for (int samples : {1, 2, 7, 10, 16, 30}) {
    const VertexRow f = current_field(plane, {}, {{0, 0, -1}, 1.0, 30.0}, samples);
    double sum = 0;
    for (float x : f) {
      EXPECT_GE(x, std::cos(30 * kDegree) - 1e-6);
      EXPECT_LE(x, 1.0 + 1e-6);
      sum += x;
    }
    EXPECT_NEAR(sum / static_cast<double>(f.size()), cone_mean_cos(30.0), 0.002)
        << samples << " samples";
  }
}

TEST(Current, DeterministicAcrossRunsAndThreadCounts) {
  const SurfaceMesh torus = shapes::torus(1.0, 0.35, 64, 24);
  const std::vector<SurfaceMesh> occluders = {shapes::translated(shapes::icosphere(0.4, 2), {-1.5, 0, 0})};
  const Current current{{1, 0.2, -0.3}, 1.0, 20.0};
  VertexRow one, two;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = current_field(torus, occluders, current, 16, 9);
  }
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    two = current_field(torus, occluders, current, 16, 9);
  }
  EXPECT_EQ(one, two);
  EXPECT_EQ(one, current_field(torus, occluders, current, 16, 9));
  EXPECT_NE(one, current_field(torus, occluders, current, 16, 10));
}

TEST(Current, DoesNotDependOnTheVisitingOrder) {
  const SurfaceMesh torus = shapes::torus(1.0, 0.35, 64, 24);
  const std::vector<SurfaceMesh> occluders = {shapes::translated(shapes::icosphere(0.4, 2), {-1.5, 0, 0})};
  const Current current{{1, 0.2, -0.3}, 1.0, 20.0};
  const RayScene scene(torus, occluders);
  Progress progress;
  const auto run = [&](std::span<const std::uint32_t> order) {
    return compute_current(torus, scene, current, 16, 9, Progress::Span(progress, 0, 1, "c"),
                           order);
  };
  std::vector<std::uint32_t> index_order(torus.vertex_count()), reversed;
  std::iota(index_order.begin(), index_order.end(), 0u);
  reversed.assign(index_order.rbegin(), index_order.rend());
  const VertexRow spatial = run({});
  EXPECT_EQ(spatial, run(index_order));
  EXPECT_EQ(spatial, run(reversed));
  EXPECT_THROW(run(std::span<const std::uint32_t>(index_order).first(3)), InvalidInput);
}

TEST(Current, SeveralAtOnceGiveEachOnesBitsAlone) {
  // A torus dense enough that its plan shares rays, an occluder, and five currents:
  // more than one sweep holds, one of them a point current (one direction, no disk).
  const SurfaceMesh torus = shapes::torus(1.0, 0.35, 240, 96);
  const std::vector<SurfaceMesh> occluders = {shapes::translated(shapes::icosphere(0.4, 2), {-1.5, 0, 0})};
  const RayScene scene(torus, occluders);
  const LargeVector<std::uint32_t> order = spatial_order(torus);
  const RaySharing plan = plan_ray_sharing(torus, order, 0.05 * torus.bounding_diagonal());
  ASSERT_TRUE(plan.active());
  const std::vector<Current> currents = {{{1, 0.2, -0.3}, 1.0, 20.0}, {{0, 1, -0.2}, 0.8, 15.0},
                                         {{-1, -1, 0.1}, 0.5, 25.0}, {{0, 0, -1}, 2.0, 0.0},
                                         {{0.3, -1, 0.5}, 1.5, 40.0}};
  const std::vector<std::uint64_t> seeds = {4, 5, 6, 7, 8};
  Progress progress;
  const Progress::Span span(progress, 0, 1, "currents");
  for (const RaySharing* sharing : {static_cast<const RaySharing*>(nullptr), &plan}) {
    const std::vector<VertexRow> together =
        compute_currents(torus, scene, currents, 16, seeds, span, order, sharing);
    ASSERT_EQ(together.size(), currents.size());
    for (std::size_t k = 0; k < currents.size(); ++k)
      EXPECT_EQ(together[k], compute_current(torus, scene, currents[k], 16, seeds[k], span, order, sharing))
          << "current " << k << (sharing ? " with shared rays" : "");
  }
  // With a plan the result does not depend on the visiting order either (the plan is made once,
  // the sweep reads the mesh's data through its copy in the order given).
  std::vector<std::uint32_t> reversed(order.rbegin(), order.rend());
  EXPECT_EQ(compute_currents(torus, scene, currents, 16, seeds, span, order, &plan),
            compute_currents(torus, scene, currents, 16, seeds, span, reversed, &plan));
  std::vector<std::uint32_t> repeated(order.begin(), order.end());
  repeated[1] = repeated[0];
  EXPECT_THROW(compute_currents(torus, scene, currents, 16, seeds, span, repeated, &plan), InvalidInput);
  EXPECT_THROW(compute_currents(torus, scene, currents, 16, std::span(seeds).first(4), span, order, &plan),
               InvalidInput);
  EXPECT_TRUE(compute_currents(torus, scene, {}, 16, {}, span, order, &plan).empty());
}

TEST(Current, RejectsAbsurdArguments) {
  const SurfaceMesh plane = shapes::plane(1.0, 2);
  EXPECT_THROW(current_field(plane, {}, {{0, 0, 0}, 1.0, 10.0}), InvalidInput);
  EXPECT_THROW(current_field(plane, {}, {{0, std::nan(""), 1}, 1.0, 10.0}), InvalidInput);
  EXPECT_THROW(current_field(plane, {}, {{0, 0, 1}, -1.0, 10.0}), InvalidInput);
  EXPECT_THROW(current_field(plane, {}, {{0, 0, 1}, 1.0, 90.0}), InvalidInput);
  EXPECT_THROW(current_field(plane, {}, {{0, 0, 1}, 1.0, -1.0}), InvalidInput);
  EXPECT_THROW(current_field(plane, {}, {{0, 0, 1}, 1.0, 10.0}, 0), InvalidInput);
}

}  // namespace
}  // namespace corrode
