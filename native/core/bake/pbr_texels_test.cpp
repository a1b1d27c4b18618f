#include "core/bake/pbr_texels.h"

#include <gtest/gtest.h>

#include "core/atmospheric/surface/uv_test_meshes.h"

namespace corrode {
namespace {

// A 1 m plane on a 4 x 4 grid filling the UV square, rusted where x < 0.5 (vertex columns 0..1).
struct HalfRusted {
  uv_test::UvMesh plane = uv_test::uv_plane(1.0, 4);
  std::vector<float> age, hematite, blister;
  HalfRusted() {
    for (const Vec3& p : plane.mesh.positions()) {
      const bool rusted = p.x < 0.3;
      age.push_back(rusted ? 1.f : -1.f);
      hematite.push_back(rusted ? 1.f : 0.f);
      blister.push_back(rusted ? 1e-4f : 0.f);
    }
  }
};

PbrTexels evaluate(const HalfRusted& s, const BoundaryDetailSettings& detail, int res = 32) {
  Progress progress;
  const TexelCoverage coverage = rasterize_uvs(s.plane.mesh, s.plane.uvs, res, res, Progress::Span(progress, 0, 1, "r"));
  const CornerFrames frames = corner_frames(s.plane.mesh, s.plane.uvs, {}, {});
  const TexelGeometry geometry(s.plane.mesh, s.plane.uvs, frames);
  PbrLayers layers;
  layers.vertex = {{"age", s.age}, {"hematite", s.hematite}, {"blister", s.blister}};
  return evaluate_pbr_texels(s.plane.mesh, coverage, geometry, layers,
                             resolve_boundary_detail(detail, s.plane.mesh.bounding_diagonal()), AppearanceSettings{},
                             Progress::Span(progress, 0, 1, "d"));
}

TEST(PbrTexels, WithoutNoiseTheBoundaryIsAtHalfCoverageAndRustKeepsItsColourUpToIt) {
  const HalfRusted s;
  BoundaryDetailSettings detail;
  detail.edge_noise = 0;
  detail.edge_bump = 0;
  detail.scale_bump = 0;
  const PbrTexels t = evaluate(s, detail);
  // Rusted vertices at x <= 0.25, clean from 0.5: coverage falls from 1 to 0 over (0.25, 0.5),
  // half at x = 0.375 (texel 12 of 32).
  const int row = 16 * 32;
  EXPECT_EQ(t.rust[row + 11], 1.f);
  EXPECT_EQ(t.rust[row + 12], 0.f);
  // Rust-only means: hematite 1 right up to the edge, so the colour there equals the interior's.
  EXPECT_EQ(t.base_color[0][row + 11], t.base_color[0][row + 2]);
  EXPECT_EQ(t.height[row + 11], 1e-4f);
  EXPECT_EQ(t.height[row + 12], 0.f);
  EXPECT_GT(t.base_color[0][row + 2], t.base_color[2][row + 2] * 1.5f);  // rust red
  EXPECT_GT(t.roughness[row + 2], t.roughness[row + 20]);
  EXPECT_LT(t.metallic[row + 2], t.metallic[row + 20]);
  EXPECT_EQ(t.age[row + 11], 1.f);
  EXPECT_EQ(t.age[row + 12], -1.f);
  EXPECT_TRUE(t.has_age);
}

TEST(PbrTexels, NoiseMakesTheEdgeIrregularAndTheRidgeAndScalesBumpTheRust) {
  const HalfRusted s;
  BoundaryDetailSettings plain;
  plain.edge_noise = 0;
  plain.edge_bump = 0;
  plain.scale_bump = 0;
  BoundaryDetailSettings noisy;
  noisy.edge_noise = 1;
  noisy.noise_scale = 20;
  const PbrTexels a = evaluate(s, plain, 64), b = evaluate(s, noisy, 64);
  int changed = 0;
  double bumped = 0;
  for (std::size_t i = 0; i < a.rust.size(); ++i) {
    changed += a.rust[i] != b.rust[i];
    if (b.rust[i] > 0) bumped = std::max(bumped, std::fabs(static_cast<double>(b.height[i]) - 1e-4));
  }
  EXPECT_GT(changed, 20);       // the boundary moved
  EXPECT_GT(bumped, 1e-6);      // ridge and scales
  EXPECT_LT(bumped, 40e-6);     // within H_e + H_s / 2
  const PbrTexels again = evaluate(s, noisy, 64);
  EXPECT_EQ(again.height, b.height);
}

}  // namespace
}  // namespace corrode
