// The PBR values of every covered texel from the rust's state (the "look" stage of a bake): the
// state is read at the texel (per-vertex layers interpolated across the triangle as Blender
// interpolates attributes, per-texel maps resampled), and the look's node graph
// (core/appearance/rust_look.h) turns it into base colour, roughness, metallic, height and
// opacity, drawing the same detail the Corrode Rust material draws (docs/look.md).
//
// State layers, by name (without "rust_"): color_r, color_g, color_b (the rust's own colour),
// front (m), thickness (m), loss (m), through (per texel: the share of the metal eaten through),
// hole (the hole share: per vertex, or per texel when no "through" is given), pit, crack,
// blister (m), deposit, age; the constituents (magnetite, ...) when no colour is given. What a
// caller leaves out is derived: rusted vertices are those with age >= 0 (without an age, any
// layer > 0); the front from them along the mesh's edges; the colour from the constituents; the
// thickness from the loss and the constituents (or 0.1 mm at full oxide density).
#pragma once

#include <array>
#include <vector>

#include "core/appearance/look_settings.h"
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
  FloatPlane height;   // along the normal from the original surface, in object units (metres / metres_per_unit)
  FloatPlane opacity;  // 1 metal, 0 rusted through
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

// Values off the islands: 0, age -1. Parallel over rows, the same on any thread count.
PbrTexels evaluate_pbr_texels(const SurfaceMesh& mesh, const TexelCoverage& coverage, const TexelGeometry& geometry,
                              const PbrLayers& layers, const LookSettings& look, Progress::Span progress);

}  // namespace corrode
