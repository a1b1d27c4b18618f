// The PBR values of every covered texel from the rust layers (the "detail + BRDF" stage of a
// bake): the boundary detail of seed 000 sect. 6 (boundary_detail.h) decides rust or bare metal
// and gives the layers and bumps, layers_to_brdf (core/appearance/rust_brdf.h) turns layers into
// colour, roughness and metallic with texels taken as its "vertices".
//
// Layers come per vertex (interpolated with the boundary rules) or per texel (resampled, no
// boundary noise: the map already has its own edges). A vertex counts as rusted when its "age"
// is >= 0, or, without a per-vertex age, when any of its per-vertex layers is > 0; a texel of
// the per-texel maps likewise by their "age", or any of them > 0. A bake texel is rust when
// either says so. Per-vertex layers are 0 where the vertices' boundary says bare metal, every
// layer is 0 (age -1) on a bare-metal texel.
#pragma once

#include <array>
#include <vector>

#include "core/appearance/rust_brdf.h"
#include "core/bake/boundary_detail.h"
#include "core/bake/float_plane.h"
#include "core/bake/layer_bake.h"
#include "core/bake/texel_geometry.h"
#include "core/bake/texel_map_sampler.h"
#include "core/bake/uv_rasterizer.h"
#include "core/util/progress.h"

namespace corrode {

struct PbrTexels {
  std::array<FloatPlane, 3> base_color;  // linear RGB
  FloatPlane roughness, metallic;
  FloatPlane height;   // metres along the normal
  FloatPlane opacity;  // 1 metal, 0 rusted through (hole >= 0.5)
  FloatPlane age;      // years (or iterations) of the rust, -1 on bare metal
  FloatPlane rust;     // 1 rust, 0 bare metal
  bool has_age = false;        // an "age" layer was given
  std::size_t rust_texels = 0, covered_texels = 0;
  double height_min = 0, height_max = 0;  // over the covered texels (0, 0 when none is)
};

struct PbrLayers {
  std::vector<NamedField> vertex;       // per vertex, names without "rust_"
  std::vector<TexelLayer> texel;        // per texel, names without "rust_"
  const TexelLayer* texel_coverage = nullptr;  // optional weights of the texel maps' bilinear taps
};

// `detail` must be resolved (resolve_boundary_detail). Values off the islands: 0, age -1.
// Parallel over rows, the same on any thread count.
PbrTexels evaluate_pbr_texels(const SurfaceMesh& mesh, const TexelCoverage& coverage, const TexelGeometry& geometry,
                              const PbrLayers& layers, const BoundaryDetailSettings& detail,
                              const AppearanceSettings& appearance, Progress::Span progress);

}  // namespace corrode
