#include "core/bake/pbr_texels.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/atmospheric/surface/uv_test_meshes.h"

namespace corrode {
namespace {

// A 0.2 m plane on a 40 x 40 grid filling the UV square, rusted where x < 0.1 m: 10 years of
// mature rust, 0.15 mm of steel lost.
struct HalfRusted {
  uv_test::UvMesh plane = uv_test::uv_plane(0.2, 40);
  std::vector<float> age, goethite, magnetite, loss;
  HalfRusted() {
    for (const Vec3& p : plane.mesh.positions()) {
      const bool rusted = p.x < 0.1;
      age.push_back(rusted ? 10.f : -1.f);
      goethite.push_back(rusted ? 0.8f : 0.f);
      magnetite.push_back(rusted ? 0.2f : 0.f);
      loss.push_back(rusted ? 1.5e-4f : 0.f);
    }
  }
};

PbrTexels evaluate(const uv_test::UvMesh& plane, const PbrLayers& layers, int res, const LookSettings& look = {}) {
  Progress progress;
  const TexelCoverage coverage = rasterize_uvs(plane.mesh, plane.uvs, res, res, Progress::Span(progress, 0, 1, "r"));
  const CornerFrames frames = corner_frames(plane.mesh, plane.uvs, {}, {});
  const TexelGeometry geometry(plane.mesh, plane.uvs, frames);
  return evaluate_pbr_texels(plane.mesh, coverage, geometry, layers, look, Progress::Span(progress, 0, 1, "d"));
}

PbrTexels evaluate(const HalfRusted& s, int res) {
  PbrLayers layers;
  layers.vertex = {{"age", s.age}, {"goethite", s.goethite}, {"magnetite", s.magnetite}, {"loss", s.loss}};
  return evaluate(s.plane, layers, res);
}

double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size()); }
double deviation(const std::vector<double>& v) {
  const double m = mean(v);
  double sum = 0;
  for (double x : v) sum += (x - m) * (x - m);
  return std::sqrt(sum / static_cast<double>(v.size()));
}

TEST(PbrTexels, RustIsAMatteCrustStandingProudOfWeatheredSteel) {
  const HalfRusted s;
  const int res = 256;
  const PbrTexels t = evaluate(s, res);
  std::vector<double> rust_height, rust_roughness, rust_lightness, steel_roughness, rust_metallic;
  for (int y = 0; y < res; ++y)
    for (int x = 0; x < res; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * res + x;
      const double u = (x + 0.5) / res;
      if (u < 0.4 && t.rust[i] > 0) {  // well inside the rust (the front is at u = 0.5)
        rust_height.push_back(t.height[i]);
        rust_roughness.push_back(t.roughness[i]);
        rust_metallic.push_back(t.metallic[i]);
        rust_lightness.push_back(0.2126 * t.base_color[0][i] + 0.7152 * t.base_color[1][i] + 0.0722 * t.base_color[2][i]);
      } else if (u > 0.65) {
        EXPECT_EQ(t.rust[i], 0.f);
        steel_roughness.push_back(t.roughness[i]);
      }
    }
  ASSERT_GT(rust_height.size(), 1000u);
  // The layer is several times the metal lost: its top stands well above the original surface.
  EXPECT_GT(mean(rust_height), 1.5e-4);
  EXPECT_LT(mean(rust_height), 1.5e-3);
  // Matte, varying rust (rust-look.md: 0.75-0.95, about +-0.08); no metal under a thick crust.
  EXPECT_GT(mean(rust_roughness), 0.78);
  EXPECT_LT(mean(rust_roughness), 0.93);
  EXPECT_GT(deviation(rust_roughness), 0.01);
  EXPECT_LT(mean(rust_metallic), 0.05);
  // Colour varies inside the rust, by more than a few per cent of its mean.
  EXPECT_GT(deviation(rust_lightness) / mean(rust_lightness), 0.05);
  // Ten years' rust is dark brown: sRGB (60-100, 35-55, 25-40) by photographs; linear R < 0.15.
  EXPECT_LT(mean(rust_lightness), 0.08);
  // Weathered steel, not a mirror (0.35-0.6).
  EXPECT_GT(mean(steel_roughness), 0.35);
  EXPECT_LT(mean(steel_roughness), 0.6);
}

