// The whole PBR bake (native/core/bake/pbr_bake.h): a small mesh, its UVs, per-vertex and
// per-texel layers, optional corner normals and tangents, and settings from bytes -> bake_pbr
// at most 32 x 32 texels into a scratch folder -> the files it lists exist, the height range is
// finite, no texel count exceeds the image.
//
// Input: the mesh (at most 12 vertices, 16 triangles), its per-corner UVs, then the request.
#include <unistd.h>

#include <filesystem>

#include "core/bake/pbr_bake.h"
#include "fuzz_input.h"

namespace {

using namespace corrode;
using corrode::fuzz::ByteReader;

constexpr const char* kVertexNames[] = {"magnetite", "hematite", "deposit", "pit", "crack", "blister", "loss",
                                        "age", "hole", "goethite", "", "front", "thickness", "color_r"};
constexpr const char* kTexelNames[] = {"loss", "hole", "age", "coverage", "magnetite", "through", "x", "front"};

const std::filesystem::path& scratch_folder() {
  static const std::filesystem::path folder = [] {
    auto path = std::filesystem::temp_directory_path() / ("corrode_fuzz_pbr_" + std::to_string(getpid()));
    std::filesystem::create_directories(path);
    return path;
  }();
  return folder;
}

std::vector<float> read_values(ByteReader& in, std::size_t n, double lo, double hi) {
  // Now and then one value short or long.
  const std::uint8_t mode = in.u8() % 16;
  std::vector<float> values(mode == 0 ? n + 1 : (mode == 1 && n > 0 ? n - 1 : n));
  for (float& x : values) x = static_cast<float>(in.parameter(lo, hi));
  return values;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 4096) return 0;
  ByteReader in(data, size);
  return corrode::fuzz::run_one([&] {
    const SurfaceMesh mesh = corrode::fuzz::read_mesh(in, 12, 16);
    const std::vector<float> uvs = corrode::fuzz::read_uvs(in, mesh.triangle_count());
    const std::size_t n = mesh.vertex_count(), m = mesh.triangle_count();

    PbrBakeRequest request;
    request.width = in.in_range(0, 32);
    request.height = in.in_range(0, 32);
    request.margin = in.in_range(-1, 8);
    const std::size_t vertex_layers = in.u8() % 6;
    std::vector<std::vector<float>> vertex_values(vertex_layers);
    for (std::size_t i = 0; i < vertex_layers; ++i) {
      const char* name = kVertexNames[in.u8() % std::size(kVertexNames)];
      vertex_values[i] = read_values(in, n, -0.1, 1.1);
      request.vertex_layers.push_back({name, vertex_values[i]});
    }
    const std::size_t texel_layers = in.u8() % 4;
    std::vector<std::vector<float>> texel_values(texel_layers);
    for (std::size_t i = 0; i < texel_layers; ++i) {
      TexelLayer layer;
      layer.name = kTexelNames[in.u8() % std::size(kTexelNames)];
      layer.width = in.in_range(0, 16);
      layer.height = in.in_range(0, 16);
      texel_values[i] = read_values(in, static_cast<std::size_t>(layer.width) * layer.height, -1, 1);
      layer.values = texel_values[i];
      request.texel_layers.push_back(layer);
    }
    std::vector<float> normals, tangents;
    if (in.flag()) normals = read_values(in, m * 9, -1, 1);
    if (in.flag()) tangents = read_values(in, m * 12, -1, 1);
    request.corner_normals = normals;
    request.corner_tangents = tangents;
    request.look.steel = static_cast<SteelCondition>(in.u8() % 3);
    request.look.relief = in.parameter(-0.5, 4.5);          // out of range at the ends: refused
    request.look.feature_scale = in.parameter(0.0, 21.0);
    request.look.tone = in.parameter(-1.2, 1.2);
    request.look.growth_exponent = in.parameter(0, 2);
    request.look.metres_per_unit = in.flag() ? in.parameter(1e-3, 100) : 1.0;
    request.directory = scratch_folder().string();
    request.name = in.flag() ? "bake" : (in.flag() ? "../escape" : "");
    const std::uint8_t outputs = in.u8();
    request.exr = outputs & 1;
    request.png = outputs & 2;
    if (outputs & 4) request.presets.push_back(PackingPreset::gltf);
    if (outputs & 8) request.presets.push_back(PackingPreset::unity);
    if (outputs & 16) request.presets.push_back(PackingPreset::unreal);
    request.exr_zip_level = in.in_range(-1, 9);
    request.png_level = in.in_range(-1, 9);

    Progress progress;
    const PbrBakeResult result = bake_pbr(mesh, uvs, request, progress);
    for (const BakedFile& file : result.files)
      if (!std::filesystem::is_regular_file(file.path)) {
        std::fprintf(stderr, "corrode fuzz: listed file %s missing\n", file.path.c_str());
        std::abort();
      } else if (std::filesystem::canonical(file.path).parent_path() != std::filesystem::canonical(scratch_folder())) {
        std::fprintf(stderr, "corrode fuzz: file %s written outside the folder\n", file.path.c_str());
        std::abort();
      }
    if (!std::isfinite(result.height_min) || !std::isfinite(result.height_max)) std::abort();
    const std::size_t texels = static_cast<std::size_t>(request.width) * request.height;
    if (result.covered_texels > texels || result.rust_texels > result.covered_texels) std::abort();
  });
}
