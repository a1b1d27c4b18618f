#include "core/rays/ray_scene.h"

#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <numbers>
#include <vector>

#include "core/mesh/shape_generators.h"
#include "core/util/random.h"

namespace corrode {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

Vec3 random_unit(Random& random) {
  const double z = 2 * random.uniform() - 1, phi = 2 * std::numbers::pi * random.uniform();
  const double s = std::sqrt(1 - z * z);
  return {s * std::cos(phi), s * std::sin(phi), z};
}

TEST(RayScene, HitsPlaneAtItsDistance) {
  const SurfaceMesh plane = shapes::plane(2.0, 4);
  const RayScene scene(plane, {});
  const RayHit hit = scene.intersect({0.1, 0.2, 1.5}, {0, 0, -1}, 0, kInf);
  ASSERT_TRUE(hit.hit());
  EXPECT_NEAR(hit.distance, 1.5f, 1e-6f);
  EXPECT_EQ(hit.geometry, 0u);
  ASSERT_LT(hit.triangle, plane.triangle_count());
  EXPECT_TRUE(scene.occluded({0.1, 0.2, 1.5}, {0, 0, -1}, 0, kInf));
}

TEST(RayScene, MissesReportInfinityAndNotOccluded) {
  const RayScene scene(shapes::plane(2.0, 4), {});
  const RayHit up = scene.intersect({0, 0, 1}, {0, 0, 1}, 0, kInf);
  EXPECT_FALSE(up.hit());
  EXPECT_EQ(up.distance, kInf);
  EXPECT_FALSE(scene.occluded({0, 0, 1}, {0, 0, 1}, 0, kInf));
  // Outside the plane's extent.
  EXPECT_FALSE(scene.occluded({5, 0, 1}, {0, 0, -1}, 0, kInf));
}

TEST(RayScene, SegmentBoundsAreRespected) {
  const RayScene scene(shapes::plane(2.0, 4), {});
  EXPECT_FALSE(scene.occluded({0, 0, 1}, {0, 0, -1}, 0, 0.9f));
  EXPECT_TRUE(scene.occluded({0, 0, 1}, {0, 0, -1}, 0, 1.1f));
  EXPECT_FALSE(scene.occluded({0, 0, 1}, {0, 0, -1}, 1.1f, 2.0f));
  EXPECT_FALSE(scene.intersect({0, 0, 1}, {0, 0, -1}, 0, 0.9f).hit());
  // An empty segment is never occluded.
  EXPECT_FALSE(scene.occluded({0, 0, 1}, {0, 0, -1}, 1.0f, 0.5f));
}

TEST(RayScene, OccludersAreNumberedAfterTheObject) {
  const SurfaceMesh object = shapes::plane(2.0, 2);
  const std::vector<SurfaceMesh> occluders = {shapes::translated(shapes::plane(2.0, 2), {0, 0, 2}),
                                              shapes::translated(shapes::plane(2.0, 2), {0, 0, -3})};
  const RayScene scene(object, occluders);
  const RayHit above = scene.intersect({0.3, 0.3, 1}, {0, 0, 1}, 0, kInf);
  ASSERT_TRUE(above.hit());
  EXPECT_EQ(above.geometry, 1u);
  EXPECT_NEAR(above.distance, 1.0f, 1e-6f);
  const RayHit below = scene.intersect({0.3, 0.3, -1}, {0, 0, -1}, 0, kInf);
  ASSERT_TRUE(below.hit());
  EXPECT_EQ(below.geometry, 2u);
  EXPECT_NEAR(below.distance, 2.0f, 1e-6f);
  const RayHit object_hit = scene.intersect({0.3, 0.3, 1}, {0, 0, -1}, 0, kInf);
  ASSERT_TRUE(object_hit.hit());
  EXPECT_EQ(object_hit.geometry, 0u);
}

TEST(RayScene, ClosedBoxIsWatertightAtEdgesAndCorners) {
  // Rays from the centre aimed exactly at every vertex (shared edges and corners) must hit:
  // the robust traversal lets none slip between triangles.
  const SurfaceMesh box = shapes::box(1.0, 1.0, 1.0, 6);
  const RayScene scene(box, {});
  for (std::size_t v = 0; v < box.vertex_count(); ++v) {
    const Vec3 d = normalized(box.position(v));
    const RayHit hit = scene.intersect({0, 0, 0}, d, 0, kInf);
    ASSERT_TRUE(hit.hit()) << "vertex " << v;
    EXPECT_NEAR(hit.distance, length(box.position(v)), 1e-5);
    EXPECT_TRUE(scene.occluded({0, 0, 0}, d, 0, kInf)) << "vertex " << v;
  }
}

TEST(RayScene, BatchedQueriesMatchSingleQueries) {
  const SurfaceMesh torus = shapes::torus(1.0, 0.3, 40, 16);
  const RayScene scene(torus, {shapes::icosphere(0.4, 2)});
  // Counts that leave partial packets of every width.
  for (const std::size_t count : std::vector<std::size_t>{1, 3, 17, 1001}) {
    Random random(7, 1, count);
    std::vector<Vec3> origins(count), directions(count);
    std::vector<float> tfar(count);
    for (std::size_t i = 0; i < count; ++i) {
      origins[i] = {4 * random.uniform() - 2, 4 * random.uniform() - 2, 2 * random.uniform() - 1};
      directions[i] = random_unit(random);
      tfar[i] = i % 5 == 0 ? kInf : static_cast<float>(3 * random.uniform());
    }
    tfar[0] = -1.0f;  // an empty segment among valid ones
    const std::unique_ptr<bool[]> occluded(new bool[count]);
    std::vector<float> distance(count);
    scene.occluded(count, origins.data(), directions.data(), 0.0f, tfar.data(),
                   occluded.get());
    scene.intersect(count, origins.data(), directions.data(), 0.0f, tfar.data(), distance.data());
    for (std::size_t i = 0; i < count; ++i) {
      const bool single_occluded = scene.occluded(origins[i], directions[i], 0.0f, tfar[i]);
      const RayHit single_hit = scene.intersect(origins[i], directions[i], 0.0f, tfar[i]);
      EXPECT_EQ(occluded[i], single_occluded) << "ray " << i << " of " << count;
      EXPECT_EQ(single_hit.hit(), std::isfinite(distance[i])) << "ray " << i << " of " << count;
      EXPECT_EQ(single_occluded, single_hit.hit()) << "ray " << i << " of " << count;
      if (single_hit.hit()) {
        EXPECT_NEAR(distance[i], single_hit.distance, 1e-5f);
      }
    }
    EXPECT_FALSE(occluded[0]);
    EXPECT_FALSE(std::isfinite(distance[0]));
  }
}

TEST(RayScene, QueriesFromManyThreadsAgreeWithSerial) {
  const SurfaceMesh sphere = shapes::icosphere(1.0, 3);
  const RayScene scene(sphere, {});
  const std::size_t count = 20000;
  std::vector<Vec3> origins(count), directions(count);
  Random random(11, 2);
  for (std::size_t i = 0; i < count; ++i) {
    origins[i] = random_unit(random) * (3 * random.uniform());
    directions[i] = random_unit(random);
  }
  std::vector<float> serial(count), parallel(count);
  for (std::size_t i = 0; i < count; ++i)
    serial[i] = scene.intersect(origins[i], directions[i], 0, kInf).distance;
  tbb::parallel_for(std::size_t{0}, count, std::size_t{64}, [&](std::size_t start) {
    const std::size_t n = std::min<std::size_t>(64, count - start);
    const std::vector<float> tfar(n, kInf);
    scene.intersect(n, origins.data() + start, directions.data() + start, 0, tfar.data(),
                    parallel.data() + start);
  });
  for (std::size_t i = 0; i < count; ++i) EXPECT_EQ(serial[i], parallel[i]) << "ray " << i;
}

// The closest point by brute force over every triangle of the meshes, in double, for checks.
double brute_closest(const std::vector<const SurfaceMesh*>& meshes, const Vec3& p, unsigned& geometry) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t g = 0; g < meshes.size(); ++g) {
    const SurfaceMesh& m = *meshes[g];
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
      // The projection on the plane when it falls inside, else the nearest point of an edge.
      const Triangle& tri = m.triangle(t);
      const Vec3 a = m.position(tri[0]), b = m.position(tri[1]), c = m.position(tri[2]);
      const Vec3 n = cross(b - a, c - a);
      double d = std::numeric_limits<double>::infinity();
      if (length_squared(n) > 0) {
        const Vec3 nn = normalized(n);
        const Vec3 q = p - nn * dot(p - a, nn);
        const bool inside = dot(cross(b - a, q - a), n) >= 0 && dot(cross(c - b, q - b), n) >= 0 &&
                            dot(cross(a - c, q - c), n) >= 0;
        if (inside) d = std::abs(dot(p - a, nn));
      }
      const Vec3 corners[3] = {a, b, c};
      for (int k = 0; k < 3; ++k) {
        const Vec3 u = corners[k], v = corners[(k + 1) % 3];
        const double l2 = length_squared(v - u);
        const double s = l2 > 0 ? std::clamp(dot(p - u, v - u) / l2, 0.0, 1.0) : 0.0;
        d = std::min(d, length(p - (u + (v - u) * s)));
      }
      if (d < best) {
        best = d;
        geometry = static_cast<unsigned>(g);
      }
    }
  }
  return best;
}

