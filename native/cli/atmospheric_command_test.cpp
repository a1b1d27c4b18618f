#include "cli/atmospheric_command.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "core/appearance/look_settings.h"
#include "core/atmospheric/law/corrosion_law.h"
#include "core/bake/channel_packing.h"
#include "core/util/errors.h"
#include "testing/scratch_path.h"

namespace corrode::cli {
namespace {

// A fresh empty directory under the system temp dir, removed with the object.
class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(scratch_path(name)) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string operator/(const std::string& file) const { return (path_ / file).string(); }

 private:
  std::filesystem::path path_;
};

// A unit plane z = 0 of cells x cells quads with planar UVs u = x, v = y (`with_uvs`), as OBJ.
std::string plane_obj(int cells, bool with_uvs) {
  std::ostringstream obj;
  for (int j = 0; j <= cells; ++j)
    for (int i = 0; i <= cells; ++i) obj << "v " << double(i) / cells << " " << double(j) / cells << " 0\n";
  if (with_uvs)
    for (int j = 0; j <= cells; ++j)
      for (int i = 0; i <= cells; ++i) obj << "vt " << double(i) / cells << " " << double(j) / cells << "\n";
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i) {
      const int a = j * (cells + 1) + i + 1, b = a + 1, c = a + cells + 2, d = a + cells + 1;
      obj << "f";
      for (const int v : {a, b, c, d}) {
        obj << " " << v;
        if (with_uvs) obj << "/" << v;
      }
      obj << "\n";
    }
  return obj.str();
}

