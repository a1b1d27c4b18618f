#include "core/bake/layer_bake.h"

#include <cmath>
#include <set>

#include "core/bake/margin_padding.h"
#include "core/bake/uv_rasterizer.h"
#include "core/util/errors.h"

namespace corrode {

TexelImage bake_layers(const SurfaceMesh& mesh, std::span<const float> uvs, const std::vector<NamedField>& fields,
                       const LayerBakeSettings& settings, Progress& progress) {
  if (fields.empty()) throw InvalidInput("bake: no layers to bake");
  std::set<std::string> names;
  for (const NamedField& f : fields) {
    if (f.name.empty() || !names.insert(f.name).second)
      throw InvalidInput("bake: layer names must be non-empty and distinct ('" + f.name + "')");
    for (float x : f.values)
      if (!std::isfinite(x)) throw InvalidInput("bake: layer '" + f.name + "' has a non-finite value");
  }
  const TexelCoverage coverage =
      rasterize_uvs(mesh, uvs, settings.width, settings.height, Progress::Span(progress, 0.0, 0.5, "rasterize"));
  TexelImage image;
  image.width = settings.width;
  image.height = settings.height;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    image.channel_names.push_back(fields[i].name);
    image.channels.push_back(bake_vertex_field(mesh, coverage, fields[i].values));
    progress.report(0.5 + 0.3 * static_cast<double>(i + 1) / static_cast<double>(fields.size()), "interpolate");
  }
  dilate(image, coverage, settings.margin);
  progress.report(1.0, "pad");
  return image;
}

}  // namespace corrode