TEST(RayScene, ClosestDistanceToPlaneAboveAndBeyondItsEdge) {
  const RayScene scene(shapes::plane(2.0, 4), {});
  unsigned geometry = 99, triangle = 99;
  EXPECT_NEAR(scene.closest_distance({0.3, -0.2, 0.5}, kInf, &geometry, &triangle), 0.5f, 1e-6f);
  EXPECT_EQ(geometry, 0u);
  EXPECT_LT(triangle, 32u);
  EXPECT_NEAR(scene.closest_distance({0.3, -0.2, -0.25}, 10.0f), 0.25f, 1e-6f);
  // Beyond the edge x = 1 the nearest point is on the edge.
  EXPECT_NEAR(scene.closest_distance({4, 0.1, 4}, kInf), 5.0f, 1e-5f);
  // On the surface.
  EXPECT_NEAR(scene.closest_distance({0.1, 0.7, 0}, 1.0f), 0.0f, 1e-7f);
}

TEST(RayScene, ClosestDistanceBeyondMaxIsInfinity) {
  const RayScene scene(shapes::plane(2.0, 4), {});
  unsigned geometry = 5, triangle = 5;
  EXPECT_EQ(scene.closest_distance({0, 0, 1}, 0.5f, &geometry, &triangle), kInf);
  EXPECT_EQ(geometry, ~0u);
  EXPECT_EQ(triangle, ~0u);
  EXPECT_EQ(scene.closest_distance({0, 0, 1}, 0.0f), kInf);
  EXPECT_EQ(scene.closest_distance({0, 0, 1}, -1.0f), kInf);
  // A surface at exactly max_distance counts.
  EXPECT_EQ(scene.closest_distance({0, 0, 1}, 1.0f), 1.0f);
  EXPECT_EQ(scene.closest_distance({0.25, 0.25, 0}, 0.0f), 0.0f);
}

