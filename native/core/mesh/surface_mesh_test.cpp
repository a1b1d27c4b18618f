#include "core/mesh/surface_mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "core/math/angle_from_cosine.h"
#include "core/mesh/shape_generators.h"
#include "core/util/errors.h"

namespace corrode {
namespace {

// Two triangles forming the unit square in z = 0, plus a third hanging off one edge.
SurfaceMesh square() {
  return SurfaceMesh({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {{{0, 1, 2}}, {{0, 2, 3}}});
}

TEST(SurfaceMesh, RefusesEmptyNonFiniteAndOutOfRangeInput) {
  EXPECT_THROW(SurfaceMesh({}, {{{0, 1, 2}}}), InvalidInput);
  EXPECT_THROW(SurfaceMesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {}), InvalidInput);
  EXPECT_THROW(SurfaceMesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{{0, 1, 3}}}), InvalidInput);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  try {
    SurfaceMesh({{0, 0, 0}, {1, nan, 0}, {0, 1, 0}}, {{{0, 1, 2}}});
    FAIL() << "NaN accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 1"), std::string::npos) << e.what();
  }
}

TEST(SurfaceMesh, RefusesCoordinatesBeyondTheFloatRangeOfRayQueries) {
  // float64 input beyond float32's range used to pass, then fail later with messages about
  // accessibility radii or UV layouts (tests/python/test_bad_input.py).
  const double big = 1e300;
  try {
    SurfaceMesh({{0, 0, 0}, {big, 0, 0}, {0, big, 0}}, {{{0, 1, 2}}});
    FAIL() << "1e300 accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 1 has a coordinate beyond"), std::string::npos) << e.what();
  }
  // 1e20 passed too, then tripped an assertion in Embree (rays from beyond 1.8e18 m; found by
  // fuzzing, tests/fuzz/fuzz_fields.cpp).
  EXPECT_THROW(SurfaceMesh({{0, 0, 0}, {1, 0, 0}, {0, 1, -1e20}}, {{{0, 1, 2}}}), InvalidInput);
  const SurfaceMesh large({{0, 0, 0}, {1e15, 0, 0}, {0, 1e15, 0}}, {{{0, 1, 2}}});
  EXPECT_TRUE(std::isfinite(large.triangle_area(0)));
  EXPECT_FALSE(large.is_degenerate(0));
}

TEST(SurfaceMesh, ConnectivityNormalsAndBoundary) {
  const SurfaceMesh mesh = square();
  EXPECT_EQ(mesh.vertex_count(), 4u);
  EXPECT_EQ(mesh.vertex_triangles(0).size(), 2u);
  EXPECT_EQ(mesh.vertex_triangles(1).size(), 1u);
  const auto n0 = mesh.vertex_neighbours(0);
  ASSERT_EQ(n0.size(), 3u);
  EXPECT_EQ(n0[0], 1u);
  EXPECT_EQ(n0[1], 2u);
  EXPECT_EQ(n0[2], 3u);
  for (std::size_t v = 0; v < 4; ++v) {
    EXPECT_TRUE(mesh.is_boundary_vertex(v));
    EXPECT_NEAR(mesh.vertex_normal(v).z, 1.0, 1e-12);
  }
  EXPECT_NEAR(mesh.triangle_area(0) + mesh.triangle_area(1), 1.0, 1e-12);
  EXPECT_NEAR(mesh.bounding_diagonal(), std::sqrt(2.0), 1e-12);
}

// The angle-weighted normal one corner at a time, in the row's order, as a reference.
Vec3 reference_normal(const SurfaceMesh& mesh, std::size_t v) {
  Vec3 sum{};
  for (std::uint32_t t : mesh.vertex_triangles(v)) {
    const Triangle& tri = mesh.triangle(t);
    const int corner = tri[0] == v ? 0 : (tri[1] == v ? 1 : 2);
    const Vec3& p = mesh.position(v);
    const Vec3 a = mesh.position(tri[(corner + 1) % 3]) - p;
    const Vec3 b = mesh.position(tri[(corner + 2) % 3]) - p;
    sum += mesh.triangle_normal(t) *
           angle_from_cosine(dot(a, b) / (std::sqrt(length_squared(a)) * std::sqrt(length_squared(b))));
  }
  return normalized(sum);
}

