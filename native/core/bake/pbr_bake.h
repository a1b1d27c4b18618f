// A whole bake (docs/baking.md): rust layers in, the maps of one object in its UV layout out,
// every file in one folder, plus a JSON report.
//
//   rasterize the UV layout -> the layers image (plain interpolation, the "layers" EXR)
//   -> the look per texel (pbr_texels.h) -> normal from height (height_to_normal.h)
//   -> margin padding of every map (margin_padding.h) -> EXR and PNG files, packing presets.
//
// Files are written under temporary names and renamed into place only once all of them are
// complete, so a cancelled or failed bake leaves the maps of an earlier bake as they were.
//
// Call path: corrode.sim.bake_maps (addon/corrode/sim/bake.py) -> corrode._native.bake_pbr
// (native/python/bind_bake.cpp) -> corrode::bake_pbr (this header).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "core/appearance/look_settings.h"
#include "core/bake/channel_packing.h"
#include "core/bake/layer_bake.h"
#include "core/bake/texel_map_sampler.h"
#include "core/mesh/surface_mesh.h"
#include "core/util/progress.h"

namespace corrode {

struct PbrBakeRequest {
  std::vector<NamedField> vertex_layers;   // per vertex, names without "rust_"
  std::vector<TexelLayer> texel_layers;    // per texel; a "coverage" map weights resampling only
  std::span<const float> corner_normals;   // M * 3 * 3, or empty: smooth vertex normals
  std::span<const float> corner_tangents;  // M * 3 * 4 (xyz, bitangent sign), or empty: derived
  int width = 1024, height = 1024;         // texels
  int margin = 8;                          // padding in texels around UV islands
  LookSettings look;                       // the look's settings (steel, relief, feature scale, tone)
  std::string directory;                   // existing folder; every file goes here
  std::string name;                        // file name stem: letters, digits, '.', '_', '-'
  bool exr = true;                         // the layers EXR and the PBR set as EXR (+ age)
  bool layers_exr = true;                  // with exr: the layers EXR too (a caller that has it already says no)
  bool png = false;                        // the PBR set as 16-bit PNG
  std::vector<PackingPreset> presets;      // packed PNGs
  int exr_zip_level = 1, png_level = 1;     // EXR: zlib level; PNG: deflate_piece.h (1: igzip's fast level)
};

struct BakedFile {
  std::string kind;    // layers, base_color, roughness, metallic, normal, height, opacity, age, gltf, unreal, unity, report
  std::string format;  // exr, png, json
  std::string path;
  std::vector<std::string> channels;  // EXR channel names, or what each PNG channel holds
};

struct BakeStage {
  std::string name;  // rasterize, layers, look, normal, padding, write exr, write png
  double seconds = 0;      // wall
  double cpu_seconds = 0;  // all threads of the process
};

struct PbrBakeResult {
  std::vector<BakedFile> files;
  double height_min = 0, height_max = 0;  // metres over the islands: the PNG height's 0..1
  std::size_t covered_texels = 0, rust_texels = 0;
  std::vector<BakeStage> stages;          // time of each stage
};

// Throws InvalidInput for bad input (sizes, names, settings, a bake too large for the memory),
// Cancelled when progress says stop, std::runtime_error when a file cannot be written; no file
// is left behind then.
PbrBakeResult bake_pbr(const SurfaceMesh& mesh, std::span<const float> uvs, const PbrBakeRequest& request,
                       Progress& progress);

}  // namespace corrode
