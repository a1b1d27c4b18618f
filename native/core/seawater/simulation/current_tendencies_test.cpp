// CurrentTendencies: the per-vertex form gives exactly the per-node form's values, under every
// current and in any order of asking, and the smaller form is the one chosen.
#include "core/seawater/simulation/current_tendencies.h"

#include <gtest/gtest.h>

#include "core/mesh/shape_generators.h"
#include "core/util/errors.h"
#include "core/util/progress.h"

namespace corrode {
namespace {

EnvironmentFields fields_of(const SurfaceMesh& mesh) {
  FieldSettings s;
  s.currents = {{{1, 0, -0.2}, 1.0, 15.0}, {{0, 1, -0.2}, 0.8, 15.0}, {{-1, -1, 0.1}, 0.5, 25.0}};
  s.seed = 5;
  Progress progress;
  return compute_environment_fields(mesh, {}, s, progress);
}

TEST(CurrentTendencies, BothFormsGiveTheSameBits) {
  const SurfaceMesh mesh = shapes::torus(1.0, 0.35, 40, 20);
  const SurfaceGraph graph(mesh);
  const EnvironmentFields fields = fields_of(mesh);
  CurrentTendencies per_node(mesh, graph, fields, table2_weights(), CurrentTendencies::Form::PerNode);
  CurrentTendencies per_vertex(mesh, graph, fields, table2_weights(), CurrentTendencies::Form::PerVertex);
  EXPECT_FALSE(per_node.per_vertex());
  EXPECT_TRUE(per_vertex.per_vertex());
  ASSERT_EQ(per_node.current_count(), 3u);
  ASSERT_EQ(per_vertex.current_count(), 3u);
  // The rows are reused from one call to the next, as the seawater run does.
  CurrentTendencies::TypeArrays want, got;
  for (std::size_t current : {0, 2, 2, 1, 0}) {
    per_node.write(current, want);
    per_vertex.write(current, got);
    for (std::size_t t = 0; t < kRustTypeCount; ++t) {
      ASSERT_EQ(got[t].size(), graph.node_count());
      EXPECT_EQ(got[t], want[t]) << "current " << current << " type " << t + 1;
    }
  }
  // The currents differ, so rows left from another current would show.
  CurrentTendencies::TypeArrays first, second;
  per_node.write(0, first);
  per_node.write(1, second);
  EXPECT_NE(first[0], second[0]);
  EXPECT_THROW(per_vertex.write(3, got), InvalidInput);
}

TEST(CurrentTendencies, PicksPerVertexOnlyForACoarseMesh) {
  // The graph's spacing follows the object's size: a coarse torus has far fewer vertices than
  // nodes, a fine one more.
  const SurfaceMesh coarse = shapes::torus(1.0, 0.35, 40, 20);
  const SurfaceMesh fine = shapes::torus(1.0, 0.35, 400, 140);
  const SurfaceGraph coarse_graph(coarse), fine_graph(fine);
  ASSERT_LT(coarse.vertex_count(), coarse_graph.node_count());
  ASSERT_GT(fine.vertex_count(), fine_graph.node_count());
  EXPECT_TRUE(CurrentTendencies(coarse, coarse_graph, fields_of(coarse), table2_weights()).per_vertex());
  EXPECT_FALSE(CurrentTendencies(fine, fine_graph, fields_of(fine), table2_weights()).per_vertex());
}

}  // namespace
}  // namespace corrode
