#include "core/mesh/mesh_arrays.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/mesh/shape_generators.h"

namespace corrode {
namespace {

std::string refusal(const std::vector<float>& xyz, const std::vector<std::int64_t>& indices) {
  try {
    mesh_from_flat_arrays(std::span<const float>(xyz), std::span<const std::int64_t>(indices));
  } catch (const IndexOutOfRange& e) {
    return std::string("range: ") + e.what();
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "accepted";
}

TEST(MeshArrays, BuildsTheSameMeshAsTheConstructor) {
  const SurfaceMesh torus = shapes::torus(1.0, 0.35, 40, 20);
  std::vector<double> xyz;
  std::vector<std::int32_t> indices;
  for (const Vec3& p : torus.positions()) xyz.insert(xyz.end(), {p.x, p.y, p.z});
  for (const Triangle& t : torus.triangles())
    for (std::uint32_t i : t) indices.push_back(static_cast<std::int32_t>(i));
  const SurfaceMesh flat =
      mesh_from_flat_arrays(std::span<const double>(xyz), std::span<const std::int32_t>(indices));
  ASSERT_EQ(flat.vertex_count(), torus.vertex_count());
  EXPECT_EQ(flat.triangles(), torus.triangles());
  EXPECT_EQ(flat.mean_edge_length(), torus.mean_edge_length());
  EXPECT_EQ(flat.bounds_min().x, torus.bounds_min().x);
  EXPECT_EQ(flat.bounds_max().z, torus.bounds_max().z);
  for (std::size_t v = 0; v < torus.vertex_count(); ++v) {
    EXPECT_EQ(flat.position(v).y, torus.position(v).y);
    EXPECT_EQ(flat.vertex_normal(v).x, torus.vertex_normal(v).x);
    ASSERT_EQ(flat.vertex_neighbours(v).size(), torus.vertex_neighbours(v).size());
  }
  // Copies share the derived arrays and stay valid after the original is gone.
  const SurfaceMesh copy = [&] { const SurfaceMesh local = flat; return local; }();
  EXPECT_EQ(copy.vertex_normal(7).z, torus.vertex_normal(7).z);
}

TEST(MeshArrays, RefusesInTheConstructorsOrder) {
  const std::vector<float> square = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(refusal(square, {0, 1, 2, 0, 2, 3}), "accepted");
  EXPECT_EQ(refusal(square, {0, 1, 2, 0, -1, 3}), "range: triangle 1 has index -1 out of range");
  EXPECT_EQ(refusal(square, {0, 1, 2, 0, 2, std::int64_t{1} << 40}),
            "range: triangle 1 has index 1099511627776 out of range");
  // An index out of range comes first, then the constructor's own checks in their order.
  std::vector<float> bad = square;
  bad[7] = nan;
  EXPECT_EQ(refusal(bad, {0, 1, 2, 0, 2, -3}), "range: triangle 1 has index -3 out of range");
  EXPECT_EQ(refusal({}, {0, 1, 2}), "mesh has no vertices");
  EXPECT_EQ(refusal(square, {}), "mesh has no triangles");
  EXPECT_EQ(refusal(bad, {0, 1, 9}), "vertex 2 has a non-finite coordinate");
  bad[7] = 1e20f;
  EXPECT_EQ(refusal(bad, {0, 1, 2}), "vertex 2 has a coordinate beyond 1e+15 m");
  EXPECT_EQ(refusal(square, {0, 1, 2, 0, 2, 3, 4, 0, 1}),
            "triangle 2 refers to vertex 4 but the mesh has 4 vertices");
}

TEST(MeshArrays, ConvertsPointsAndIndicesAlone) {
  const std::vector<float> xyz = {0.5f, -1, 2, 3, 4, 5};
  const std::vector<Vec3> points = positions_from_flat(std::span<const float>(xyz));
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[1].z, 5.0);
  const std::vector<std::int32_t> indices = {0, 1, 2};
  EXPECT_EQ(triangles_from_flat(std::span<const std::int32_t>(indices)).at(0)[2], 2u);
  const std::vector<std::int32_t> negative = {0, -1, 2};
  EXPECT_THROW(triangles_from_flat(std::span<const std::int32_t>(negative)), IndexOutOfRange);
}

}  // namespace
}  // namespace corrode
