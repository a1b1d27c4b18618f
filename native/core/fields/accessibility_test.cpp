#include "core/fields/accessibility.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <span>
#include <vector>

#include "core/mesh/shape_generators.h"
#include "core/util/errors.h"

namespace corrode {
namespace {

VertexRow accessibility(const SurfaceMesh& mesh, const std::vector<SurfaceMesh>& occluders,
                                 double max_radius, int rays = 32, std::uint64_t seed = 1) {
  const RayScene scene(mesh, occluders);
  Progress progress;
  return compute_accessibility(mesh, scene, max_radius, rays, seed,
                               Progress::Span(progress, 0, 1, "accessibility"));
}

TEST(Accessibility, OpenPlaneReachesTheCap) {
  const SurfaceMesh plane = shapes::plane(1.0, 16);
  const VertexRow a = accessibility(plane, {}, 0.3);
  for (std::size_t v = 0; v < plane.vertex_count(); ++v) EXPECT_EQ(a[v], 0.3f) << "vertex " << v;
}

TEST(Accessibility, FarFromTheOriginATiltedPlateStillReachesTheCap) {
  // 3 km out, vertices sit off their own triangles' planes by float rounding; near-horizon
  // rays must still not hit the plate itself.
  const double tilt = 0.5;
  std::vector<Vec3> positions = shapes::plane(10.0, 20).positions();
  for (Vec3& p : positions)
    p = Vec3{p.x, p.y * std::cos(tilt), p.y * std::sin(tilt)} + Vec3{3000, -2000, 1500};
  const SurfaceMesh plate(std::move(positions), shapes::plane(10.0, 20).triangles());
  const VertexRow a = accessibility(plate, {}, 2.0, 256);
  for (std::size_t v = 0; v < plate.vertex_count(); ++v) EXPECT_EQ(a[v], 2.0f) << "vertex " << v;
}

TEST(Accessibility, SphereSeenFromOutsideReachesTheCap) {
  const SurfaceMesh sphere = shapes::icosphere(1.0, 3);
  const VertexRow a = accessibility(sphere, {}, 0.5);
  for (std::size_t v = 0; v < sphere.vertex_count(); ++v) EXPECT_EQ(a[v], 0.5f) << "vertex " << v;
}

TEST(Accessibility, SlotFloorIsBoundedByHalfTheWidth) {
  // The largest sphere on the floor of a slot of width w touches both walls: radius w / 2.
  const double w = 0.1, depth = 0.2, length = 1.0, cap = 0.2;
  const SurfaceMesh block = shapes::slotted_block(w, depth, length, 0.0125);
  const VertexRow a = accessibility(block, {}, cap);
  int centre = 0, flange = 0;
  for (std::size_t v = 0; v < block.vertex_count(); ++v) {
    const Vec3& p = block.position(v);
    if (std::abs(p.y) > 0.3) continue;  // away from the open ends of the slot
    if (std::abs(p.x) < 1e-9 && std::abs(p.z) < 1e-9) {
      ++centre;
      EXPECT_GE(a[v], 0.5 * w * 0.999) << "centre vertex " << v;
      EXPECT_LE(a[v], 0.5 * w * 1.10) << "centre vertex " << v;
    }
    if (std::abs(p.x + 1.5 * w) < 0.3 * w && std::abs(p.z - depth) < 1e-9) {
      ++flange;
      EXPECT_EQ(a[v], static_cast<float>(cap)) << "flange vertex " << v;
    }
  }
  EXPECT_GT(centre, 10);
  EXPECT_GT(flange, 10);
}

TEST(Accessibility, SmoothConcaveRegionReadsItsRadiusWithoutSpeckle) {
  // The inner equator of a torus (R = 1, r = 0.3) faces the axis across the hole: the largest
  // tangent sphere there has radius R - r = 0.7. Every vertex of a faceted mesh is a slight
  // crease, which must not read as a sphere of radius ~0.
  const double R = 1.0, r = 0.3;
  const SurfaceMesh torus = shapes::torus(R, r, 48, 24);
  const VertexRow a = accessibility(torus, {}, 2.0, 64);
  std::size_t checked = 0;
  for (std::size_t v = 0; v < torus.vertex_count(); ++v) {
    const Vec3& p = torus.position(v);
    if (std::hypot(p.x, p.y) > R - r + 1e-6 || std::abs(p.z) > 1e-6) continue;
    EXPECT_GT(a[v], 0.85 * (R - r)) << "vertex " << v;
    EXPECT_LT(a[v], 1.1 * (R - r)) << "vertex " << v;
    ++checked;
  }
  EXPECT_EQ(checked, 48u);
}

TEST(Accessibility, InsideCornerOfABoxSeenFromWithinIsNearlyZero) {
  // The box flipped inside out is a room: its edges and corners are real concave creases.
  const SurfaceMesh box = shapes::box(1.0, 1.0, 1.0, 8);
  std::vector<Triangle> inward = box.triangles();
  for (Triangle& t : inward) std::swap(t[1], t[2]);
  const SurfaceMesh room(box.positions(), inward);
  const VertexRow a = accessibility(room, {}, 2.0, 64);
  const double cell = 1.0 / 8;
  std::size_t creases = 0, mid_wall = 0;
  for (std::size_t v = 0; v < room.vertex_count(); ++v) {
    const Vec3& p = room.position(v);
    int on_walls = 0;
    double off_wall = 0;  // largest |coordinate| among the axes the vertex is not walled on
    for (int k = 0; k < 3; ++k) {
      if (std::abs(std::abs(p[k]) - 0.5) < 1e-9) ++on_walls;
      else off_wall = std::max(off_wall, std::abs(p[k]));
    }
    if (on_walls >= 2) {  // on an edge or a corner of the room
      EXPECT_LT(a[v], 0.2 * cell) << "crease vertex " << v;
      ++creases;
    } else if (on_walls == 1 && off_wall < 0.25) {
      // Mid-wall: the sphere grows until it touches the nearest side wall, 0.5 - off_wall away.
      EXPECT_NEAR(a[v], 0.5 - off_wall, 0.1 * (0.5 - off_wall)) << "wall vertex " << v;
      ++mid_wall;
    }
  }
  EXPECT_EQ(creases, 12u * 7u + 8u);  // 7 interior vertices on each of 12 edges, 8 corners
  EXPECT_EQ(mid_wall, 6u * 9u);  // 3 x 3 vertices within 0.25 of each wall's centre
}

TEST(Accessibility, OccluderAboveAPlaneBoundsItToHalfTheGap) {
  // Under a parallel plane at height h the tangent sphere touches it: radius h / 2.
  const double h = 0.1;
  const SurfaceMesh plane = shapes::plane(1.0, 10);
  const VertexRow a =
      accessibility(plane, {shapes::translated(shapes::plane(6.0, 6), {0, 0, h})}, 1.0);
  for (std::size_t v = 0; v < plane.vertex_count(); ++v) {
    EXPECT_GE(a[v], 0.5 * h * 0.999) << "vertex " << v;
    EXPECT_LE(a[v], 0.5 * h * 1.10) << "vertex " << v;
  }
}

TEST(Accessibility, IsolatedVertexGetsZero) {
  SurfaceMesh mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 5, 5}}, {{0, 1, 2}});
  const VertexRow a = accessibility(mesh, {}, 0.5);
  EXPECT_EQ(a[0], 0.5f);
  EXPECT_EQ(a[3], 0.0f);
}

