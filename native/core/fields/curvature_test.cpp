#include "core/fields/curvature.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "core/mesh/shape_generators.h"
#include "core/util/errors.h"

namespace corrode {
namespace {

constexpr double kPi = std::numbers::pi;

Curvature curvature_of(const SurfaceMesh& mesh, double radius = 0) {
  Progress progress;
  return compute_curvature(mesh, radius, Progress::Span(progress, 0, 1, "curvature"));
}

bool all_finite(const Curvature& c) {
  for (const auto* field : {&c.gaussian, &c.mean, &c.max_principal, &c.mixed_area})
    for (double x : *field)
      if (!std::isfinite(x)) return false;
  return true;
}

struct TorusErrors {
  double gaussian;  // max |K - K_exact| r^2
  double mean;      // max |H - H_exact| r
};

// Torus R = 2, r = 0.5 (physics.md): K = cos v / (r (R + r cos v)), H = (1/r + cos v/(R + r cos v))/2.
TorusErrors torus_errors(std::size_t major, std::size_t minor) {
  const double R = 2.0, r = 0.5;
  const SurfaceMesh mesh = shapes::torus(R, r, major, minor);
  const Curvature c = curvature_of(mesh);
  TorusErrors e{0, 0};
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    const Vec3& p = mesh.position(v);
    const double cos_v = (std::hypot(p.x, p.y) - R) / r;
    const double k = cos_v / (r * (R + r * cos_v));
    const double h = 0.5 * (1 / r + cos_v / (R + r * cos_v));
    e.gaussian = std::max(e.gaussian, std::abs(c.gaussian[v] - k) * r * r);
    e.mean = std::max(e.mean, std::abs(c.mean[v] - h) * r);
  }
  return e;
}

TEST(Curvature, TorusMatchesAnalyticWithinPublishedErrors) {
  // physics.md: max error of K r^2 3e-3 / 8e-4 and of H r 1e-3 / 3e-4 on 48x16 / 96x32 grids.
  const TorusErrors coarse = torus_errors(48, 16);
  const TorusErrors fine = torus_errors(96, 32);
  RecordProperty("torus_48x16_K_r2", std::to_string(coarse.gaussian));
  RecordProperty("torus_48x16_H_r", std::to_string(coarse.mean));
  RecordProperty("torus_96x32_K_r2", std::to_string(fine.gaussian));
  RecordProperty("torus_96x32_H_r", std::to_string(fine.mean));
  EXPECT_LT(coarse.gaussian, 2 * 3e-3);
  EXPECT_LT(coarse.mean, 2 * 1e-3);
  EXPECT_LT(fine.gaussian, 2 * 8e-4);
  EXPECT_LT(fine.mean, 2 * 3e-4);
  // Second-order convergence: halving the edges cuts the error by about four.
  EXPECT_GT(coarse.gaussian / fine.gaussian, 3.0);
  EXPECT_GT(coarse.mean / fine.mean, 3.0);
}

TEST(Curvature, TorusSignsAndPrincipalCurvature) {
  // Outside of the tube (cos v = 1) is convex, K > 0; the inside (cos v = -1) is a saddle, K < 0.
  // kappa_1 there is the tube's 1/r.
  const SurfaceMesh mesh = shapes::torus(2.0, 0.5, 96, 32);
  const Curvature c = curvature_of(mesh);
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    const double rho = std::hypot(mesh.position(v).x, mesh.position(v).y);
    if (rho > 2.49) {
      EXPECT_GT(c.gaussian[v], 0);
      EXPECT_NEAR(c.max_principal[v], 2.0, 0.01);
    }
    if (rho < 1.51) {
      EXPECT_LT(c.gaussian[v], 0);
      EXPECT_NEAR(c.max_principal[v], 2.0, 0.01);
    }
    EXPECT_GT(c.mean[v], 0);
  }
}

