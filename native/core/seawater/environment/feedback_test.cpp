#include "core/seawater/environment/feedback.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/mesh/shape_generators.h"
#include "core/seawater/environment/surface_graph.h"
#include "core/util/errors.h"

namespace corrode {
namespace {

// 2 m plane, 40 x 40 cells of 5 cm.
SurfaceMesh grid() { return shapes::plane(2.0, 40); }

std::uint32_t vertex_nearest(const SurfaceMesh& mesh, const Vec3& p) {
  std::uint32_t best = 0;
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
    if (length(mesh.position(v) - p) < length(mesh.position(best) - p))
      best = static_cast<std::uint32_t>(v);
  return best;
}

TEST(Feedback, FalloffIsSmoothAndBounded) {
  EXPECT_DOUBLE_EQ(feedback_falloff(0.0), 1.0);
  EXPECT_DOUBLE_EQ(feedback_falloff(1.0), 0.0);
  EXPECT_DOUBLE_EQ(feedback_falloff(2.0), 0.0);
  for (double x = 0.0; x < 1.0; x += 0.01) EXPECT_GT(feedback_falloff(x), feedback_falloff(x + 0.01));
}

TEST(Feedback, NewRustyVertexDropsByExactlyTheStrength) {
  const auto mesh = grid();
  auto fb = TendencyFeedback::for_mesh(mesh, FeedbackSettings::uniform(0.25, 0.3));
  const std::uint32_t p = vertex_nearest(mesh, {0, 0, 0});
  const std::vector<RustEvent> step = {{p, RustType::Hematite}};
  fb.apply(step);
  EXPECT_DOUBLE_EQ(fb.reduction(RustType::Hematite, p), 0.25);
  // Only the rust's own type is touched.
  EXPECT_DOUBLE_EQ(fb.reduction(RustType::Magnetite, p), 0.0);
  EXPECT_TRUE(fb.reduction(RustType::Magnetite).empty());  // no row before its first rust
  EXPECT_EQ(fb.reduction(RustType::Hematite).size(), mesh.vertex_count());
  std::vector<float> t(mesh.vertex_count(), 0.75f);
  fb.lower(RustType::Hematite, t);
  EXPECT_FLOAT_EQ(t[p], 0.5f);
  std::vector<float> untouched(mesh.vertex_count(), 0.75f);
  fb.lower(RustType::Magnetite, untouched);
  EXPECT_EQ(untouched, std::vector<float>(mesh.vertex_count(), 0.75f));
  fb.reset();
  EXPECT_TRUE(fb.reduction(RustType::Hematite).empty());
}

TEST(Feedback, FallsOffWithDistanceAndVanishesBeyondTheRadius) {
  const auto mesh = grid();
  const double radius = 0.32;
  auto fb = TendencyFeedback::for_mesh(mesh, FeedbackSettings::uniform(0.2, radius));
  const std::uint32_t p = vertex_nearest(mesh, {0, 0, 0});
  const std::vector<RustEvent> step = {{p, RustType::Pit}};
  fb.apply(step);
  // Along +x the graph distance equals the Euclidean one: strictly decreasing up to the radius.
  double previous = fb.reduction(RustType::Pit, p);
  for (int i = 1; i <= 10; ++i) {
    const double x = 0.05 * i;
    const double r = fb.reduction(RustType::Pit, vertex_nearest(mesh, {x, 0, 0}));
    if (x < radius) {
      EXPECT_LT(r, previous) << "x = " << x;
      EXPECT_NEAR(r, 0.2 * feedback_falloff(x / radius), 1e-12);
      EXPECT_GT(r, 0.0);
    } else {
      EXPECT_EQ(r, 0.0) << "x = " << x;
    }
    previous = r;
  }
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
    if (length(mesh.position(v) - mesh.position(p)) >= radius) {
      EXPECT_EQ(fb.reduction(RustType::Pit, v), 0.0);
    }
}

TEST(Feedback, TwoRustsAddAndOrderDoesNotMatter) {
  const auto mesh = grid();
  const auto settings = FeedbackSettings::uniform(0.1, 0.4);
  const std::uint32_t a = vertex_nearest(mesh, {0, 0, 0});
  const std::uint32_t b = vertex_nearest(mesh, {0.1, 0.05, 0});
  const std::uint32_t c = vertex_nearest(mesh, {-0.3, 0.2, 0});
  auto only_a = TendencyFeedback::for_mesh(mesh, settings);
  auto only_b = TendencyFeedback::for_mesh(mesh, settings);
  auto both = TendencyFeedback::for_mesh(mesh, settings);
  only_a.apply(std::vector<RustEvent>{{a, RustType::Deposit}});
  only_b.apply(std::vector<RustEvent>{{b, RustType::Deposit}});
  both.apply(std::vector<RustEvent>{{a, RustType::Deposit}, {b, RustType::Deposit}});
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
    EXPECT_NEAR(both.reduction(RustType::Deposit, v),
                only_a.reduction(RustType::Deposit, v) + only_b.reduction(RustType::Deposit, v),
                1e-15);
  EXPECT_GT(both.reduction(RustType::Deposit, a), 0.1);  // a also lies in b's neighbourhood

  std::vector<RustEvent> events = {{a, RustType::Deposit}, {c, RustType::Crack},
                                   {b, RustType::Deposit}, {c, RustType::Deposit},
                                   {a, RustType::Crack}};
  auto forward = TendencyFeedback::for_mesh(mesh, settings);
  forward.apply(events);
  std::reverse(events.begin(), events.end());
  std::swap(events[1], events[3]);
  auto shuffled = TendencyFeedback::for_mesh(mesh, settings);
  shuffled.apply(events);
  for (const RustType t : {RustType::Deposit, RustType::Crack})
    EXPECT_TRUE(std::ranges::equal(forward.reduction(t), shuffled.reduction(t)));  // bit-identical
}

TEST(Feedback, AccumulatesOverSteps) {
  const auto mesh = grid();
  auto fb = TendencyFeedback::for_mesh(mesh, FeedbackSettings::uniform(0.1, 0.2));
  const std::uint32_t p = vertex_nearest(mesh, {0, 0, 0});
  fb.apply(std::vector<RustEvent>{{p, RustType::Blister}});
  fb.apply(std::vector<RustEvent>{{p, RustType::Blister}});
  EXPECT_DOUBLE_EQ(fb.reduction(RustType::Blister, p), 0.2);
  fb.reset();
  EXPECT_EQ(fb.reduction(RustType::Blister, p), 0.0);
}

TEST(Feedback, StrongerStrengthReducesMore) {
  const auto mesh = grid();
  auto settings = FeedbackSettings::uniform(0.05, 0.3);
  settings.strength[static_cast<std::size_t>(RustType::Hematite) - 1] = 0.15;
  auto fb = TendencyFeedback::for_mesh(mesh, settings);
  const std::uint32_t p = vertex_nearest(mesh, {0, 0, 0});
  fb.apply(std::vector<RustEvent>{{p, RustType::Magnetite}, {p, RustType::Hematite}});
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    const double weak = fb.reduction(RustType::Magnetite, v);
    const double strong = fb.reduction(RustType::Hematite, v);
    if (weak > 0) {
      EXPECT_GT(strong, weak);
    }
    EXPECT_NEAR(strong, 3 * weak, 1e-15);
  }
}

TEST(Feedback, DistancesRunAlongTheGraphNotThroughSpace) {
  // Two disjoint nodes 1 mm apart (the two faces of a thin plate): no path, no reduction.
  const std::vector<Vec3> positions = {{0, 0, 0}, {0.1, 0, 0}, {0, 0, 0.001}, {0.1, 0, 0.001}};
  const std::vector<std::size_t> start = {0, 1, 2, 3, 4};
  const std::vector<std::uint32_t> index = {1, 0, 3, 2};
  TendencyFeedback fb(positions, start, index, FeedbackSettings::uniform(0.1, 0.5));
  fb.apply(std::vector<RustEvent>{{0, RustType::Magnetite}});
  EXPECT_GT(fb.reduction(RustType::Magnetite, 1), 0.0);
  EXPECT_EQ(fb.reduction(RustType::Magnetite, 2), 0.0);
  EXPECT_EQ(fb.reduction(RustType::Magnetite, 3), 0.0);
}

TEST(Feedback, RunsOnASurfaceGraph) {
  SurfaceGraphSettings gs;
  gs.spacing = 0.05;
  const SurfaceGraph g(shapes::torus(1.0, 0.3, 96, 32), gs);
  TendencyFeedback fb(g.positions(), g.neighbour_start(), g.neighbour_index(),
                      FeedbackSettings::uniform(0.1, 3 * g.spacing()));
  fb.apply(std::vector<RustEvent>{{0, RustType::Magnetite}});
  EXPECT_DOUBLE_EQ(fb.reduction(RustType::Magnetite, 0), 0.1);
  ASSERT_FALSE(g.neighbours(0).empty());
  for (const auto j : g.neighbours(0)) {
    EXPECT_GT(fb.reduction(RustType::Magnetite, j), 0.0);
    EXPECT_LT(fb.reduction(RustType::Magnetite, j), 0.1);
  }
}

TEST(Feedback, RefusesBadInput) {
  const auto mesh = grid();
  EXPECT_THROW(TendencyFeedback::for_mesh(mesh, FeedbackSettings{}), InvalidInput);  // no radius
  EXPECT_THROW(TendencyFeedback::for_mesh(mesh, FeedbackSettings::uniform(-1, 0.1)), InvalidInput);
  auto fb = TendencyFeedback::for_mesh(mesh, FeedbackSettings::uniform(0.1, 0.1));
  const auto n = static_cast<std::uint32_t>(mesh.vertex_count());
  EXPECT_THROW(fb.apply(std::vector<RustEvent>{{n, RustType::Pit}}), InvalidInput);
  std::vector<float> short_row(3, 0.f);
  EXPECT_THROW(fb.lower(RustType::Pit, short_row), InvalidInput);
  const std::vector<Vec3> positions = {{0, 0, 0}};
  EXPECT_THROW(TendencyFeedback(positions, std::vector<std::size_t>{0, 1},
                                std::vector<std::uint32_t>{5}, FeedbackSettings::uniform(0.1, 1)),
               InvalidInput);
}

}  // namespace
}  // namespace corrode
