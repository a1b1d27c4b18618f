// Packing presets: roughness, metallic and rust coverage in the one-texture layouts that game
// engines read (docs/baking.md). Occlusion is not baked: it is 1 where a preset has it.
//   gltf   R occlusion, G roughness, B metallic   (glTF 2.0 metallicRoughness; occlusion may share it)
//   unreal R occlusion, G roughness, B metallic   (ORM)
//   unity  R metallic, G occlusion, B detail mask (rust coverage), A smoothness = 1 - roughness (HDRP mask map)
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/bake/png_writer.h"

namespace corrode {

enum class PackingPreset { gltf, unreal, unity };

// "gltf", "unreal" or "unity" (any case); throws InvalidInput naming the choices.
PackingPreset packing_preset_named(std::string_view name);
std::string_view packing_preset_name(PackingPreset preset);
// What follows "<name>_" in the file name: "metallic_roughness", "orm", "mask".
std::string_view packing_file_stem(PackingPreset preset);
// What each channel holds, in order ("occlusion", "roughness", ...), for the bake report.
std::vector<std::string> packing_channel_meanings(PackingPreset preset);

struct PackingPlanes {
  const float* roughness = nullptr;
  const float* metallic = nullptr;
  const float* rust = nullptr;  // 1 where rust, 0 on bare metal
};

// The PNG channels of a preset (3 or 4), reading the planes without copying them.
std::vector<PngChannel> packed_channels(PackingPreset preset, const PackingPlanes& planes);

}  // namespace corrode