TEST(RayScene, ClosestDistanceFarFromTheOrigin) {
  // Embree culls in float: at 2 km from the origin the query point itself rounds by ~1e-4 m.
  const RayScene scene(shapes::translated(shapes::plane(2.0, 4), {1000, -2000, 50}), {});
  EXPECT_NEAR(scene.closest_distance({1000.1, -2000.2, 50.25}, 1.0f), 0.25f, 1e-3f);
  EXPECT_NEAR(scene.closest_distance({1000.1, -2000.2, 50.01}, 0.02f), 0.01f, 1e-3f);
}

TEST(RayScene, ClosestDistanceMatchesBruteForceAndNamesTheGeometry) {
  const SurfaceMesh torus = shapes::torus(1.0, 0.3, 24, 10);
  const SurfaceMesh ball = shapes::translated(shapes::icosphere(0.4, 1), {0, 0, 1.2});
  const RayScene scene(torus, {ball});
  Random random(3, 4);
  for (int i = 0; i < 300; ++i) {
    const Vec3 p = {4 * random.uniform() - 2, 4 * random.uniform() - 2, 4 * random.uniform() - 2};
    unsigned expected_geometry = 0, geometry = 0, triangle = 0;
    const double expected = brute_closest({&torus, &ball}, p, expected_geometry);
    const float got = scene.closest_distance(p, kInf, &geometry, &triangle);
    ASSERT_NEAR(got, expected, 1e-5) << "point " << i;
    // Where the two geometries are nearly equidistant either may win; elsewhere they must agree.
    unsigned other = 0;
    const double to_torus = brute_closest({&torus}, p, other);
    const double to_ball = brute_closest({&ball}, p, other);
    if (std::abs(to_torus - to_ball) > 1e-4) {
      EXPECT_EQ(geometry, expected_geometry) << "point " << i;
    }
    // A radius below the answer finds nothing; one just above finds the same.
    if (expected > 1e-3) {
      EXPECT_EQ(scene.closest_distance(p, static_cast<float>(expected * 0.99)), kInf);
      EXPECT_NEAR(scene.closest_distance(p, static_cast<float>(expected * 1.01)), got, 1e-6f);
    }
  }
}

TEST(RayScene, ClosestDistanceFromManyThreadsAgreesWithSerial) {
  const RayScene scene(shapes::icosphere(1.0, 3), {shapes::box(0.5, 0.5, 0.5, 3)});
  const std::size_t count = 5000;
  std::vector<Vec3> points(count);
  Random random(5, 6);
  for (std::size_t i = 0; i < count; ++i) points[i] = random_unit(random) * (2 * random.uniform());
  std::vector<float> serial(count), parallel(count);
  std::vector<unsigned> serial_geometry(count), parallel_geometry(count);
  for (std::size_t i = 0; i < count; ++i)
    serial[i] = scene.closest_distance(points[i], 0.6f, &serial_geometry[i]);
  tbb::parallel_for(std::size_t{0}, count, [&](std::size_t i) {
    parallel[i] = scene.closest_distance(points[i], 0.6f, &parallel_geometry[i]);
  });
  for (std::size_t i = 0; i < count; ++i) {
    EXPECT_EQ(serial[i], parallel[i]) << "point " << i;
    EXPECT_EQ(serial_geometry[i], parallel_geometry[i]) << "point " << i;
  }
}

}  // namespace
}  // namespace corrode
