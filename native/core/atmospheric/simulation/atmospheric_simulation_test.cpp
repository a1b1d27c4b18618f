#include "core/atmospheric/simulation/atmospheric_simulation.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <string>

#include "core/appearance/front_distance.h"
#include "core/atmospheric/surface/uv_test_meshes.h"
#include "core/mesh/shape_generators.h"
#include "core/util/errors.h"
#include "core/util/memory_budget.h"

namespace corrode {
namespace {

AtmosphericResult run(const uv_test::UvMesh& m, const AtmosphericSettings& s,
                      const std::vector<GalvanicPartner>& partners = {}) {
  Progress progress;
  return simulate_atmospheric(m.mesh, m.uvs, partners, {}, s, progress);
}

std::size_t channel(const AtmosphericResult& r, const std::string& name) {
  const auto& names = r.maps.channel_names;
  return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
}

TEST(AtmosphericSimulation, MapsVerticesAndReportAgree) {
  const auto m = uv_test::uv_plane(0.5, 6);
  AtmosphericSettings s;
  s.years = 4;
  s.resolution = 96;
  s.law = CorrosionLaw::named("high");
  const AtmosphericResult r = run(m, s);
  const double target = CorrosionLaw::named("high").mass_per_area(4) * 0.25;
  EXPECT_NEAR(r.report.target_mass_g, target, 1e-9 * target);
  EXPECT_NEAR(r.report.lost_mass_g, target, 1e-9 * target);
  EXPECT_NEAR(r.report.area_m2, 0.25, 1e-12);
  EXPECT_EQ(r.maps.width, 96);
  ASSERT_EQ(r.maps.channels.size(), 11u);
  ASSERT_EQ(r.vertex_names.size(), 13u);
  // Lost mass from the loss map.
  const auto& loss = r.maps.channels[channel(r, "loss")];
  double mass = 0;
  for (float d : loss) mass += d * (0.25 / (96.0 * 96.0)) * kIronDensity;
  EXPECT_NEAR(mass, target, 5e-3 * target);  // texels of one triangle share its area, not exactly 1/96^2
  // Oxides sum to 1 where corroded, 0 where clean; age is -1 exactly where clean.
  for (std::size_t i = 0; i < loss.size(); ++i) {
    double oxide = 0;
    for (const char* c : {"magnetite", "hematite", "goethite", "lepidocrocite", "maghemite"})
      oxide += r.maps.channels[channel(r, c)][i];
    const float age = r.maps.channels[channel(r, "age")][i];
    if (loss[i] > 0) {
      ASSERT_NEAR(oxide, 1.0, 1e-5);
      ASSERT_GE(age, 0.f);
      ASSERT_LE(age, 4.f + 1e-5f);
      ASSERT_GT(r.maps.channels[channel(r, "front")][i], 0.f);
      ASSERT_GE(r.maps.channels[channel(r, "through")][i], 0.45f * loss[i] / static_cast<float>(s.thickness) - 1e-6f);
      ASSERT_LE(r.maps.channels[channel(r, "through")][i], 1.f);
    } else {
      ASSERT_EQ(age, -1.f);
      ASSERT_EQ(oxide, 0.0);
      ASSERT_LT(r.maps.channels[channel(r, "front")][i], 0.f);
    }
  }
  // Vertex means stay in range and some vertices are rusty.
  const auto& vloss = r.vertex_values[0];
  EXPECT_GT(*std::max_element(vloss.begin(), vloss.end()), 0.f);
  for (float v : r.vertex_values[1]) ASSERT_TRUE(v >= 0.f && v <= 1.f);
}

TEST(AtmosphericSimulation, SameSeedSameRustOnAnyThreadCount) {
  const auto m = uv_test::uv_plane(1.0, 6);
  AtmosphericSettings s;
  s.years = 3;
  s.resolution = 64;
  AtmosphericResult one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = run(m, s);
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = run(m, s);
  }
  EXPECT_EQ(one.maps.channels, two.maps.channels);
  EXPECT_EQ(one.vertex_values, two.vertex_values);
}

TEST(AtmosphericSimulation, ANoblerObjectIsProtected) {
  // A plate with a small steel block resting on it; the plate is stainless steel (nobler).
  const auto plate = uv_test::uv_plane(1.0, 8);
  SurfaceMesh block = shapes::box(0.1, 0.1, 0.1, 2);
  std::vector<Vec3> lifted = block.positions();
  for (Vec3& p : lifted) p = p + Vec3{0.5, 0.5, 0.05};
  GalvanicPartner bolt{SurfaceMesh(lifted, block.triangles()), 3};
  AtmosphericSettings s;
  s.resolution = 64;
  s.galvanic.nobility = 10;  // stainless steel
  const AtmosphericResult r = run(plate, s, {bolt});
  EXPECT_TRUE(r.report.is_protected);
  EXPECT_EQ(r.report.lost_mass_g, 0.0);
  EXPECT_EQ(r.report.corroded_area_m2, 0.0);
}

TEST(AtmosphericSimulation, RefusesBadSettingsAndMasks) {
  const auto m = uv_test::uv_plane(1.0, 2);
  AtmosphericSettings s;
  s.resolution = 4;
  EXPECT_THROW(run(m, s), InvalidInput);
  s = AtmosphericSettings();
  s.resolution = 32;
  s.scratch.assign(3, 2.f);
  EXPECT_THROW(run(m, s), InvalidInput);
  s.scratch.clear();
  s.galvanic.max_factor = 0.5;
  EXPECT_THROW(run(m, s), InvalidInput);
}

// Every vertex value finite and in its range, the mass balance kept.
void expect_sane(const uv_test::UvMesh& m, const AtmosphericSettings& s, const AtmosphericResult& r) {
  ASSERT_EQ(r.vertex_values.size(), r.vertex_names.size());
  for (std::size_t c = 0; c < r.vertex_names.size(); ++c) {
    const std::string& name = r.vertex_names[c];
    ASSERT_EQ(r.vertex_values[c].size(), m.mesh.vertex_count());
    for (const float x : r.vertex_values[c]) {
      ASSERT_TRUE(std::isfinite(x)) << name;
      if (name == "loss") {
        EXPECT_GE(x, 0.f);
        EXPECT_LE(x, s.thickness * (1 + 1e-6));
      } else if (name == "front") {
        EXPECT_LE(std::fabs(x), static_cast<float>(kFrontDistanceCap) + 1e-6f);
      } else if (name == "thickness") {
        EXPECT_GE(x, 0.f);
        EXPECT_LE(x, 10 * s.thickness);
      } else if (name != "age") {
        EXPECT_GE(x, 0.f) << name;
        EXPECT_LE(x, 1.f + 1e-6f) << name;
      }
    }
  }
  if (!r.report.exhausted) {
    EXPECT_NEAR(r.report.lost_mass_g, r.report.target_mass_g, 1e-6 * r.report.target_mass_g);
  }
}

// Inputs found by fuzzing (tests/fuzz/fuzz_atmospheric.cpp): small meshes with repeated
// corners, overlapping and folded UV islands.
TEST(AtmosphericSimulation, AMapLargerThanTheMemoryIsRefusedBeforeAllocating) {
  // A machine (or a farm job's share of one) with 512 MiB left: a 4096^2 map needs more.
  const auto m = uv_test::uv_plane(1.0, 2);
  AtmosphericSettings s;
  s.resolution = 4096;
  ASSERT_EQ(setenv("CORRODE_MEMORY_LIMIT_MIB", "512", 1), 0);
  try {
    run(m, s);
    ADD_FAILURE() << "a 4096^2 run was accepted with 512 MiB";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("4096 x 4096 texels needs about"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("only 512 MiB are available"), std::string::npos) << e.what();
  }
  unsetenv("CORRODE_MEMORY_LIMIT_MIB");
}

TEST(AtmosphericSimulation, CrowdedSeamsDoNotLeaveTheWalkWithoutAClearTexel) {
  // Rows of texels full before every seam link fitted were one-sided, so the walk's count of
  // clean neighbours drifted and a spread drew from an empty list (a wild write).
  const uv_test::UvMesh m = uv_test::crowded_seams();
  AtmosphericSettings s;
  s.resolution = 44;
  s.years = 7.21569;
  s.law = CorrosionLaw::iso9224(72.1569, 0.360784);
  s.thickness = 0.000361765;
  s.start_points = 1;
  s.add_start_points = false;
  s.time_step = 0.360588;
  s.delta_spread = 0.0627451;
  s.k_ext = 1.56863;
  s.galvanic.nobility = 0.752941;
  s.differential_aeration = false;
  s.seed = 65535;
  expect_sane(m, s, run(m, s));
}

TEST(AtmosphericSimulation, VertexValuesStayConvexMeansOfTheirTexels) {
  // Texel centres on a triangle's edge carry a corner weight a rounding below 0; a vertex reached
  // by such weights alone averaged to a negative lepidocrocite share.
  const uv_test::UvMesh m{
      SurfaceMesh({{-0.5, -0.5, -0.5}, {0.5, -0.5, -0.5}, {-0.5, 0.5, -0.5}, {0.5, 0.5, -0.5}, {-0.5, -0.5, 0.5},
                   {0.5, 0.5, 0}, {0.125, 0.0625, 0.0625}, {0.125, 0.1875, 0.25}},
                  {{{5, 6, 5}}, {{7, 6, 0}}, {{1, 7, 1}}, {{5, 4, 2}}, {{6, 3, 3}}, {{6, 7, 0}}, {{4, 2, 2}}, {{4, 6, 1}},
                   {{3, 5, 3}}, {{7, 7, 0}}, {{0, 7, 0}}, {{0, 7, 0}}}),
      {0.46875f, 0.25f,     0.25f,    0.46875f, 0.5f,     0.25f,    0.71875f, 0.25f,    0.5f,     0.46875f, 0.46875f,
       0.25f,    0.96875f,  0.25f,    0.f,      0.f,      0.f,      0.21875f, 0.71875f, 0.f,      0.f,      0.71875f,
       0.25f,    0.5f,      0.46875f, 0.5f,     0.25f,    0.71875f, 0.5f,     0.5f,     0.71875f, 0.5f,     0.5f,
       0.71875f, 0.75f,     0.5f,     0.71875f, 0.75f,    0.5f,     0.96875f, 0.5f,     0.75f,    0.71875f, 0.f,
       0.f,      0.875f,    0.f,      0.f,      0.90625f, 0.03125f, 0.f,      0.5625f,  0.f,      0.90625f, 0.f,
       0.0625f,  0.1875f,   0.f,      0.03125f, 0.71875f, 0.5f,     0.5f,     0.71875f, 0.75f,    0.5f,     0.71875f,
       0.75f,    0.5f,      0.96875f, 0.5f,     0.75f,    0.71875f}};
  AtmosphericSettings s;
  s.resolution = 32;
  s.years = 10.0392;
  s.law = CorrosionLaw::power(100, 0.501961);
  s.thickness = 0.00119427;
  s.pitting = true;
  s.pitting_factor = 11.1294;
  s.pit_share = 0.0509804;
  s.time_step = 0.981765;
  s.delta_spread = 0.501961;
  s.aeration.jump = 0.25098;
  s.aeration.rays = 2;
  s.seed = 720896;
  expect_sane(m, s, run(m, s));
}

TEST(AtmosphericSimulation, RefusesUvsFarOutsideTheSquare) {
  auto m = uv_test::uv_plane(1.0, 2);
  m.uvs[3] = 1e27f;  // would overflow texel indices
  AtmosphericSettings s;
  s.resolution = 32;
  EXPECT_THROW(run(m, s), InvalidInput);
  m.uvs[3] = 5e3f;  // far, but harmless: the other triangles still hold texels
  EXPECT_NO_THROW(run(m, s));
}

TEST(AtmosphericSimulation, CancelledRunsThrow) {
  const auto m = uv_test::uv_plane(1.0, 2);
  AtmosphericSettings s;
  s.resolution = 32;
  Progress stop([](double fraction, std::string_view) { return fraction < 0.3; });
  EXPECT_THROW(simulate_atmospheric(m.mesh, m.uvs, {}, {}, s, stop), Cancelled);
}

}  // namespace
}  // namespace corrode