// Worst relative errors of K and H on an ellipsoid UV sphere, over the band of polar angles
// [pi/4, 3pi/4]. Near the poles the UV triangles are needles with angles near pi; there the
// one-ring operators do not converge pointwise (about 12% at the first ring whatever the
// resolution, the known limit of the angle defect and cotangent operators on non-symmetric
// stars), so the band keeps to well-shaped triangles.
std::pair<double, double> ellipsoid_band_errors(std::size_t rings) {
  // x^2/a^2 + y^2/b^2 + z^2/c^2 = 1, with h = |(x/a^2, y/b^2, z/c^2)|:
  // K = 1 / (a b c h^2)^2, H = (a^2 + b^2 + c^2 - |p|^2) / (2 (a b c)^2 h^3).
  const double a = 1.0, b = 1.5, c = 2.0;
  const SurfaceMesh mesh = shapes::ellipsoid(a, b, c, rings, 2 * rings);
  const Curvature k = curvature_of(mesh);
  double worst_k = 0, worst_h = 0;
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    const Vec3& p = mesh.position(v);
    const double theta = std::acos(std::clamp(p.z / c, -1.0, 1.0));
    if (theta < kPi / 4 - 1e-9 || theta > 3 * kPi / 4 + 1e-9) continue;
    const double h = length(Vec3{p.x / (a * a), p.y / (b * b), p.z / (c * c)});
    const double exact_k = 1 / std::pow(a * b * c * h * h, 2);
    const double exact_h =
        (a * a + b * b + c * c - length_squared(p)) / (2 * std::pow(a * b * c, 2) * h * h * h);
    worst_k = std::max(worst_k, std::abs(k.gaussian[v] / exact_k - 1));
    worst_h = std::max(worst_h, std::abs(k.mean[v] / exact_h - 1));
  }
  return {worst_k, worst_h};
}

TEST(Curvature, EllipsoidMatchesAnalytic) {
  // Measured: K 0.8% / 0.4%, H 0.75% / 0.4% on 48x96 / 96x192.
  const auto [coarse_k, coarse_h] = ellipsoid_band_errors(48);
  const auto [fine_k, fine_h] = ellipsoid_band_errors(96);
  RecordProperty("ellipsoid_48_K_H", std::to_string(coarse_k) + " " + std::to_string(coarse_h));
  RecordProperty("ellipsoid_96_K_H", std::to_string(fine_k) + " " + std::to_string(fine_h));
  EXPECT_LT(fine_k, 0.008);
  EXPECT_LT(fine_h, 0.008);
  EXPECT_GT(coarse_k / fine_k, 1.6);
  EXPECT_GT(coarse_h / fine_h, 1.6);
}

TEST(Curvature, IcosphereGaussianErrorShrinks) {
  // physics.md: K error of an icosphere ~2 % at 162 vertices, ~0.15 % at 2562.
  auto worst = [](int subdivisions) {
    const Curvature c = curvature_of(shapes::icosphere(1.0, subdivisions));
    double e = 0;
    for (double k : c.gaussian) e = std::max(e, std::abs(k - 1));
    return e;
  };
  EXPECT_LT(worst(2), 0.04);
  EXPECT_LT(worst(4), 0.003);
}

TEST(Curvature, GaussBonnetHoldsToRoundOff) {
  // sum K A_mixed = 2 pi chi: 4 pi for a sphere, 0 for the torus (genus 1).
  const SurfaceMesh sphere = shapes::icosphere(0.7, 3);
  const Curvature s = curvature_of(sphere);
  double total = 0;
  for (std::size_t v = 0; v < sphere.vertex_count(); ++v) total += s.gaussian[v] * s.mixed_area[v];
  EXPECT_NEAR(total / (4 * kPi), 1.0, 1e-9);

  const SurfaceMesh torus = shapes::torus(2.0, 0.5, 48, 16);
  const Curvature t = curvature_of(torus);
  double sum = 0, magnitude = 0;
  for (std::size_t v = 0; v < torus.vertex_count(); ++v) {
    sum += t.gaussian[v] * t.mixed_area[v];
    magnitude += std::abs(t.gaussian[v] * t.mixed_area[v]);
  }
  EXPECT_GT(magnitude, 1.0);
  EXPECT_LT(std::abs(sum), 1e-9 * magnitude);

  // The mixed areas tile the surface.
  double area = 0, mixed = 0;
  for (std::size_t i = 0; i < torus.triangle_count(); ++i) area += torus.triangle_area(i);
  for (double m : t.mixed_area) mixed += m;
  EXPECT_NEAR(mixed / area, 1.0, 1e-12);
}

