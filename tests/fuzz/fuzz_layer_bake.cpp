// Baking layers (native/core/bake/layer_bake.h): a small mesh, its UVs and a few per-vertex
// layers from bytes -> bake_layers at most 64 x 64 texels -> one plane per layer, every texel
// finite and inside the range of the layer's vertex values.
//
// Input: the mesh (at most 16 vertices, 24 triangles), its per-corner UVs, the image size and
// margin, the layer count, then each layer's length mode and values.
#include <algorithm>

#include "core/bake/layer_bake.h"
#include "fuzz_input.h"

namespace {

using namespace corrode;
using corrode::fuzz::ByteReader;
using corrode::fuzz::require_finite;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 4096) return 0;
  ByteReader in(data, size);
  return corrode::fuzz::run_one([&] {
    const SurfaceMesh mesh = corrode::fuzz::read_mesh(in, 16, 24);
    const std::vector<float> uvs = corrode::fuzz::read_uvs(in, mesh.triangle_count());
    LayerBakeSettings settings;
    settings.width = in.in_range(0, 64);
    settings.height = in.in_range(0, 64);
    settings.margin = in.in_range(-1, 16);
    const std::size_t layer_count = in.u8() % 4;
    std::vector<std::vector<float>> values(layer_count);
    std::vector<NamedField> fields;
    const char* distinct[] = {"loss", "hole", "age", "pit"};
    const char* repeated[] = {"loss", "hole", "loss", ""};  // a repeated or empty name
    const bool repeat = in.flag();
    for (std::size_t i = 0; i < layer_count; ++i) {
      const std::uint8_t mode = in.u8() % 8;
      values[i].resize(mode == 0 ? mesh.vertex_count() + 1 : (mode == 1 ? 0 : mesh.vertex_count()));
      for (float& x : values[i]) x = static_cast<float>(in.parameter(-1, 1));
      fields.push_back({repeat ? repeated[i] : distinct[i], values[i]});
    }
    Progress progress;
    const TexelImage image = bake_layers(mesh, uvs, fields, settings, progress);
    const std::size_t texels = static_cast<std::size_t>(settings.width) * settings.height;
    if (image.width != settings.width || image.height != settings.height) std::abort();
    if (image.channels.size() != fields.size()) std::abort();
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (image.channels[i].size() != texels || values[i].size() != mesh.vertex_count()) std::abort();
      const auto [lo, hi] = std::minmax_element(values[i].begin(), values[i].end());
      for (float x : image.channels[i]) {
        require_finite(x, "baked layer");
        // Interpolation and padding never leave the layer's range (0 off the islands).
        // Up to rounding: corner weights of centres on an edge are a rounding below 0, which
        // reaches as far out as that rounding times the layer's spread.
        const double low = std::min(0.0f, *lo), high = std::max(0.0f, *hi), slack = 1e-5 * (1 + (high - low));
        if (x < low - slack || x > high + slack) {
          std::fprintf(stderr, "corrode fuzz: baked %s = %g outside [%g, %g]\n", fields[i].name.c_str(),
                       static_cast<double>(x), low, high);
          std::abort();
        }
      }
    }
  });
}
