#include "core/bake/channel_packing.h"

#include <algorithm>
#include <cctype>
#include <string>

#include "core/util/errors.h"

namespace corrode {

PackingPreset packing_preset_named(std::string_view name) {
  std::string lower(name);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (PackingPreset p : {PackingPreset::gltf, PackingPreset::unreal, PackingPreset::unity})
    if (lower == packing_preset_name(p)) return p;
  throw InvalidInput("unknown packing preset '" + std::string(name) + "': choose gltf, unreal or unity");
}

std::string_view packing_preset_name(PackingPreset p) {
  switch (p) {
    case PackingPreset::gltf: return "gltf";
    case PackingPreset::unreal: return "unreal";
    case PackingPreset::unity: return "unity";
  }
  return "";
}

std::string_view packing_file_stem(PackingPreset p) {
  switch (p) {
    case PackingPreset::gltf: return "metallic_roughness";
    case PackingPreset::unreal: return "orm";
    case PackingPreset::unity: return "mask";
  }
  return "";
}

std::vector<std::string> packing_channel_meanings(PackingPreset p) {
  if (p == PackingPreset::unity) return {"metallic", "occlusion", "detail_mask", "smoothness"};
  return {"occlusion", "roughness", "metallic"};
}

std::vector<PngChannel> packed_channels(PackingPreset p, const PackingPlanes& planes) {
  const PngChannel occlusion{nullptr, 1, 1, false};
  const PngChannel roughness{planes.roughness, 1, 0, false};
  const PngChannel metallic{planes.metallic, 1, 0, false};
  if (p == PackingPreset::unity) {
    const PngChannel mask{planes.rust, 1, 0, false};
    const PngChannel smoothness{planes.roughness, -1, 1, false};
    return {metallic, occlusion, mask, smoothness};
  }
  return {occlusion, roughness, metallic};
}

}  // namespace corrode
