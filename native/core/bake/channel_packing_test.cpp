#include "core/bake/channel_packing.h"

#include <gtest/gtest.h>

#include "core/util/errors.h"

namespace corrode {
namespace {

TEST(ChannelPacking, PresetsByNameAndFile) {
  EXPECT_EQ(packing_preset_named("GLTF"), PackingPreset::gltf);
  EXPECT_EQ(packing_file_stem(PackingPreset::gltf), "metallic_roughness");
  EXPECT_EQ(packing_file_stem(PackingPreset::unreal), "orm");
  EXPECT_EQ(packing_file_stem(PackingPreset::unity), "mask");
  EXPECT_THROW(packing_preset_named("unreal5"), InvalidInput);
}

TEST(ChannelPacking, ChannelsReadTheRightPlanes) {
  const float roughness = 0.3f, metallic = 0.9f, rust = 1.f;
  const PackingPlanes planes{&roughness, &metallic, &rust};
  for (PackingPreset p : {PackingPreset::gltf, PackingPreset::unreal}) {
    const std::vector<PngChannel> c = packed_channels(p, planes);
    ASSERT_EQ(c.size(), 3u);
    EXPECT_EQ(c[0].values, nullptr);
    EXPECT_EQ(c[0].offset, 1.f);  // occlusion 1
    EXPECT_EQ(c[1].values, &roughness);
    EXPECT_EQ(c[2].values, &metallic);
  }
  const std::vector<PngChannel> unity = packed_channels(PackingPreset::unity, planes);
  ASSERT_EQ(unity.size(), 4u);
  EXPECT_EQ(unity[0].values, &metallic);
  EXPECT_EQ(unity[2].values, &rust);
  EXPECT_EQ(unity[3].values, &roughness);
  EXPECT_FLOAT_EQ(roughness * unity[3].scale + unity[3].offset, 0.7f);  // smoothness
  EXPECT_EQ(packing_channel_meanings(PackingPreset::unity).back(), "smoothness");
}

}  // namespace
}  // namespace corrode
