#include "core/bake/pbr_bake.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "core/atmospheric/surface/uv_test_meshes.h"
#include "core/util/errors.h"
#include "testing/scratch_path.h"

namespace corrode {
namespace {

struct Folder {
  std::filesystem::path path;
  explicit Folder(const char* name) : path(scratch_path(name)) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~Folder() { std::filesystem::remove_all(path); }
  std::set<std::string> files() const {
    std::set<std::string> out;
    for (const auto& e : std::filesystem::directory_iterator(path)) out.insert(e.path().filename().string());
    return out;
  }
};

struct Scene {
  uv_test::UvMesh plane = uv_test::uv_plane(1.0, 4);
  std::vector<float> hematite, age;
  std::vector<float> loss_map = std::vector<float>(64, 1e-4f);
  Scene() {
    for (const Vec3& p : plane.mesh.positions()) {
      hematite.push_back(p.x < 0.5 ? 1.f : 0.f);
      age.push_back(p.x < 0.5 ? 2.f : -1.f);
    }
  }
  PbrBakeRequest request(const Folder& folder) const {
    PbrBakeRequest r;
    r.vertex_layers = {{"hematite", hematite}, {"age", age}};
    r.texel_layers = {{"loss", 8, 8, loss_map}};
    r.width = r.height = 32;
    r.margin = 2;
    r.directory = folder.path.string();
    r.name = "plate";
    r.png = true;
    r.presets = {PackingPreset::gltf, PackingPreset::unity};
    return r;
  }
};

TEST(PbrBake, WritesEveryFileOfTheContractAndAReport) {
  const Folder folder("corrode_pbr_bake_test");
  const Scene scene;
  Progress progress;
  const PbrBakeResult result = bake_pbr(scene.plane.mesh, scene.plane.uvs, scene.request(folder), progress);
  const std::set<std::string> expected = {
      "plate_rust.exr", "plate_base_color.exr", "plate_roughness.exr", "plate_metallic.exr", "plate_normal.exr",
      "plate_height.exr", "plate_opacity.exr", "plate_age.exr", "plate_base_color.png", "plate_roughness.png",
      "plate_metallic.png", "plate_normal.png", "plate_height.png", "plate_opacity.png",
      "plate_metallic_roughness.png", "plate_mask.png", "plate_bake.json"};
  EXPECT_EQ(folder.files(), expected);
  EXPECT_EQ(result.files.size(), expected.size());
  EXPECT_EQ(result.covered_texels, 32u * 32u);
  EXPECT_GT(result.rust_texels, 200u);
  EXPECT_GT(result.height_max, 1e-4);  // the rust stands proud of the steel
  EXPECT_LT(result.height_min, result.height_max);
  std::ifstream report(folder.path / "plate_bake.json");
  std::stringstream text;
  text << report.rdbuf();
  EXPECT_NE(text.str().find("\"height_range\""), std::string::npos);
  EXPECT_NE(text.str().find("\"plate_mask.png\""), std::string::npos);
  EXPECT_GE(result.stages.size(), 6u);
}

TEST(PbrBake, RefusesBadRequestsBeforeWritingAnything) {
  const Folder folder("corrode_pbr_bake_refused");
  const Scene scene;
  Progress progress;
  auto bad = [&](auto change) {
    PbrBakeRequest r = scene.request(folder);
    change(r);
    EXPECT_THROW(bake_pbr(scene.plane.mesh, scene.plane.uvs, r, progress), InvalidInput);
  };
  bad([](PbrBakeRequest& r) { r.name = "../escape"; });
  bad([](PbrBakeRequest& r) { r.name = ".hidden"; });
  bad([](PbrBakeRequest& r) { r.directory = "/nonexistent-folder"; });
  bad([](PbrBakeRequest& r) { r.exr = r.png = false, r.presets.clear(); });
  bad([](PbrBakeRequest& r) { r.width = 20000; });
  bad([](PbrBakeRequest& r) { r.margin = -2; });
  bad([](PbrBakeRequest& r) { r.texel_layers[0].width = 7; });
  bad([](PbrBakeRequest& r) { r.vertex_layers.push_back(r.vertex_layers[0]); });
  bad([](PbrBakeRequest& r) { r.look.relief = -1; });
  EXPECT_TRUE(folder.files().empty());
}

TEST(PbrBake, ACancelledBakeLeavesNoFile) {
  const Folder folder("corrode_pbr_bake_cancelled");
  const Scene scene;
  Progress progress([](double fraction, std::string_view) { return fraction < 0.7; });
  EXPECT_THROW(bake_pbr(scene.plane.mesh, scene.plane.uvs, scene.request(folder), progress), Cancelled);
  EXPECT_TRUE(folder.files().empty());
}

}  // namespace
}  // namespace corrode