std::string slurp(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

// The number after "key": in the report (the first one: keys are unique in "report").
double number_after(const std::string& json, const std::string& key) {
  const std::size_t at = json.find("\"" + key + "\": ");
  if (at == std::string::npos) return -1;
  return std::strtod(json.c_str() + at + key.size() + 4, nullptr);
}

AtmosphericCommand small_command(const TempDir& dir, const std::string& input) {
  AtmosphericCommand c;
  c.input = input;
  c.output_dir = dir / "out";  // not there yet: the run creates it
  c.settings.years = 6;
  c.settings.law = CorrosionLaw::named("high");
  c.corrosivity = "high";
  c.settings.resolution = 64;
  c.settings.seed = 4;
  c.threads = 1;
  return c;
}

TEST(CliAtmospheric, WritesMapsVerticesAndReport) {
  const TempDir dir("atmospheric_run");
  std::ofstream(dir / "plate.obj") << plane_obj(3, true);
  const AtmosphericCommand command = small_command(dir, dir / "plate.obj");
  run_atmospheric(command, nullptr);

  const AtmosphericOutputs out = atmospheric_outputs(command);
  EXPECT_EQ(out.exr, dir / "out/plate_rust.exr");
  EXPECT_EQ(out.ply, dir / "out/plate_rust.ply");
  EXPECT_EQ(out.report, dir / "out/plate_report.json");
  for (const std::string& path : {out.exr, out.ply, out.report})
    EXPECT_TRUE(std::filesystem::is_regular_file(path)) << path;

  // The law's mass over the plate's 1 m^2, all of it lost.
  const std::string report = slurp(out.report);
  const double target = CorrosionLaw::named("high").mass_per_area(6);
  EXPECT_NEAR(number_after(report, "target_mass_g"), target, 1e-6 * target);
  EXPECT_NEAR(number_after(report, "lost_mass_g"), target, 1e-6 * target);
  EXPECT_NEAR(number_after(report, "area_m2"), 1.0, 1e-9);
  for (const char* key : {"\"command\": \"atmospheric\"", "\"corroded_area_m2\"", "\"hole_area_m2\"",
                          "\"galvanic_factor\"", "\"is_protected\": false", "\"start_points\"",
                          "\"initial_start_points\"", "\"holes\"", "\"steps\"", "\"texels\": 4096",
                          "\"seam_links\"", "\"overlapping_texels\": 0", "\"contact_faces\"", "\"aeration_faces\"",
                          "\"max_loss_m\"", "\"mean_loss_m\"", "\"exhausted\": false", "\"law\": \"w = 477.4",
                          "\"corrosivity\": \"high\"", "\"resolution\": 64", "\"seed\": 4", "\"threads\": 1",
                          "\"timings_seconds\""})
    EXPECT_NE(report.find(key), std::string::npos) << key;

  // Every map is a channel of the EXR, at the texel resolution.
  Imf::InputFile exr(out.exr.c_str());
  const Imath::Box2i window = exr.header().dataWindow();
  EXPECT_EQ(window.max.x - window.min.x + 1, 64);
  EXPECT_EQ(window.max.y - window.min.y + 1, 64);
  std::vector<std::string> channels;
  for (auto c = exr.header().channels().begin(); c != exr.header().channels().end(); ++c) {
    channels.emplace_back(c.name());
    EXPECT_EQ(c.channel().type, Imf::FLOAT) << c.name();
  }
  std::vector<std::string> expected = {"loss",      "hole", "magnetite", "hematite", "goethite", "lepidocrocite",
                                       "maghemite", "age",  "front",     "through",  "coverage"};
  std::sort(expected.begin(), expected.end());  // OpenEXR lists channels by name
  EXPECT_EQ(channels, expected);

  // The per-vertex values as PLY vertex properties named like the add-on's attributes.
  const std::string ply = slurp(out.ply);
  const std::string header = ply.substr(0, ply.find("end_header"));
  EXPECT_NE(header.find("element vertex 16\n"), std::string::npos);
  EXPECT_NE(header.find("element face 18\n"), std::string::npos);
  for (const char* name : {"rust_loss", "rust_hole", "rust_magnetite", "rust_hematite", "rust_goethite",
                           "rust_lepidocrocite", "rust_maghemite", "rust_age", "rust_color_r", "rust_color_g",
                           "rust_color_b", "rust_thickness", "rust_front"})
    EXPECT_NE(header.find(std::string("property float ") + name + "\n"), std::string::npos) << name;
  EXPECT_EQ(header.find("coverage"), std::string::npos);
}

TEST(CliAtmospheric, BakesTheRunsMapsIntoThePbrSet) {
  const TempDir dir("atmospheric_bake");
  std::ofstream(dir / "plate.obj") << plane_obj(3, true);
  AtmosphericCommand command = small_command(dir, dir / "plate.obj");
  command.bake_dir = dir / "baked";
  command.bake_resolution = 32;
  command.bake_png = true;
  command.bake_presets = {PackingPreset::unreal};
  run_atmospheric(command, nullptr);
  for (const char* file : {"plate_base_color.exr", "plate_normal.exr", "plate_height.exr", "plate_age.exr",
                           "plate_base_color.png", "plate_opacity.png", "plate_orm.png", "plate_bake.json"})
    EXPECT_TRUE(std::filesystem::is_regular_file(dir / ("baked/" + std::string(file)))) << file;
  EXPECT_FALSE(std::filesystem::exists(dir / "baked/plate_rust.exr"));  // the run's own EXR holds the layers
  Imf::InputFile height((dir / "baked/plate_height.exr").c_str());
  EXPECT_EQ(height.header().dataWindow().max.x, 31);
  const std::string report = slurp(atmospheric_outputs(command).report);
  EXPECT_NE(report.find("\"baked\""), std::string::npos);
  EXPECT_NE(report.find("plate_orm.png"), std::string::npos);
}

// The mean of a channel of an EXR file.
double channel_mean(const std::string& path, const char* channel) {
  Imf::InputFile file(path.c_str());
  const Imath::Box2i window = file.header().dataWindow();
  const int width = window.max.x - window.min.x + 1, height = window.max.y - window.min.y + 1;
  std::vector<float> values(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  Imf::FrameBuffer frame;
  frame.insert(channel, Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(values.data()) -
                                                   (window.min.x + window.min.y * width) * sizeof(float),
                                   sizeof(float), sizeof(float) * width));
  file.setFrameBuffer(frame);
  file.readPixels(window.min.y, window.max.y);
  double sum = 0;
  for (const float v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

TEST(CliAtmospheric, BakesTheMapsWithTheGivenLook) {
  const TempDir dir("atmospheric_bake_look");
  std::ofstream(dir / "plate.obj") << plane_obj(3, true);
  AtmosphericCommand plain = small_command(dir, dir / "plate.obj");
  plain.bake_dir = dir / "plain";
  plain.bake_resolution = 32;
  run_atmospheric(plain, nullptr);
  AtmosphericCommand looked = plain;
  looked.bake_dir = dir / "looked";
  looked.bake_look.steel = SteelCondition::MillScale;
  looked.bake_look.relief = 2.5;
  looked.bake_look.feature_scale = 0.5;
  looked.bake_look.tone = 1;
  run_atmospheric(looked, nullptr);

  const std::string report = slurp(dir / "looked/plate_bake.json");
  const std::string look = "\"look\": {\"steel\": \"mill_scale\", \"relief\": 2.5, \"feature_scale\": 0.5, \"tone\": 1,";
  EXPECT_NE(report.find(look), std::string::npos) << report;
  EXPECT_NE(report.find("\"metres_per_unit\": 1}"), std::string::npos) << report;
  EXPECT_NE(slurp(dir / "plain/plate_bake.json").find("\"look\": {\"steel\": \"weathered\", \"relief\": 1,"),
            std::string::npos);
  // The maps are drawn with it: the older tone darker, the height of another relief and feature size.
  EXPECT_LT(channel_mean(dir / "looked/plate_base_color.exr", "R"),
            0.8 * channel_mean(dir / "plain/plate_base_color.exr", "R"));
  EXPECT_NE(channel_mean(dir / "looked/plate_height.exr", "Y"), channel_mean(dir / "plain/plate_height.exr", "Y"));
}

TEST(CliAtmospheric, PittingWithAPartnerAndAnOccluder) {
  const TempDir dir("atmospheric_partner");
  std::ofstream(dir / "plate.obj") << plane_obj(4, true);
  // A nobler sheet of 1.96 times the plate's area just under it, and a roof above.
  std::ofstream(dir / "sheet.obj") << "v -0.2 -0.2 -0.0001\nv 1.2 -0.2 -0.0001\nv 1.2 1.2 -0.0001\n"
                                      "v -0.2 1.2 -0.0001\nf 1 4 3 2\n";
  std::ofstream(dir / "roof.obj") << "v -1 -1 0.5\nv 2 -1 0.5\nv 2 2 0.5\nv -1 2 0.5\nf 1 4 3 2\n";
  AtmosphericCommand command = small_command(dir, dir / "plate.obj");
  command.settings.pitting = true;
  command.partners.push_back({dir / "sheet.obj", "copper", 8});
  command.occluders.push_back(dir / "roof.obj");
  std::ostringstream log;
  run_atmospheric(command, &log);
  const std::string report = slurp(atmospheric_outputs(command).report);
  const double lost = number_after(report, "lost_mass_g"), target = number_after(report, "target_mass_g");
  const double factor = number_after(report, "galvanic_factor");
  EXPECT_NEAR(factor, 1.96, 1e-5);  // 1.96 m^2 of copper over 1 m^2 of steel
  EXPECT_NEAR(target, factor * CorrosionLaw::named("high").mass_per_area(6), 1e-6 * target);
  EXPECT_NEAR(lost, target, 1e-6 * target);
  EXPECT_GT(number_after(report, "contact_faces"), 0);
  EXPECT_NE(report.find("\"mode\": \"pitting\""), std::string::npos);
  EXPECT_NE(report.find("\"metal\": \"copper\""), std::string::npos);
  EXPECT_NE(log.str().find("corrode: texels"), std::string::npos) << log.str();
}

TEST(CliAtmospheric, MeshWithoutUvsIsRefused) {
  const TempDir dir("atmospheric_no_uv");
  std::ofstream(dir / "bare.obj") << plane_obj(2, false);
  const AtmosphericCommand command = small_command(dir, dir / "bare.obj");
  try {
    run_atmospheric(command, nullptr);
    ADD_FAILURE() << "a mesh without UVs was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("the mesh has no UV coordinates: unwrap it and export with UVs"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(command.output_dir));
}

TEST(CliAtmospheric, MissingPartnerIsInvalidInput) {
  const TempDir dir("atmospheric_missing_partner");
  std::ofstream(dir / "plate.obj") << plane_obj(2, true);
  AtmosphericCommand command = small_command(dir, dir / "plate.obj");
  command.partners.push_back({dir / "nowhere.obj", "zinc", 1});
  EXPECT_THROW(run_atmospheric(command, nullptr), InvalidInput);
  EXPECT_FALSE(std::filesystem::exists(command.output_dir));
}

}  // namespace
}  // namespace corrode::cli