TEST(PbrTexels, TheFrontWandersAtPhysicalLengthsNotAlongTriangles) {
  const HalfRusted s;
  const int res = 256;
  const PbrTexels t = evaluate(s, res);
  // Per row, where the rust ends: the front wanders by millimetres around x = 0.1 m, though the
  // rusted vertices end on a straight grid line.
  std::vector<double> ends;
  for (int y = 0; y < res; ++y) {
    int last = -1;
    for (int x = 0; x < res; ++x)
      if (t.rust[static_cast<std::size_t>(y) * res + x] > 0 && x < res * 0.62) last = x;
    ends.push_back((last + 0.5) / res * 0.2);
  }
  EXPECT_NEAR(mean(ends), 0.0975, 0.002);  // halfway from the last rusted column (0.095 m) to the next
  EXPECT_GT(deviation(ends), 0.0008);       // wanders by about a millimetre or more
  EXPECT_LT(deviation(ends), 0.006);
}

TEST(PbrTexels, TheSameOnAnyThreadCountAndTwice) {
  const HalfRusted s;
  PbrTexels one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = evaluate(s, 96);
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = evaluate(s, 96);
  }
  EXPECT_EQ(one.height, two.height);
  EXPECT_EQ(one.base_color[0], two.base_color[0]);
  EXPECT_EQ(one.roughness, two.roughness);
}

TEST(PbrTexels, HolesFromThroughMapsHaveTheirSizeAtAnyResolution) {
  // A 0.1 m plane, rusted all over, eaten through in a disc of 20 mm radius: a 32^2 map.
  const uv_test::UvMesh plane = uv_test::uv_plane(0.1, 8);
  const int n = 32;
  std::vector<float> through(n * n), age(n * n, 5.f), front(n * n, 0.02f), loss(n * n);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double px = (x + 0.5) / n * 0.1 - 0.05, py = (y + 0.5) / n * 0.1 - 0.05;
      const double r = std::hypot(px, py);
      through[static_cast<std::size_t>(y) * n + x] = static_cast<float>(std::clamp(1.0 - (r - 0.018) / 0.008, 0.0, 1.0));
      loss[static_cast<std::size_t>(y) * n + x] = through[static_cast<std::size_t>(y) * n + x] * 5e-4f;
    }
  const std::vector<TexelLayer> texel = {{"through", n, n, through}, {"age", n, n, age}, {"front", n, n, front},
                                         {"loss", n, n, loss}};
  PbrLayers layers;
  layers.texel = texel;
  double area[2];
  for (int k = 0; k < 2; ++k) {
    const int res = k == 0 ? 128 : 256;
    const PbrTexels t = evaluate(plane, layers, res);
    std::size_t open = 0;
    for (float o : t.opacity) open += o < 0.5f;
    area[k] = static_cast<double>(open) / (static_cast<double>(res) * res) * 0.01;  // m^2
  }
  // Through above 1/2 within a radius of about 22 mm: 1.5e-3 m^2, the same at both resolutions.
  EXPECT_NEAR(area[0], M_PI * 0.022 * 0.022, 2e-4);
  EXPECT_NEAR(area[1], area[0], 0.03 * area[0]);
}

TEST(PbrTexels, SteelConditionAndReliefAreTheArtistsToSet) {
  const HalfRusted s;
  PbrLayers layers;
  layers.vertex = {{"age", s.age}, {"goethite", s.goethite}, {"magnetite", s.magnetite}, {"loss", s.loss}};
  LookSettings mill;
  mill.steel = SteelCondition::MillScale;
  LookSettings flat;
  flat.relief = 0;
  const PbrTexels plain = evaluate(s.plane, layers, 64), scale = evaluate(s.plane, layers, 64, mill),
                  smooth = evaluate(s.plane, layers, 64, flat);
  const std::size_t steel = 40 * 64 + 60;  // a clean texel
  EXPECT_GT(plain.base_color[0][steel], 3 * scale.base_color[0][steel]);  // blue-black mill scale
  EXPECT_GT(scale.roughness[steel], plain.roughness[steel]);
  double relief_plain = 0, relief_flat = 0;
  for (std::size_t i = 0; i < plain.height.size(); ++i)
    if (plain.rust[i] > 0) {
      relief_plain = std::max(relief_plain, static_cast<double>(plain.height[i]));
      relief_flat = std::max(relief_flat, static_cast<double>(smooth.height[i]));
    }
  EXPECT_GT(relief_plain, relief_flat);
}

}  // namespace
}  // namespace corrode