// The corners' angles are computed a few at a time: the normals keep the bits of one corner at a
// time, on a torus and at the hub of a fan of 41 triangles (more than one batch of corners).
TEST(SurfaceMesh, NormalsHaveTheBitsOfOneCornerAtATime) {
  std::vector<Vec3> positions = {{0, 0, 0.3}};
  std::vector<Triangle> triangles;
  constexpr std::uint32_t kSpokes = 41;
  for (std::uint32_t k = 0; k < kSpokes; ++k) {
    const double angle = 2 * std::numbers::pi * k / kSpokes;
    positions.push_back({std::cos(angle), std::sin(angle), 0.05 * (k % 3)});
    triangles.push_back({0, 1 + k, 1 + (k + 1) % kSpokes});
  }
  const SurfaceMesh fan(std::move(positions), std::move(triangles));
  ASSERT_EQ(fan.vertex_triangles(0).size(), kSpokes);
  const SurfaceMesh torus = shapes::torus(1.0, 0.3, 48, 16);
  for (const SurfaceMesh* mesh : {&fan, &torus}) {
    for (std::size_t v = 0; v < mesh->vertex_count(); ++v) {
      const Vec3 want = reference_normal(*mesh, v), got = mesh->vertex_normal(v);
      ASSERT_EQ(std::memcmp(&want, &got, sizeof want), 0) << v;
    }
  }
}

TEST(SurfaceMesh, InteriorVertexOfAFanIsNotOnTheBoundary) {
  // A hexagonal fan around vertex 0.
  std::vector<Vec3> p{{0, 0, 0}};
  std::vector<Triangle> t;
  for (int i = 0; i < 6; ++i) p.push_back({std::cos(i * M_PI / 3), std::sin(i * M_PI / 3), 0});
  for (std::uint32_t i = 0; i < 6; ++i) t.push_back({0, 1 + i, 1 + (i + 1) % 6});
  const SurfaceMesh mesh(p, t);
  EXPECT_FALSE(mesh.is_boundary_vertex(0));
  EXPECT_TRUE(mesh.is_boundary_vertex(1));
  EXPECT_EQ(mesh.vertex_neighbours(0).size(), 6u);
}

TEST(SurfaceMesh, DegenerateTrianglesAreFlaggedAndLeftOutOfConnectivity) {
  const SurfaceMesh mesh({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}},
                         {{{0, 1, 3}}, {{0, 1, 2}}, {{1, 1, 3}}});
  EXPECT_FALSE(mesh.is_degenerate(0));
  EXPECT_TRUE(mesh.is_degenerate(1));  // collinear
  EXPECT_TRUE(mesh.is_degenerate(2));  // repeated vertex
  EXPECT_EQ(mesh.vertex_triangles(2).size(), 0u);
  EXPECT_EQ(mesh.vertex_normal(2).z, 0.0);  // isolated by degeneracy: zero normal
  EXPECT_EQ(mesh.triangle_area(1), 0.0);
}

TEST(SurfaceMesh, TinyButWellShapedTrianglesSurvive) {
  const double s = 1e-9;
  const SurfaceMesh mesh({{0, 0, 0}, {s, 0, 0}, {0, s, 0}}, {{{0, 1, 2}}});
  EXPECT_FALSE(mesh.is_degenerate(0));
  EXPECT_NEAR(mesh.vertex_normal(0).z, 1.0, 1e-9);
}

TEST(SurfaceMesh, TrianglesFarBelowAMetreKeepUnitNormalsAndTheirArea) {
  // The cross product of edges of 1e-81 m is 1e-162: its square is subnormal.
  for (const double s : {1e-81, 1e-120, 1e-150}) {
    const SurfaceMesh mesh({{0, 0, 0}, {s, 0, 0}, {0, s, 0}, {0, 0, s}}, {{{0, 1, 2}}, {{0, 3, 1}}});
    for (std::size_t t = 0; t < 2; ++t) {
      ASSERT_FALSE(mesh.is_degenerate(t)) << s;
      EXPECT_NEAR(length(mesh.triangle_normal(t)), 1.0, 1e-12) << s;
      EXPECT_NEAR(mesh.triangle_area(t) / (0.5 * s * s), 1.0, 1e-12) << s;
    }
    EXPECT_NEAR(mesh.triangle_normal(0).z, 1.0, 1e-12);
    EXPECT_NEAR(mesh.triangle_normal(1).y, 1.0, 1e-12);
  }
}

}  // namespace
}  // namespace corrode
