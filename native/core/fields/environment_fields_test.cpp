#include "core/fields/environment_fields.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/fields/accessibility.h"
#include "core/mesh/shape_generators.h"
#include "core/rays/ray_scene.h"
#include "core/util/errors.h"

namespace corrode {
namespace {

EnvironmentFields fields_of(const SurfaceMesh& mesh, const FieldSettings& settings,
                            const std::vector<SurfaceMesh>& occluders = {}) {
  Progress progress;
  return compute_environment_fields(mesh, occluders, settings, progress);
}

// The InvalidInput message of a call with one bad setting (empty when it did not throw).
std::string refusal(const FieldSettings& settings) {
  try {
    fields_of(shapes::plane(1.0, 2), settings);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

TEST(EnvironmentFields, EveryFieldHasOneValuePerVertex) {
  const SurfaceMesh torus = shapes::torus(1.0, 0.3, 32, 12);
  FieldSettings settings;
  settings.currents = {{{1, 0, 0}, 1.0, 15.0}, {{0, 1, 0}, 0.5, 0.0}};
  const EnvironmentFields f = fields_of(torus, settings);
  const std::size_t n = torus.vertex_count();
  for (const auto* field : {&f.curvature_max, &f.curvature_gaussian, &f.curvature_mean,
                            &f.accessibility, &f.orientation, &f.salt})
    EXPECT_EQ(field->size(), n);
  ASSERT_EQ(f.current.size(), 2u);
  for (const auto& row : f.current) EXPECT_EQ(row.size(), n);
  for (std::size_t v = 0; v < n; ++v) {
    EXPECT_GE(f.accessibility[v], 0.0f);
    EXPECT_LE(f.accessibility[v], static_cast<float>(f.max_accessibility));
    EXPECT_GE(f.orientation[v], -1.0f);
    EXPECT_LE(f.orientation[v], 1.0f);
    EXPECT_GE(f.salt[v], 0.0f);
    EXPECT_LE(f.salt[v], 1.0f);
    EXPECT_LE(std::abs(f.current[1][v]), 0.5f + 1e-6f);
  }
}

TEST(EnvironmentFields, CurvaturesOfTinyMeshesSaturateInsteadOfOverflowing) {
  // A torus 1e-25 m across has Gaussian curvatures near 1e50 / m^2, beyond float: the fields
  // hold the largest float instead of infinity (found by fuzzing, tests/fuzz/fuzz_fields.cpp).
  const SurfaceMesh torus = shapes::torus(1.0, 0.3, 16, 8);
  std::vector<Vec3> positions = torus.positions();
  for (Vec3& p : positions) p *= 1e-25;
  const SurfaceMesh tiny(positions, torus.triangles());
  FieldSettings settings;
  settings.currents = {{{1, 0, 0}, 1.0, 15.0}};
  settings.accessibility_rays = 4;
  settings.current_samples = 4;
  for (const double radius : {0.0, 1e-25}) {
    settings.curvature_radius = radius;
    const EnvironmentFields f = fields_of(tiny, settings);
    bool saturated = false;
    for (const auto* field : {&f.curvature_max, &f.curvature_gaussian, &f.curvature_mean, &f.accessibility,
                              &f.orientation, &f.salt, &f.current[0]})
      for (const float x : *field) {
        ASSERT_TRUE(std::isfinite(x));
        saturated |= std::abs(x) == std::numeric_limits<float>::max();
      }
    EXPECT_TRUE(saturated);
  }
}

TEST(EnvironmentFields, DefaultsScaleWithTheBoundingDiagonal) {
  const SurfaceMesh box = shapes::box(3.0, 4.0, 12.0, 2);  // diagonal 13
  const EnvironmentFields f = fields_of(box, {});
  EXPECT_NEAR(f.salt_scale, 13.0 / 4, 1e-12);
  EXPECT_NEAR(f.max_accessibility, 0.05 * 13.0, 1e-12);
  EXPECT_TRUE(f.current.empty());
  FieldSettings settings;
  settings.salt_scale = 0.7;
  settings.max_accessibility = 0.2;
  const EnvironmentFields g = fields_of(box, settings);
  EXPECT_EQ(g.salt_scale, 0.7);
  EXPECT_EQ(g.max_accessibility, 0.2);
}

TEST(EnvironmentFields, OrientationIsNormalDotUp) {
  const SurfaceMesh plane = shapes::plane(1.0, 4);
  FieldSettings settings;
  settings.up = {0, 0, 5};  // normalised on use
  for (float o : fields_of(plane, settings).orientation) EXPECT_FLOAT_EQ(o, 1.0f);
  settings.up = {0, 0, -1};
  for (float o : fields_of(plane, settings).orientation) EXPECT_FLOAT_EQ(o, -1.0f);
  settings.up = {1, 0, 0};
  for (float o : fields_of(plane, settings).orientation) EXPECT_NEAR(o, 0.0f, 1e-7f);
}

TEST(EnvironmentFields, OccludersShadowCurrentsAndBoundAccessibility) {
  const SurfaceMesh plane = shapes::plane(1.0, 10);
  std::vector<Vec3> lid_positions = shapes::plane(3.0, 3).positions();
  for (Vec3& p : lid_positions) p.z += 0.02;
  const std::vector<SurfaceMesh> occluders = {
      SurfaceMesh(std::move(lid_positions), shapes::plane(3.0, 3).triangles())};
  FieldSettings settings;
  settings.currents = {{{0, 0, -1}, 1.0, 0.0}};
  settings.max_accessibility = 0.5;
  const EnvironmentFields f = fields_of(plane, settings, occluders);
  for (std::size_t v = 0; v < plane.vertex_count(); ++v) {
    EXPECT_EQ(f.current[0][v], 0.0f);
    EXPECT_LT(f.accessibility[v], 0.011f);
  }
}

TEST(EnvironmentFields, IsDeterministic) {
  const SurfaceMesh torus = shapes::torus(1.0, 0.3, 24, 10);
  FieldSettings settings;
  settings.currents = {{{1, 0.3, 0}, 1.0, 20.0}, {{1, 0.3, 0}, 1.0, 20.0}};
  settings.seed = 77;
  const EnvironmentFields a = fields_of(torus, settings), b = fields_of(torus, settings);
  EXPECT_EQ(a.accessibility, b.accessibility);
  EXPECT_EQ(a.current, b.current);
  EXPECT_EQ(a.salt, b.salt);
  EXPECT_EQ(a.curvature_mean, b.curvature_mean);
  // Two identical currents still draw their own jitter.
  EXPECT_NE(a.current[0], a.current[1]);
}

TEST(EnvironmentFields, SharingRaysCanBeTurnedOffForEveryVertexsOwnEstimate) {
  // Edges of 0.01 against a cap of 0.2: neighbours share their rays four ways (ray_sharing.h).
  const SurfaceMesh ground = shapes::plane(1.0, 100);
  const std::vector<SurfaceMesh> box = {shapes::translated(shapes::box(0.3, 0.3, 0.3, 3), {0, 0, 0.25})};
  FieldSettings settings;
  settings.currents = {{{0.3, 0.2, -1}, 1.0, 20.0}};
  settings.max_accessibility = 0.2;
  settings.accessibility_rays = 16;
  settings.seed = 5;
  const EnvironmentFields shared = fields_of(ground, settings, box);
  settings.share_rays = false;
  const EnvironmentFields own = fields_of(ground, settings, box);

  // Off: the accessibility of all rays at every vertex, bit for bit.
  const RayScene scene(ground, box);
  Progress progress;
  const VertexRow all_rays =
      compute_accessibility(ground, scene, 0.2, 16, 5, Progress::Span(progress, 0, 1, "a"));
  EXPECT_EQ(own.accessibility, all_rays);
  // On: other bits, the same field to within the noise of another seed of all rays.
  EXPECT_NE(shared.accessibility, own.accessibility);
  EXPECT_NE(shared.current[0], own.current[0]);
  settings.seed = 6;
  const EnvironmentFields other_seed = fields_of(ground, settings, box);
  const auto mean_difference = [&](const VertexRow& a, const VertexRow& b) {
    double sum = 0;
    for (std::size_t v = 0; v < a.size(); ++v) sum += std::abs(a[v] - b[v]);
    return sum / static_cast<double>(a.size());
  };
  const double sharing = mean_difference(shared.accessibility, own.accessibility);
  const double noise = mean_difference(other_seed.accessibility, own.accessibility);
  RecordProperty("accessibility_shared_vs_own", std::to_string(sharing));
  RecordProperty("accessibility_seed_noise", std::to_string(noise));
  EXPECT_GT(noise, 0);
  EXPECT_LT(sharing, 1.25 * noise);
  EXPECT_LT(mean_difference(shared.current[0], own.current[0]),
            1.25 * mean_difference(other_seed.current[0], own.current[0]));
  // Neither touches the fields without rays.
  EXPECT_EQ(shared.salt, own.salt);
  EXPECT_EQ(shared.curvature_max, own.curvature_max);
}

TEST(EnvironmentFields, ReportsNamedStagesInOrder) {
  const SurfaceMesh plane = shapes::plane(1.0, 8);
  FieldSettings settings;
  settings.currents = {{{1, 0, -1}, 1.0, 10.0}, {{-1, 0, -1}, 1.0, 10.0}};
  std::vector<std::string> stages;
  double last = 0;
  bool monotonic = true;
  Progress progress([&](double fraction, std::string_view stage) {
    if (stages.empty() || stages.back() != stage) stages.emplace_back(stage);
    monotonic = monotonic && fraction >= last && fraction <= 1.0;
    last = fraction;
    return true;
  });
  compute_environment_fields(plane, {}, settings, progress);
  EXPECT_EQ(stages, (std::vector<std::string>{"curvature", "accessibility", "currents",
                                               "salt"}));
  EXPECT_TRUE(monotonic);
  EXPECT_DOUBLE_EQ(last, 1.0);
}

TEST(EnvironmentFields, CancelsWhenProgressSaysStop) {
  const SurfaceMesh plane = shapes::plane(1.0, 8);
  Progress progress([](double, std::string_view stage) { return stage != "accessibility"; });
  EXPECT_THROW(compute_environment_fields(plane, {}, {}, progress), Cancelled);
}

TEST(EnvironmentFields, RefusesAbsurdSettingsByName) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  auto with = [](auto change) {
    FieldSettings s;
    s.currents = {{{1, 0, 0}, 1.0, 15.0}};
    change(s);
    return refusal(s);
  };
  EXPECT_EQ(with([](FieldSettings&) {}), "");
  auto names = [&](auto change, const std::string& setting) {
    return with(change).find(setting) != std::string::npos;
  };
  EXPECT_TRUE(names([](FieldSettings& s) { s.up = {0, 0, 0}; }, "up"));
  EXPECT_TRUE(names([&](FieldSettings& s) { s.up = {0, nan, 1}; }, "up"));
  const std::string direction = "currents[0].direction";
  EXPECT_TRUE(names([](FieldSettings& s) { s.currents[0].direction = {0, 0, 0}; }, direction));
  EXPECT_TRUE(names([&](FieldSettings& s) { s.currents[0].direction = {inf, 0, 0}; }, direction));
  const std::string intensity = "currents[0].intensity";
  EXPECT_TRUE(names([](FieldSettings& s) { s.currents[0].intensity = -1; }, intensity));
  EXPECT_TRUE(names([&](FieldSettings& s) { s.currents[0].intensity = nan; }, intensity));
  const std::string spread = "currents[0].spread_degrees";
  EXPECT_TRUE(names([](FieldSettings& s) { s.currents[0].spread_degrees = 90; }, spread));
  EXPECT_TRUE(names([](FieldSettings& s) { s.currents[0].spread_degrees = -0.1; }, spread));
  EXPECT_TRUE(names([](FieldSettings& s) { s.current_samples = 0; }, "current_samples"));
  EXPECT_TRUE(names([](FieldSettings& s) { s.current_samples = 4097; }, "current_samples"));
  EXPECT_TRUE(names([](FieldSettings& s) { s.accessibility_rays = 0; }, "accessibility_rays"));
  EXPECT_TRUE(names([](FieldSettings& s) { s.salt_scale = -1; }, "salt_scale"));
  EXPECT_TRUE(names([&](FieldSettings& s) { s.salt_scale = inf; }, "salt_scale"));
  EXPECT_TRUE(names([](FieldSettings& s) { s.curvature_radius = -1; }, "curvature_radius"));
  EXPECT_TRUE(names([&](FieldSettings& s) { s.max_accessibility = nan; }, "max_accessibility"));
}

}  // namespace
}  // namespace corrode