TEST(Accessibility, DeterministicAcrossRunsAndThreadCounts) {
  const SurfaceMesh torus = shapes::torus(1.0, 0.35, 64, 24);
  const std::vector<SurfaceMesh> occluders = {shapes::icosphere(0.5, 2)};
  VertexRow one, two;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = accessibility(torus, occluders, 0.6, 24, 42);
  }
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    two = accessibility(torus, occluders, 0.6, 24, 42);
  }
  const VertexRow again = accessibility(torus, occluders, 0.6, 24, 42);
  ASSERT_EQ(one.size(), two.size());
  EXPECT_EQ(one, two);
  EXPECT_EQ(one, again);
  // Inside the hole the field is bounded; outside it reaches the cap: the field is not trivial.
  EXPECT_LT(*std::min_element(one.begin(), one.end()), 0.6f);
  EXPECT_EQ(*std::max_element(one.begin(), one.end()), 0.6f);
  // A different seed rotates the strata differently.
  EXPECT_NE(one, accessibility(torus, occluders, 0.6, 24, 43));
}

TEST(Accessibility, DoesNotDependOnTheVisitingOrder) {
  const SurfaceMesh torus = shapes::torus(1.0, 0.35, 64, 24);
  const std::vector<SurfaceMesh> occluders = {shapes::icosphere(0.5, 2)};
  const RayScene scene(torus, occluders);
  Progress progress;
  const auto run = [&](std::span<const std::uint32_t> order) {
    return compute_accessibility(torus, scene, 0.6, 24, 42,
                                 Progress::Span(progress, 0, 1, "accessibility"), order);
  };
  std::vector<std::uint32_t> index_order(torus.vertex_count()), reversed;
  std::iota(index_order.begin(), index_order.end(), 0u);
  reversed.assign(index_order.rbegin(), index_order.rend());
  const VertexRow spatial = run({});
  EXPECT_EQ(spatial, run(index_order));
  EXPECT_EQ(spatial, run(reversed));
  EXPECT_EQ(spatial, accessibility(torus, occluders, 0.6, 24, 42));
  EXPECT_THROW(run(std::span<const std::uint32_t>(index_order).first(3)), InvalidInput);
}

TEST(Accessibility, RejectsAbsurdArguments) {
  const SurfaceMesh plane = shapes::plane(1.0, 2);
  EXPECT_THROW(accessibility(plane, {}, 0.5, 0), InvalidInput);
  EXPECT_THROW(accessibility(plane, {}, -1.0), InvalidInput);
  EXPECT_THROW(accessibility(plane, {}, std::nan("")), InvalidInput);
}

TEST(Accessibility, CancelsWhenProgressSaysStop) {
  const SurfaceMesh plane = shapes::plane(1.0, 8);
  const RayScene scene(plane, {});
  Progress progress([](double, std::string_view) { return false; });
  EXPECT_THROW(compute_accessibility(plane, scene, 0.5, 8, 0,
                                     Progress::Span(progress, 0, 1, "accessibility")),
               Cancelled);
}

}  // namespace
}  // namespace corrode
