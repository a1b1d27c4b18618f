#include "core/seawater/environment/surface_graph.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "core/mesh/shape_generators.h"
#include "core/seawater/environment/point_grid.h"
#include "core/util/errors.h"

namespace corrode {
namespace {

// Distance from each node to its nearest linked node (infinity when it has none).
std::vector<double> nearest_linked_distances(const SurfaceMesh& mesh, const SurfaceGraph& g) {
  const auto& p = g.positions();
  Vec3 lo = p[0], hi = p[0];
  for (const auto& q : p) {
    lo = {std::min(lo.x, q.x), std::min(lo.y, q.y), std::min(lo.z, q.z)};
    hi = {std::max(hi.x, q.x), std::max(hi.y, q.y), std::max(hi.z, q.z)};
  }
  PointGrid grid(lo, hi, g.spacing());
  for (std::size_t i = 0; i < p.size(); ++i) grid.insert(static_cast<std::uint32_t>(i), p[i]);
  std::vector<double> out(p.size(), INFINITY);
  for (std::size_t i = 0; i < p.size(); ++i)
    grid.for_each_near(p[i], 3 * g.spacing(), [&](std::uint32_t j) {
      if (j != i && g.linked(mesh, i, j)) out[i] = std::min(out[i], length(p[j] - p[i]));
    });
  return out;
}

// Fraction of nodes whose nearest linked neighbour lies in [0.7 h, 1.5 h].
double evenly_spaced_fraction(const SurfaceMesh& mesh, const SurfaceGraph& g) {
  const auto d = nearest_linked_distances(mesh, g);
  const double h = g.spacing();
  const auto even = std::count_if(d.begin(), d.end(), [h](double x) { return x >= 0.7 * h && x <= 1.5 * h; });
  return static_cast<double>(even) / static_cast<double>(d.size());
}

double mesh_area(const SurfaceMesh& m) {
  double a = 0;
  for (std::size_t t = 0; t < m.triangle_count(); ++t) a += m.triangle_area(t);
  return a;
}

SurfaceGraphSettings with_spacing(double h) {
  SurfaceGraphSettings s;
  s.spacing = h;
  return s;
}

TEST(SurfaceGraph, EvenSpacingOnAPlane) {
  const auto mesh = shapes::plane(2.0, 20);
  const SurfaceGraph g(mesh, with_spacing(0.02));
  const double density = static_cast<double>(g.node_count()) * 0.02 * 0.02 / mesh_area(mesh);
  std::printf("plane: %zu nodes, %.3f per h^2, mean degree %.2f, even %.4f\n", g.node_count(),
              density, g.mean_degree(), evenly_spaced_fraction(mesh, g));
  EXPECT_GT(density, 0.6);
  EXPECT_LT(density, 0.8);
  EXPECT_GT(evenly_spaced_fraction(mesh, g), 0.95);
  for (const auto d : nearest_linked_distances(mesh, g)) EXPECT_GE(d, 0.02 * (1 - 1e-12));
  const auto normals = g.normals(mesh);
  for (std::size_t i = 0; i < g.node_count(); ++i) {
    EXPECT_NEAR(g.positions()[i].z, 0.0, 1e-12);
    EXPECT_NEAR(normals[i].z, 1.0, 1e-12);
    EXPECT_FALSE(g.neighbours(i).empty());
  }
}

TEST(SurfaceGraph, EvenSpacingOnATorus) {
  const auto mesh = shapes::torus(1.0, 0.3, 192, 64);
  const SurfaceGraph g(mesh, with_spacing(0.03));
  std::printf("torus: %zu nodes, mean degree %.2f, even %.4f\n", g.node_count(), g.mean_degree(),
              evenly_spaced_fraction(mesh, g));
  EXPECT_GT(evenly_spaced_fraction(mesh, g), 0.95);
  const double density = static_cast<double>(g.node_count()) * 0.03 * 0.03 / mesh_area(mesh);
  EXPECT_GT(density, 0.6);
  EXPECT_LT(density, 0.8);
}

TEST(SurfaceGraph, IndependentOfTheTessellation) {
  const auto coarse = shapes::torus(1.0, 0.3, 48, 16);
  const auto fine = shapes::torus(1.0, 0.3, 192, 64);
  const SurfaceGraph a(coarse, with_spacing(0.03));
  const SurfaceGraph b(fine, with_spacing(0.03));
  const double count_ratio = static_cast<double>(a.node_count()) / static_cast<double>(b.node_count());
  const double degree_ratio = a.mean_degree() / b.mean_degree();
  std::printf("torus 48x16: %zu nodes, degree %.3f; 192x64: %zu nodes, degree %.3f\n",
              a.node_count(), a.mean_degree(), b.node_count(), b.mean_degree());
  EXPECT_NEAR(count_ratio, 1.0, 0.05);
  EXPECT_NEAR(degree_ratio, 1.0, 0.10);
}

TEST(SurfaceGraph, NodesKnowTheirTriangle) {
  const auto mesh = shapes::torus(1.0, 0.3, 48, 16);
  const SurfaceGraph g(mesh, with_spacing(0.05));
  const auto normals = g.normals(mesh);
  for (std::size_t i = 0; i < g.node_count(); ++i) {
    const auto& tri = mesh.triangle(g.triangles()[i]);
    const auto b = g.barycentric(i);
    EXPECT_GE(std::min({b[0], b[1], b[2]}), -1e-12);
    EXPECT_NEAR(b[0] + b[1] + b[2], 1.0, 1e-12);
    const Vec3 p = mesh.position(tri[0]) * b[0] + mesh.position(tri[1]) * b[1] + mesh.position(tri[2]) * b[2];
    EXPECT_LT(length(p - g.positions()[i]), 1e-12);
    EXPECT_NEAR(dot(normals[i], mesh.triangle_normal(g.triangles()[i])), 1.0, 1e-12);
  }
}

TEST(SurfaceGraph, EdgesAreSymmetricAndShort) {
  const auto mesh = shapes::box(1.0, 0.6, 0.4, 6);
  const SurfaceGraph g(mesh, with_spacing(0.04));
  const auto normals = g.normals(mesh);
  std::size_t across_faces = 0;
  for (std::size_t i = 0; i < g.node_count(); ++i)
    for (const auto j : g.neighbours(i)) {
      const auto back = g.neighbours(j);
      EXPECT_TRUE(std::binary_search(back.begin(), back.end(), static_cast<std::uint32_t>(i)));
      EXPECT_LT(length(g.positions()[j] - g.positions()[i]), 2.5 * g.spacing() + 1e-12);
      if (dot(normals[i], normals[j]) < 0.5) ++across_faces;
    }
  EXPECT_GT(across_faces, 0u);  // the box's right-angled edges are crossed
}

TEST(SurfaceGraph, NoEdgeThroughAThinPlate) {
  // Two parallel planes 0.2 h apart: top facing +Z, bottom (reversed winding) facing -Z.
  const double h = 0.02;
  const auto top = shapes::plane(0.5, 8);
  std::vector<Vec3> positions;
  std::vector<Triangle> triangles;
  for (const auto& p : top.positions()) positions.push_back(p + Vec3(0, 0, 0.2 * h));
  for (const auto& t : top.triangles()) triangles.push_back(t);
  const auto base = static_cast<std::uint32_t>(positions.size());
  for (const auto& p : top.positions()) positions.push_back(p);
  for (const auto& t : top.triangles()) triangles.push_back({t[0] + base, t[2] + base, t[1] + base});
  const SurfaceMesh plate(std::move(positions), std::move(triangles));
  const SurfaceGraph g(plate, with_spacing(h));
  const auto normals = g.normals(plate);
  std::size_t upper = 0;
  for (std::size_t i = 0; i < g.node_count(); ++i) {
    const bool up = g.positions()[i].z > 0.1 * h;
    upper += up;
    EXPECT_NEAR(normals[i].z, up ? 1.0 : -1.0, 1e-12);
    for (const auto j : g.neighbours(i)) EXPECT_EQ(g.positions()[j].z > 0.1 * h, up);
  }
  // Both faces are sampled fully and alike.
  const double lower = static_cast<double>(g.node_count() - upper);
  EXPECT_NEAR(static_cast<double>(upper) / lower, 1.0, 0.05);
}

TEST(SurfaceGraph, DeterministicForAnyThreadCount) {
  const auto mesh = shapes::torus(1.0, 0.3, 96, 32);
  SurfaceGraphSettings s = with_spacing(0.04);
  s.seed = 11;
  const SurfaceGraph a(mesh, s);
  std::vector<Vec3> single_positions;
  std::vector<std::uint32_t> single_index;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    const SurfaceGraph b(mesh, s);
    single_positions = b.positions();
    single_index = b.neighbour_index();
  }
  ASSERT_EQ(a.positions().size(), single_positions.size());
  for (std::size_t i = 0; i < single_positions.size(); ++i) {
    EXPECT_EQ(a.positions()[i].x, single_positions[i].x);
    EXPECT_EQ(a.positions()[i].y, single_positions[i].y);
    EXPECT_EQ(a.positions()[i].z, single_positions[i].z);
  }
  EXPECT_EQ(a.neighbour_index(), single_index);
  s.seed = 12;
  const SurfaceGraph c(mesh, s);
  EXPECT_FALSE(c.node_count() == a.node_count() && c.positions()[0].x == a.positions()[0].x);
}

TEST(SurfaceGraph, DefaultSpacingFollowsTheObjectsSize) {
  const auto mesh = shapes::torus(1.0, 0.3, 48, 16);
  const SurfaceGraph g(mesh);
  EXPECT_DOUBLE_EQ(g.spacing(), mesh.bounding_diagonal() / 200.0);
}

TEST(SurfaceGraph, VertexFieldsInterpolateAtNodes) {
  const auto mesh = shapes::plane(1.0, 10);
  const SurfaceGraph g(mesh, with_spacing(0.05));
  std::vector<float> field(mesh.vertex_count());
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
    field[v] = static_cast<float>(2 * mesh.position(v).x - mesh.position(v).y + 0.5);
  const auto at_nodes = g.vertices_to_nodes(mesh, field);
  for (std::size_t i = 0; i < g.node_count(); ++i)  // linear fields are reproduced exactly
    EXPECT_NEAR(at_nodes[i], 2 * g.positions()[i].x - g.positions()[i].y + 0.5, 1e-5);
  EXPECT_THROW(g.vertices_to_nodes(mesh, std::vector<float>(3, 0.f)), InvalidInput);
}

TEST(SurfaceGraph, RefusesBadSettings) {
  const auto mesh = shapes::plane(1.0, 4);
  SurfaceGraphSettings s;
  s.edge_radius = 0.5;
  EXPECT_THROW(SurfaceGraph(mesh, s), InvalidInput);
  s = {};
  s.spacing = -1;
  EXPECT_THROW(SurfaceGraph(mesh, s), InvalidInput);
  s = {};
  s.spacing = 1e-7;  // would need ~10^15 candidates
  EXPECT_THROW(SurfaceGraph(mesh, s), InvalidInput);
}

// A million triangles, far more than nodes, at the default spacing: sampled as evenly and as
// densely as a coarse mesh of the same torus. (Its speed is a benchmark's business:
// corrode_bench's "seawater" stages.)
TEST(SurfaceGraph, MillionTrianglesSampleLikeACoarseMesh) {
  const auto fine = shapes::torus(1.0, 0.3, 1000, 500);
  ASSERT_EQ(fine.triangle_count(), 1000000u);
  const auto coarse = shapes::torus(1.0, 0.3, 96, 32);
  const SurfaceGraph g(fine), reference(coarse);
  std::printf("1M-triangle torus: %zu nodes, h = %.4f m, mean degree %.2f; 6k: %zu nodes\n", g.node_count(),
              g.spacing(), g.mean_degree(), reference.node_count());
  EXPECT_DOUBLE_EQ(g.spacing(), fine.bounding_diagonal() / 200.0);
  EXPECT_GT(evenly_spaced_fraction(fine, g), 0.95);
  const double density = static_cast<double>(g.node_count()) * g.spacing() * g.spacing() / mesh_area(fine);
  EXPECT_GT(density, 0.6);
  EXPECT_LT(density, 0.8);
  EXPECT_NEAR(static_cast<double>(g.node_count()) / static_cast<double>(reference.node_count()), 1.0, 0.05);
  EXPECT_NEAR(g.mean_degree() / reference.mean_degree(), 1.0, 0.10);
}

}  // namespace
}  // namespace corrode
