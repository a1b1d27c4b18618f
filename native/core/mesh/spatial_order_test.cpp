#include "core/mesh/spatial_order.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <span>
#include <vector>

#include "core/mesh/shape_generators.h"
#include "core/util/errors.h"

namespace corrode {
namespace {

bool is_permutation_of_vertices(std::span<const std::uint32_t> order, std::size_t n) {
  std::vector<std::uint32_t> sorted(order.begin(), order.end());
  std::sort(sorted.begin(), sorted.end());
  std::vector<std::uint32_t> all(n);
  std::iota(all.begin(), all.end(), 0u);
  return sorted == all;
}

// Mean distance between vertices visited one after the other.
double mean_step(const SurfaceMesh& mesh, std::span<const std::uint32_t> order) {
  double sum = 0;
  for (std::size_t i = 1; i < order.size(); ++i)
    sum += length(mesh.position(order[i]) - mesh.position(order[i - 1]));
  return sum / static_cast<double>(order.size() - 1);
}

// The torus with its vertices renumbered at random, as imported meshes often come.
SurfaceMesh shuffled_torus() {
  return shapes::with_shuffled_vertices(shapes::torus(1.0, 0.35, 120, 60));
}

TEST(SpatialOrder, IsAPermutationThatWalksInSmallSteps) {
  const SurfaceMesh mesh = shuffled_torus();
  const LargeVector<std::uint32_t> order = spatial_order(mesh);
  ASSERT_TRUE(is_permutation_of_vertices(order, mesh.vertex_count()));
  std::vector<std::uint32_t> index_order(mesh.vertex_count());
  std::iota(index_order.begin(), index_order.end(), 0u);
  // In index order consecutive vertices are anywhere on the torus (about 1.4 m apart on
  // average); in cell order they are mostly within one cell (16^3 cells for its 7,200 vertices).
  const double shuffled_step = mean_step(mesh, index_order);
  const double curve_step = mean_step(mesh, order);
  EXPECT_GT(shuffled_step, 1.0);
  EXPECT_LT(curve_step, 0.1 * shuffled_step);
}

TEST(SpatialOrder, KeepsAnOrderedMeshInIndexOrderWithinACell) {
  // A 64 x 64 grid plane: 2 x 2 of its vertices share a cell, visited in index order.
  const SurfaceMesh plane = shapes::plane(1.0, 63);
  const LargeVector<std::uint32_t> order = spatial_order(plane);
  std::size_t ascending = 0;
  for (std::size_t i = 1; i < order.size(); ++i) ascending += order[i] > order[i - 1];
  EXPECT_GT(ascending, order.size() * 7 / 10);
}

TEST(SpatialOrder, FollowsTheMortonCurveAndKeepsIndexOrderInACell) {
  // Four points at the corners of the unit square (z flat) and a duplicate of the first.
  const std::vector<Vec3> positions = {{1, 1, 0}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  const SurfaceMesh mesh(positions, {{1, 2, 0}, {1, 0, 3}, {2, 4, 0}});
  // Z order: (0,0), (1,0), (0,1), (1,1) by x in bit 0 and y in bit 1; the duplicates by index.
  const LargeVector<std::uint32_t> order = spatial_order(mesh);
  EXPECT_EQ(std::vector<std::uint32_t>(order.begin(), order.end()), (std::vector<std::uint32_t>{1, 2, 3, 0, 4}));
}

TEST(SpatialOrder, DependsOnlyOnThePositions) {
  const SurfaceMesh mesh = shuffled_torus();
  EXPECT_EQ(spatial_order(mesh), spatial_order(mesh));
}

TEST(SpatialOrder, VisitOrderTakesAGivenOrderOrMakesOne) {
  const SurfaceMesh mesh = shapes::plane(1.0, 4);
  LargeVector<std::uint32_t> storage;
  const auto made = visit_order(mesh, {}, storage);
  EXPECT_TRUE(is_permutation_of_vertices(std::vector<std::uint32_t>(made.begin(), made.end()),
                                         mesh.vertex_count()));
  std::vector<std::uint32_t> reversed(mesh.vertex_count());
  std::iota(reversed.rbegin(), reversed.rend(), 0u);
  LargeVector<std::uint32_t> unused;
  const auto given = visit_order(mesh, reversed, unused);
  EXPECT_EQ(given.data(), reversed.data());
  EXPECT_TRUE(unused.empty());
  const std::vector<std::uint32_t> short_order = {0, 1, 2};
  EXPECT_THROW(visit_order(mesh, short_order, unused), InvalidInput);
  reversed[0] = static_cast<std::uint32_t>(mesh.vertex_count());
  EXPECT_THROW(visit_order(mesh, reversed, unused), InvalidInput);
}

}  // namespace
}  // namespace corrode