TEST(Curvature, FlatPlaneIsZeroAndBoundaryFinite) {
  const SurfaceMesh mesh = shapes::plane(1.0, 10);
  for (double radius : {0.0, 0.25}) {
    const Curvature c = curvature_of(mesh, radius);
    ASSERT_TRUE(all_finite(c));
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
      EXPECT_NEAR(c.mean[v], 0, 1e-9);
      if (!mesh.is_boundary_vertex(v)) {
        EXPECT_NEAR(c.gaussian[v], 0, 1e-9);
      }
      EXPECT_GT(c.mixed_area[v], 0);
    }
  }
  // Boundary: pi in the angle defect, so a straight edge is flat; only the 4 corners turn.
  const Curvature c = curvature_of(mesh);
  int turning = 0;
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) turning += std::abs(c.gaussian[v]) > 1e-9;
  EXPECT_EQ(turning, 4);
}

TEST(Curvature, DegenerateTrianglesAndIsolatedVerticesGiveZeroNotNaN) {
  const SurfaceMesh clean = shapes::icosphere(1.0, 2);
  std::vector<Vec3> positions = clean.positions();
  std::vector<Triangle> triangles = clean.triangles();
  const auto n = static_cast<std::uint32_t>(positions.size());
  const Triangle first = triangles[0];
  // A repeated vertex, a zero-area sliver on an existing edge, and an isolated vertex.
  positions.push_back((positions[first[0]] + positions[first[1]]) * 0.5);
  positions.push_back({5, 5, 5});
  triangles.push_back({first[0], first[0], first[1]});
  triangles.push_back({first[0], n, first[1]});
  const SurfaceMesh dirty(positions, triangles);
  for (double radius : {0.0, 0.3}) {
    const Curvature a = curvature_of(clean, radius);
    const Curvature b = curvature_of(dirty, radius);
    ASSERT_TRUE(all_finite(b));
    for (std::size_t v = 0; v < clean.vertex_count(); ++v) {
      EXPECT_DOUBLE_EQ(a.gaussian[v], b.gaussian[v]);
      EXPECT_DOUBLE_EQ(a.mean[v], b.mean[v]);
    }
    for (std::size_t v = n; v < n + 2; ++v) {
      EXPECT_EQ(b.gaussian[v], 0);
      EXPECT_EQ(b.mean[v], 0);
      EXPECT_EQ(b.max_principal[v], 0);
      EXPECT_EQ(b.mixed_area[v], 0);
    }
  }
}

TEST(Curvature, NearlyDegenerateSliverStaysFinite) {
  // A needle triangle just above the degeneracy threshold between two fine ones.
  const std::vector<Vec3> positions = {{0, 0, 0}, {1, 0, 0}, {0.5, 1e-5, 0}, {0.5, -1, 0}, {0.5, 1, 0.1}};
  const std::vector<Triangle> triangles = {{0, 3, 1}, {0, 1, 2}, {0, 2, 4}, {2, 1, 4}};
  const SurfaceMesh mesh(positions, triangles);
  for (double radius : {0.0, 0.5}) EXPECT_TRUE(all_finite(curvature_of(mesh, radius)));
}

// Mean of curvature_mean over the vertices on the box edge x = z = +side/2 away from its corners.
double edge_middle_mean(std::size_t cells, double radius) {
  const double side = 1.0;
  const SurfaceMesh mesh = shapes::box(side, side, side, cells);
  const Curvature c = curvature_of(mesh, radius);
  double sum = 0;
  int count = 0;
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    const Vec3& p = mesh.position(v);
    if (std::abs(p.x - side / 2) < 1e-9 && std::abs(p.z - side / 2) < 1e-9 &&
        std::abs(p.y) <= side / 4 + 1e-9) {
      sum += c.mean[v];
      ++count;
    }
  }
  EXPECT_GT(count, 0);
  return sum / count;
}

