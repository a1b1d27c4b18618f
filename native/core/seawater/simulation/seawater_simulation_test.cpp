#include "core/seawater/simulation/seawater_simulation.h"

#include <gtest/gtest.h>
#include <limits>
#include <string>
#include <tbb/global_control.h>

#include "core/mesh/shape_generators.h"
#include "core/util/errors.h"

namespace corrode {
namespace {

SeawaterSettings two_currents(int iterations) {
  SeawaterSettings s;
  s.iterations = iterations;
  s.seed = 3;
  s.fields.currents = {Current{{1, 0, 0}, 1.0, 15}, Current{{0, 1, -0.3}, 0.8, 15}};
  s.fields.accessibility_rays = 16;
  s.fields.current_samples = 9;
  return s;
}

SeawaterResult run(const SurfaceMesh& mesh, const SeawaterSettings& s) {
  Progress progress;
  return simulate_seawater(mesh, {}, s, progress);
}

std::size_t oxide_vertices(const SeawaterResult& r) {
  std::size_t count = 0;
  for (std::size_t v = 0; v < r.layer[0].size(); ++v) count += (r.layer[0][v] > 0 || r.layer[1][v] > 0);
  return count;
}

TEST(SeawaterSimulation, RustGrowsFromTheSeedsOverTheIterations) {
  const SurfaceMesh torus = shapes::torus(1.0, 0.3, 96, 32);
  const SeawaterResult r = run(torus, two_currents(30));
  ASSERT_EQ(r.history.size(), 30u);
  const auto oxide_nodes = [](const SeawaterStep& s) { return s.rusted[0] + s.rusted[1]; };
  EXPECT_GT(oxide_nodes(r.history[29]), oxide_nodes(r.history[9]));
  EXPECT_GT(oxide_nodes(r.history[9]), oxide_nodes(r.history[0]));
  EXPECT_GT(oxide_vertices(r), 0u);
  EXPECT_LT(oxide_vertices(r), torus.vertex_count());
  // The swing of Table 1 over two currents: f1 f2 f1 f2 ...
  EXPECT_EQ(r.history[0].current, 0);
  EXPECT_EQ(r.history[1].current, 1);
  EXPECT_EQ(r.history[2].current, 0);
}

TEST(SeawaterSimulation, UpperLayersOnlyWhereOxideLiesBelowAndAgesAgree) {
  const SurfaceMesh torus = shapes::torus(1.0, 0.3, 96, 32);
  const SeawaterResult r = run(torus, two_currents(40));
  for (std::size_t v = 0; v < torus.vertex_count(); ++v) {
    const bool oxide = r.layer[0][v] > 0 || r.layer[1][v] > 0;
    if (!oxide) {
      for (std::size_t t = 2; t < kRustTypeCount; ++t) EXPECT_EQ(r.layer[t][v], 0.f) << "type " << t + 1 << " vertex " << v;
      EXPECT_EQ(r.blister_height[v], 0.f);
    }
    EXPECT_GE(r.age[v], -1.f);
    EXPECT_LE(r.age[v], 40.f);
    for (std::size_t t = 0; t < kRustTypeCount; ++t) {
      EXPECT_GE(r.layer[t][v], 0.f);
      EXPECT_LE(r.layer[t][v], 1.f);
    }
  }
}

TEST(SeawaterSimulation, SameSeedSameRustOnOneAndTwoThreads) {
  const SurfaceMesh torus = shapes::torus(1.0, 0.3, 64, 24);
  const SeawaterSettings s = two_currents(20);
  SeawaterResult one, two;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = run(torus, s);
  }
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    two = run(torus, s);
  }
  for (std::size_t t = 0; t < kRustTypeCount; ++t) EXPECT_EQ(one.layer[t], two.layer[t]);
  EXPECT_EQ(one.age, two.age);
  EXPECT_EQ(one.blister_height, two.blister_height);
}

