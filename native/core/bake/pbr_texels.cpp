#include "core/bake/pbr_texels.h"

#include <algorithm>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

#include "core/util/errors.h"
#include "core/util/parallel.h"

namespace corrode {

namespace {

// Where one named layer comes from: a per-vertex field or a per-texel map (or neither).
struct LayerSource {
  const float* vertex = nullptr;
  std::optional<TexelMapSampler> texel;
  bool present() const { return vertex || texel; }
};

// The layers layers_to_brdf reads, then those the height, opacity and age come from.
constexpr std::size_t kBrdfLayerCount = kConstituentCount + 3;
enum Extra : std::size_t { kBlister = kBrdfLayerCount, kLoss, kHole, kAge, kLayerSlots };

std::string_view slot_name(std::size_t slot) {
  static constexpr std::string_view extra[] = {"deposit", "pit", "crack", "blister", "loss", "hole", "age"};
  return slot < kConstituentCount ? kConstituentNames[slot] : extra[slot - kConstituentCount];
}

}  // namespace

PbrTexels evaluate_pbr_texels(const SurfaceMesh& mesh, const TexelCoverage& coverage, const TexelGeometry& geometry,
                              const PbrLayers& layers, const BoundaryDetailSettings& detail,
                              const AppearanceSettings& appearance, Progress::Span progress) {
  const int w = coverage.width, h = coverage.height;
  const std::size_t n = mesh.vertex_count();
  std::array<LayerSource, kLayerSlots> source;
  for (const NamedField& f : layers.vertex) {
    if (f.values.size() != n) throw InvalidInput("layer '" + f.name + "' must have one value per vertex");
    for (std::size_t s = 0; s < kLayerSlots; ++s)
      if (f.name == slot_name(s)) source[s].vertex = f.values.data();
  }
  std::vector<TexelMapSampler> texel_samplers;  // every texel layer, for the rust test
  texel_samplers.reserve(layers.texel.size());
  for (const TexelLayer& t : layers.texel) {
    texel_samplers.emplace_back(t, layers.texel_coverage, w, h);
    for (std::size_t s = 0; s < kLayerSlots; ++s)
      if (t.name == slot_name(s)) source[s].texel.emplace(t, layers.texel_coverage, w, h);
  }
  const bool vertex_age = source[kAge].vertex != nullptr, texel_age = source[kAge].texel.has_value();

  // Rusted corners (seed 000 sect. 6: the rust constituent is determined on the triangle's vertices).
  std::vector<std::uint8_t> rusted(n, 0);
  if (vertex_age) {
    for (std::size_t v = 0; v < n; ++v) rusted[v] = source[kAge].vertex[v] >= 0;
  } else {
    for (const NamedField& f : layers.vertex)
      for (std::size_t v = 0; v < n; ++v) rusted[v] = rusted[v] || f.values[v] > 0;
  }
  const bool vertex_sources = !layers.vertex.empty();
  const bool interior_noise = interior_needs_edge_noise(detail) && detail.edge_noise > 0;
  const NoiseTextureSettings edge_noise = edge_noise_texture(detail), scale_noise = scale_noise_texture(detail);

  const std::size_t texels = coverage.triangle.size();
  PbrTexels out;
  for (FloatPlane* plane : {&out.base_color[0], &out.base_color[1], &out.base_color[2], &out.roughness, &out.metallic,
                            &out.height, &out.opacity, &out.age, &out.rust})
    plane->resize(texels);  // every texel is written below
  out.has_age = vertex_age || texel_age;
  // Per row, merged in row order afterwards: the counts and the height range without another
  // pass over every texel.
  struct RowTotals {
    std::size_t covered = 0, rust = 0;
    double height_min = std::numeric_limits<double>::infinity(), height_max = -std::numeric_limits<double>::infinity();
  };
  std::vector<RowTotals> row_totals(static_cast<std::size_t>(h));

  parallel_for_reporting(static_cast<std::size_t>(h), progress, [&](std::size_t row) {
    const int y = static_cast<int>(row);
    std::array<std::vector<float>, kLayerSlots> value;
    for (std::size_t s = 0; s < kLayerSlots; ++s)
      if (source[s].present()) value[s].assign(static_cast<std::size_t>(w), 0.f);
    std::vector<double> bump(static_cast<std::size_t>(w), 0.0);
    NoiseTexture edge_texture(edge_noise), scale_texture(scale_noise);  // along the row: cached cells
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      const std::int32_t t = coverage.triangle[i];
      out.rust[i] = 0.f;
      if (t < 0) continue;
      const float* bary = &coverage.barycentric[3 * i];
      const Triangle& tri = mesh.triangle(static_cast<std::size_t>(t));
      std::optional<Vec3> position;
      const auto at = [&] {
        if (!position) position = geometry.position(t, bary);
        return *position;
      };
      // The vertices' boundary: coverage by rusted corners, perturbed by noise (f > 0: rust).
      bool vertex_rust = false;
      double f = 0, c = 0;
      if (vertex_sources) {
        for (std::size_t k = 0; k < 3; ++k) c += rusted[tri[k]] ? bary[k] : 0.f;
        if (c > 0) {
          const bool needs_noise = detail.edge_noise > 0 && (c < 1 || interior_noise);
          f = needs_noise ? boundary_value(c, edge_texture.fac(at()), detail.edge_noise)
                          : boundary_value(c, 0.5, detail.edge_noise);
          vertex_rust = f > 0;
        }
      }
      bool texel_rust = false;
      for (std::size_t s = 0; s < kLayerSlots; ++s) {
        if (!source[s].present()) continue;
        if (source[s].vertex) {
          double sum = 0;
          if (vertex_rust)
            for (std::size_t k = 0; k < 3; ++k)
              if (rusted[tri[k]]) sum += static_cast<double>(bary[k]) * source[s].vertex[tri[k]];
          value[s][static_cast<std::size_t>(x)] = vertex_rust ? static_cast<float>(sum / c) : (s == kAge ? -1.f : 0.f);
        } else {
          value[s][static_cast<std::size_t>(x)] = source[s].texel->at(x, y);
        }
      }
      if (texel_age) {
        texel_rust = value[kAge][static_cast<std::size_t>(x)] >= 0;
      } else {
        for (const TexelMapSampler& sampler : texel_samplers)
          if (sampler.at(x, y) > 0) {
            texel_rust = true;
            break;
          }
      }
      const bool rust = vertex_rust || texel_rust;
      if (!rust)  // bare metal: no layer at all, whatever a resampled map blends in at its edge
        for (std::size_t s = 0; s < kLayerSlots; ++s)
          if (source[s].texel) value[s][static_cast<std::size_t>(x)] = s == kAge ? -1.f : 0.f;
      double b = vertex_rust ? edge_bump_height(f, detail) : 0.0;
      if (rust && detail.scale_bump != 0) b += detail.scale_bump * (scale_texture.fac(at()) - 0.5);
      bump[static_cast<std::size_t>(x)] = b;
      out.rust[i] = rust ? 1.f : 0.f;
    }
    // Texels as the "vertices" of layers_to_brdf.
    RustLayers brdf_layers;
    for (std::size_t s = 0; s < kConstituentCount; ++s) brdf_layers.constituent[s] = value[s];
    brdf_layers.deposit = value[kConstituentCount];
    brdf_layers.pit = value[kConstituentCount + 1];
    brdf_layers.crack = value[kConstituentCount + 2];
    const BrdfParameters brdf = layers_to_brdf(brdf_layers, static_cast<std::size_t>(w), appearance);
    const auto get = [&](std::size_t s, int x) {
      return value[s].empty() ? 0.0 : static_cast<double>(value[s][static_cast<std::size_t>(x)]);
    };
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      if (coverage.triangle[i] < 0) {  // off the islands: 0, age -1 (until the margin padding)
        for (FloatPlane* plane : {&out.base_color[0], &out.base_color[1], &out.base_color[2], &out.roughness,
                                  &out.metallic, &out.height, &out.opacity})
          (*plane)[i] = 0.f;
        out.age[i] = -1.f;
        continue;
      }
      const std::size_t xs = static_cast<std::size_t>(x);
      for (std::size_t k = 0; k < 3; ++k) out.base_color[k][i] = brdf.color[3 * xs + k];
      out.roughness[i] = brdf.roughness[xs];
      out.metallic[i] = brdf.metallic[xs];
      const double pit = std::max(std::clamp(get(kConstituentCount + 1, x), 0.0, 1.0),
                                  std::clamp(get(kConstituentCount + 2, x), 0.0, 1.0));
      out.height[i] = static_cast<float>(get(kBlister, x) - get(kLoss, x) - detail.pit_depth * pit + bump[xs]);
      const double hole = std::clamp(get(kHole, x), 0.0, 1.0);
      out.opacity[i] = hole >= 0.5 ? 0.f : static_cast<float>(1.0 - hole);
      out.age[i] = out.has_age && out.rust[i] > 0 ? static_cast<float>(get(kAge, x)) : -1.f;
      RowTotals& totals = row_totals[row];
      ++totals.covered;
      totals.rust += out.rust[i] > 0;
      totals.height_min = std::min(totals.height_min, static_cast<double>(out.height[i]));
      totals.height_max = std::max(totals.height_max, static_cast<double>(out.height[i]));
    }
  });
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const RowTotals& totals : row_totals) {
    out.covered_texels += totals.covered;
    out.rust_texels += totals.rust;
    lo = std::min(lo, totals.height_min);
    hi = std::max(hi, totals.height_max);
  }
  if (lo <= hi) {
    out.height_min = lo;
    out.height_max = hi;
  }
  return out;
}

}  // namespace corrode