TEST(Curvature, RadiusMakesABoxEdgeIndependentOfTessellation) {
  // Per one-ring, the 90 degree edge reads as H = pi / (4 h) for cells of side h: four times
  // larger on the 16-cell box than on the 4-cell box.
  const double coarse0 = edge_middle_mean(4, 0), fine0 = edge_middle_mean(16, 0);
  EXPECT_NEAR(fine0 / coarse0, 4.0, 0.4);
  // Read at a radius of 0.1 side, both see the same edge: half a cylinder's worth of bend over
  // the disc, H = (pi/2 * 2 rho / 2) / (pi rho^2) = 1 / (2 rho).
  const double rho = 0.1;
  const double coarse = edge_middle_mean(4, rho), fine = edge_middle_mean(16, rho);
  RecordProperty("box_edge_H_r0_coarse_fine", std::to_string(coarse0) + " " + std::to_string(fine0));
  RecordProperty("box_edge_H_r01_coarse_fine", std::to_string(coarse) + " " + std::to_string(fine));
  EXPECT_NEAR(coarse / fine, 1.0, 0.15);
  EXPECT_NEAR(fine, 1 / (2 * rho), 0.15 / (2 * rho));
}

TEST(Curvature, RadiusOnASmoothSphereReadsOneOverR) {
  // Balls a few edges wide average the facets back into the sphere: H = K = 1 for R = 1.
  // Measured ranges at radius 0.3: H 0.993..1.013, K 0.981..1.059 (2562 vertices);
  // H 0.993..1.006, K 0.975..1.026 (10242 vertices).
  for (int subdivisions : {4, 5}) {
    const Curvature c = curvature_of(shapes::icosphere(1.0, subdivisions), 0.3);
    for (std::size_t v = 0; v < c.mean.size(); ++v) {
      ASSERT_NEAR(c.mean[v], 1.0, 0.02) << subdivisions;
      ASSERT_NEAR(c.gaussian[v], 1.0, 0.07) << subdivisions;
      ASSERT_NEAR(c.max_principal[v], 1.0, 0.3) << subdivisions;
    }
  }
}

TEST(Curvature, ConcaveSlotIsNegativeConvexLipIsPositive) {
  const double width = 0.02, depth = 0.01;
  const SurfaceMesh mesh = shapes::slotted_block(width, depth, 0.1, 0.0025);
  const Curvature c = curvature_of(mesh, 0.004);
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    const Vec3& p = mesh.position(v);
    if (std::abs(p.y) > 0.03) continue;  // away from the open ends
    const bool on_wall_line = std::abs(std::abs(p.x) - width / 2) < 1e-9;
    if (on_wall_line && std::abs(p.z) < 1e-9) {
      EXPECT_LT(c.mean[v], -50) << "slot floor corner";
    }
    if (on_wall_line && std::abs(p.z - depth) < 1e-9) {
      EXPECT_GT(c.mean[v], 50) << "lip";
    }
  }
}

TEST(Curvature, ResultsDoNotDependOnThreadCount) {
  const SurfaceMesh mesh = shapes::torus(2.0, 0.5, 64, 24);
  const Curvature serial = [&] {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    return curvature_of(mesh, 0.3);
  }();
  const Curvature parallel = curvature_of(mesh, 0.3);
  EXPECT_EQ(serial.storage, parallel.storage);  // all four arrays
}

// The rows the environment fields keep are the doubles rounded to float, for both estimates.
TEST(Curvature, RowsAreTheDoublesAsFloats) {
  const SurfaceMesh mesh = shapes::torus(2.0, 0.5, 64, 24);
  for (const double radius : {0.0, 0.3}) {
    SCOPED_TRACE(radius);
    const Curvature doubles = curvature_of(mesh, radius);
    Progress progress;
    const CurvatureRows rows = compute_curvature_rows(mesh, radius, Progress::Span(progress, 0, 1, "curvature"));
    ASSERT_EQ(rows.gaussian.size(), mesh.vertex_count());
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
      ASSERT_EQ(rows.gaussian[v], static_cast<float>(doubles.gaussian[v])) << v;
      ASSERT_EQ(rows.mean[v], static_cast<float>(doubles.mean[v])) << v;
      ASSERT_EQ(rows.max_principal[v], static_cast<float>(doubles.max_principal[v])) << v;
    }
  }
}

TEST(Curvature, RejectsBadRadiusAndHonoursCancel) {
  const SurfaceMesh mesh = shapes::icosphere(1.0, 1);
  EXPECT_THROW(curvature_of(mesh, -1), InvalidInput);
  EXPECT_THROW(curvature_of(mesh, std::nan("")), InvalidInput);
  Progress stop([](double, std::string_view) { return false; });
  EXPECT_THROW(compute_curvature(mesh, 0, Progress::Span(stop, 0, 1, "curvature")), Cancelled);
}

}  // namespace
}  // namespace corrode