TEST(SeawaterSimulation, HigherTriggerThresholdsBreedFewerUpperLayers) {
  const SurfaceMesh torus = shapes::torus(1.0, 0.3, 96, 32);
  SeawaterSettings paper = two_currents(30);
  paper.trigger_deviations = paper.pit_trigger_deviations = paper.crack_trigger_deviations = 1.0;
  const SeawaterResult loose = run(torus, paper);
  const SeawaterResult strict = run(torus, two_currents(30));  // defaults: 1.5, 2.5, 2
  const auto& a = loose.history.back().rusted;
  const auto& b = strict.history.back().rusted;
  EXPECT_GT(a[4], b[4]);  // pits
  EXPECT_GT(a[5], b[5]);  // cracks
  EXPECT_GT(a[2] + a[3], b[2] + b[3]);  // blisters and deposits
  // Sparse by default: pits on under 4% of the oxide nodes.
  EXPECT_LT(b[4] * 25, b[0] + b[1]);
}

TEST(SeawaterSimulation, SeedsByIndexStillRun) {
  const SurfaceMesh torus = shapes::torus(1.0, 0.3, 64, 24);
  SeawaterSettings s = two_currents(10);
  s.seeds_by_position = false;
  const SeawaterResult r = run(torus, s);
  EXPECT_GT(r.history.back().rusted[0] + r.history.back().rusted[1], 0u);
}

TEST(SeawaterSimulation, MoreSeedsThanSeedCubesTakesTheRestUniformly) {
  // One cube holds the whole mesh (huge seed cells, or far isolated vertices stretching the
  // bounding box): the first seed comes from it, the others from the uniform fallback, which
  // used to refuse the already chosen nodes' marker as a non-finite tendency (found by the
  // bad-input suite, tests/python/test_bad_input.py).
  const SurfaceMesh plane = shapes::plane(1.0, 8);
  SeawaterSettings s = two_currents(6);
  s.fields.accessibility_rays = 4;
  s.fields.current_samples = 4;
  s.spacing = 0.05;
  s.seed_count = 6;
  s.seed_cell_spacings = 1e6;
  const SeawaterResult r = run(plane, s);
  ASSERT_EQ(r.history.size(), 6u);
  EXPECT_GT(oxide_vertices(r), 0u);

  // An isolated vertex far away, being on no triangle, stays clean instead of taking the rust of
  // the nearest node.
  std::vector<Vec3> positions = plane.positions();
  positions.push_back({50, 50, 50});
  const SurfaceMesh with_isolated(positions, plane.triangles());
  s = two_currents(6);
  s.seed_count = 4;
  s.spacing = 0.05;
  const SeawaterResult isolated = run(with_isolated, s);
  EXPECT_EQ(isolated.age.back(), -1.0f);
  EXPECT_EQ(isolated.layer[0].back() + isolated.layer[1].back(), 0.0f);
  EXPECT_GT(oxide_vertices(isolated), 0u);
}

TEST(SeawaterSimulation, RefusesAbsurdSettings) {
  const SurfaceMesh torus = shapes::torus(1.0, 0.3, 32, 12);
  SeawaterSettings s = two_currents(5);
  s.iterations = -1;
  EXPECT_THROW(run(torus, s), InvalidInput);
  s = two_currents(5);
  s.steady_current = 2;  // only two currents
  EXPECT_THROW(run(torus, s), InvalidInput);
  s = two_currents(5);
  s.feedback_strength = -1;
  EXPECT_THROW(run(torus, s), InvalidInput);
  s = two_currents(5);
  s.seed_cell_spacings = 0.5;
  EXPECT_THROW(run(torus, s), InvalidInput);
  s = two_currents(5);
  s.pit_trigger_deviations = std::numeric_limits<double>::infinity();
  EXPECT_THROW(run(torus, s), InvalidInput);
  // A spacing far beyond the mesh leaves no graph nodes: said so, not as an internal error.
  s = two_currents(5);
  s.spacing = 1e9;
  try {
    run(torus, s);
    FAIL() << "a graph without nodes accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("too coarse"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace corrode
