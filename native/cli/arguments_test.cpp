#include "cli/arguments.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "core/appearance/look_settings.h"
#include "core/atmospheric/law/corrosion_law.h"
#include "core/bake/channel_packing.h"

namespace corrode::cli {
namespace {

Command parse(std::vector<const char*> args) {
  args.insert(args.begin(), "corrode");
  return parse_arguments(static_cast<int>(args.size()), args.data());
}

TEST(CliArguments, ParsesEveryFieldsOption) {
  const Command c = parse({"fields", "in.obj", "--output", "out.ply", "--json", "r.json", "--up", "0", "1",
                           "0", "--current", "1", "0", "0", "2.5", "20", "--current", "0", "0", "-1", "1",
                           "5", "--seed", "42", "--salt-scale", "0.3", "--curvature-radius", "0.01",
                           "--max-accessibility", "0.2", "--no-share-rays", "--threads", "2"});
  ASSERT_EQ(c.kind, Command::Kind::fields);
  const FieldsCommand& f = c.fields;
  EXPECT_EQ(f.input, "in.obj");
  EXPECT_EQ(f.output, "out.ply");
  EXPECT_EQ(f.json.value_or(""), "r.json");
  EXPECT_EQ(f.settings.up.y, 1.0);
  ASSERT_EQ(f.settings.currents.size(), 2u);
  EXPECT_EQ(f.settings.currents[0].intensity, 2.5);
  EXPECT_EQ(f.settings.currents[0].spread_degrees, 20.0);
  EXPECT_EQ(f.settings.currents[1].direction.z, -1.0);
  EXPECT_EQ(f.settings.seed, 42u);
  EXPECT_EQ(f.settings.salt_scale, 0.3);
  EXPECT_EQ(f.settings.curvature_radius, 0.01);
  EXPECT_EQ(f.settings.max_accessibility, 0.2);
  EXPECT_FALSE(f.settings.share_rays);
  EXPECT_EQ(f.threads, 2);
}

TEST(CliArguments, DefaultsStayTheCoresDefaults) {
  const Command c = parse({"fields", "-o", "o.ply", "in.ply"});
  EXPECT_FALSE(c.fields.json.has_value());
  EXPECT_TRUE(c.fields.settings.currents.empty());
  EXPECT_EQ(c.fields.settings.salt_scale, 0.0);
  EXPECT_TRUE(c.fields.settings.share_rays);
  EXPECT_EQ(c.fields.threads, 0);
  EXPECT_EQ(parse({"--help"}).kind, Command::Kind::help);
  EXPECT_EQ(parse({"--version"}).kind, Command::Kind::version);
}

TEST(CliArguments, BadUsageIsAUsageError) {
  const std::vector<std::vector<const char*>> bad = {
      {},
      {"bake"},
      {"fields", "--output", "o.ply"},                       // no input
      {"fields", "in.obj"},                                  // no output
      {"fields", "a.obj", "b.obj", "-o", "o.ply"},           // two inputs
      {"fields", "in.obj", "-o"},                            // missing value
      {"fields", "in.obj", "-o", "o.ply", "--seed", "-1"},
      {"fields", "in.obj", "-o", "o.ply", "--seed", "12abc"},
      {"fields", "in.obj", "-o", "o.ply", "--salt-scale", "nan"},
      {"fields", "in.obj", "-o", "o.ply", "--salt-scale", "-1"},
      {"fields", "in.obj", "-o", "o.ply", "--curvature-radius", "1e999"},
      {"fields", "in.obj", "-o", "o.ply", "--up", "0", "0"},
      {"fields", "in.obj", "-o", "o.ply", "--up", "0", "0", "0"},
      {"fields", "in.obj", "-o", "o.ply", "--current", "1", "0", "0", "1"},
      {"fields", "in.obj", "-o", "o.ply", "--current", "1", "0", "0", "1", "120"},
      {"fields", "in.obj", "-o", "o.ply", "--threads", "0"},
      {"fields", "in.obj", "-o", "o.ply", "--frobnicate"},
  };
  for (const auto& args : bad) EXPECT_THROW(parse(args), UsageError) << (args.empty() ? "" : args.back());
}

TEST(CliArguments, ParsesEveryAtmosphericOption) {
  const Command c = parse({"atmospheric", "part.obj", "--out", "outdir", "--years", "25", "--corrosivity",
                           "very high", "--thickness", "2e-3", "--start-points", "7", "--mode", "pitting",
                           "--pitting-factor", "12", "--resolution", "256", "--seed", "3", "--nobility", "zinc",
                           "--partner", "bolt.obj:stainless steel", "--partner", "c:/dir/nut.ply:copper",
                           "--occluder", "roof.obj", "--threads", "2"});
  ASSERT_EQ(c.kind, Command::Kind::atmospheric);
  const AtmosphericCommand& a = c.atmospheric;
  EXPECT_EQ(a.input, "part.obj");
  EXPECT_EQ(a.output_dir, "outdir");
  EXPECT_EQ(a.settings.years, 25.0);
  EXPECT_EQ(a.corrosivity, "very high");
  EXPECT_EQ(a.settings.law.describe(), CorrosionLaw::named("very high").describe());
  EXPECT_EQ(a.settings.thickness, 2e-3);
  EXPECT_EQ(a.settings.start_points, 7);
  EXPECT_TRUE(a.settings.pitting);
  EXPECT_EQ(a.settings.pitting_factor, 12.0);
  EXPECT_EQ(a.settings.resolution, 256);
  EXPECT_EQ(a.settings.seed, 3u);
  EXPECT_EQ(a.metal, "zinc");
  EXPECT_EQ(a.settings.galvanic.nobility, 1.0);
  ASSERT_EQ(a.partners.size(), 2u);
  EXPECT_EQ(a.partners[0].path, "bolt.obj");
  EXPECT_EQ(a.partners[0].metal, "stainless steel");
  EXPECT_EQ(a.partners[0].nobility, 10.0);
  EXPECT_EQ(a.partners[1].path, "c:/dir/nut.ply");  // split at the last colon
  EXPECT_EQ(a.partners[1].nobility, 8.0);
  EXPECT_EQ(a.occluders, std::vector<std::string>{"roof.obj"});
  EXPECT_EQ(a.threads, 2);
}

TEST(CliArguments, AtmosphericBakeOptions) {
  const AtmosphericCommand a = parse({"atmospheric", "m.obj", "-o", "d", "--bake", "maps", "--bake-resolution", "2048",
                                      "--bake-formats", "exr,png", "--bake-preset", "gltf,unity"})
                                   .atmospheric;
  EXPECT_EQ(a.bake_dir, std::optional<std::string>("maps"));
  EXPECT_EQ(a.bake_resolution, 2048);
  EXPECT_TRUE(a.bake_exr && a.bake_png);
  EXPECT_EQ(a.bake_presets, (std::vector<PackingPreset>{PackingPreset::gltf, PackingPreset::unity}));
  const AtmosphericCommand plain = parse({"atmospheric", "m.obj", "-o", "d"}).atmospheric;
  EXPECT_FALSE(plain.bake_dir.has_value());
  const AtmosphericCommand png = parse({"atmospheric", "m.obj", "-o", "d", "--bake", "x", "--bake-formats", "png"}).atmospheric;
  EXPECT_FALSE(png.bake_exr);
  EXPECT_TRUE(png.bake_png);
  for (const auto& args : std::vector<std::vector<const char*>>{
           {"atmospheric", "m.obj", "-o", "d", "--bake-resolution", "64"},
           {"atmospheric", "m.obj", "-o", "d", "--bake", "x", "--bake-formats", "tiff"},
           {"atmospheric", "m.obj", "-o", "d", "--bake", "x", "--bake-preset", "unreal5"},
           {"atmospheric", "m.obj", "-o", "d", "--bake", "x", "--bake-resolution", "0"}})
    EXPECT_THROW(parse(args), UsageError) << args.back();
}

TEST(CliArguments, AtmosphericLawsAndDefaults) {
  const AtmosphericCommand d = parse({"atmospheric", "m.obj", "-o", "d"}).atmospheric;
  EXPECT_EQ(d.settings.years, 10.0);
  EXPECT_EQ(d.corrosivity, "medium");
  EXPECT_EQ(d.settings.law.describe(), CorrosionLaw::named("medium").describe());
  EXPECT_EQ(d.settings.thickness, 1.2e-3);
  EXPECT_EQ(d.settings.start_points, 5);
  EXPECT_FALSE(d.settings.pitting);
  EXPECT_EQ(d.settings.resolution, 1024);
  EXPECT_EQ(d.settings.galvanic.nobility, 3.0);
  EXPECT_TRUE(d.partners.empty());
  EXPECT_EQ(d.threads, 0);

  const AtmosphericCommand c3 = parse({"atmospheric", "m.obj", "-o", "d", "--corrosivity", "c3"}).atmospheric;
  EXPECT_EQ(c3.settings.law.describe(), CorrosionLaw::named("C3").describe());
  const AtmosphericCommand kn = parse({"atmospheric", "m.obj", "-o", "d", "--corrosivity", "300,0.6"}).atmospheric;
  EXPECT_DOUBLE_EQ(kn.settings.law.mass_per_area(1), 300.0);
  EXPECT_DOUBLE_EQ(kn.settings.law.mass_per_area(4), 300.0 * std::pow(4.0, 0.6));
  const AtmosphericCommand climate =
      parse({"atmospheric", "m.obj", "-o", "d", "--climate", "15,75,10,20", "--mode", "uniform"}).atmospheric;
  const double r = CorrosionLaw::dose_response_um_per_year(15, 75, 10, 20);
  EXPECT_EQ(climate.settings.law.describe(), CorrosionLaw::iso9224(r).describe());
  EXPECT_FALSE(climate.settings.pitting);
  EXPECT_EQ(parse({"atmospheric", "m.obj", "-o", "d", "--nobility", "4"}).atmospheric.settings.galvanic.nobility,
            4.0);
}

// The message of the UsageError parse throws, or "" when it accepts the arguments.
std::string usage_error(std::vector<const char*> args) {
  try {
    parse(std::move(args));
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(CliArguments, BadAtmosphericUsageSaysWhy) {
  const auto has = [](const std::string& message, const std::string& part) {
    return message.find(part) != std::string::npos;
  };
  const std::string corrosivity = usage_error({"atmospheric", "m.obj", "-o", "d", "--corrosivity", "acid"});
  EXPECT_TRUE(has(corrosivity, "--corrosivity") && has(corrosivity, "acid") && has(corrosivity, "C3"))
      << corrosivity;
  const std::string mode = usage_error({"atmospheric", "m.obj", "-o", "d", "--mode", "galvanic"});
  EXPECT_TRUE(has(mode, "--mode") && has(mode, "uniform") && has(mode, "pitting")) << mode;
  const std::string years = usage_error({"atmospheric", "m.obj", "-o", "d", "--years", "-1"});
  EXPECT_TRUE(has(years, "--years") && has(years, "[0, 1000]") && has(years, "-1")) << years;
  const std::string no_out = usage_error({"atmospheric", "m.obj"});
  EXPECT_TRUE(has(no_out, "--out")) << no_out;

  const std::vector<std::vector<const char*>> bad = {
      {"atmospheric", "-o", "d"},                                          // no mesh
      {"atmospheric", "a.obj", "b.obj", "-o", "d"},                        // two meshes
      {"atmospheric", "m.obj", "-o", "d", "--years", "1001"},
      {"atmospheric", "m.obj", "-o", "d", "--years", "ten"},
      {"atmospheric", "m.obj", "-o", "d", "--corrosivity", "-3,0.5"},      // k <= 0
      {"atmospheric", "m.obj", "-o", "d", "--corrosivity", "1,2,3"},
      {"atmospheric", "m.obj", "-o", "d", "--corrosivity", "C3", "--climate", "15,75,10,20"},
      {"atmospheric", "m.obj", "-o", "d", "--climate", "15,75,10"},
      {"atmospheric", "m.obj", "-o", "d", "--climate", "60,75,10,20"},    // outside ISO 9223's range
      {"atmospheric", "m.obj", "-o", "d", "--thickness", "0"},
      {"atmospheric", "m.obj", "-o", "d", "--start-points", "0"},
      {"atmospheric", "m.obj", "-o", "d", "--pitting-factor", "0.5"},
      {"atmospheric", "m.obj", "-o", "d", "--resolution", "4"},
      {"atmospheric", "m.obj", "-o", "d", "--nobility", "unobtainium"},
      {"atmospheric", "m.obj", "-o", "d", "--nobility", "20"},           // past gold
      {"atmospheric", "m.obj", "-o", "d", "--partner", "bolt.obj"},      // no metal
      {"atmospheric", "m.obj", "-o", "d", "--partner", "bolt.obj:"},
      {"atmospheric", "m.obj", "-o", "d", "--partner", "bolt.obj:kryptonite"},
      {"atmospheric", "m.obj", "-o", "d", "--threads", "0"},
      {"atmospheric", "m.obj", "-o", "d", "--salt-scale", "1"},          // a fields option
  };
  for (const auto& args : bad) EXPECT_THROW(parse(args), UsageError) << args.back();
}

TEST(CliArguments, AtmosphericBakeLook) {
  const AtmosphericCommand a = parse({"atmospheric", "m.obj", "-o", "d", "--bake", "maps", "--steel", "mill_scale",
                                      "--relief", "2.5", "--feature-scale", "0.5", "--tone", "-0.75"})
                                   .atmospheric;
  EXPECT_EQ(a.bake_look.steel, SteelCondition::MillScale);
  EXPECT_EQ(a.bake_look.relief, 2.5);
  EXPECT_EQ(a.bake_look.feature_scale, 0.5);
  EXPECT_EQ(a.bake_look.tone, -0.75);
  EXPECT_EQ(a.bake_look.metres_per_unit, 1.0);  // the mesh file is in metres
  // The ends of each range are accepted.
  const AtmosphericCommand ends = parse({"atmospheric", "m.obj", "-o", "d", "--bake", "maps", "--relief", "0",
                                         "--feature-scale", "20", "--tone", "1", "--steel", "machined"})
                                      .atmospheric;
  EXPECT_EQ(ends.bake_look.relief, 0.0);
  EXPECT_EQ(ends.bake_look.feature_scale, 20.0);
  EXPECT_EQ(ends.bake_look.tone, 1.0);
  EXPECT_EQ(ends.bake_look.steel, SteelCondition::Machined);
}

TEST(CliArguments, AtmosphericBakeLookDefaultsAreTheCores) {
  const LookSettings look = parse({"atmospheric", "m.obj", "-o", "d", "--bake", "maps"}).atmospheric.bake_look;
  const LookSettings core;
  EXPECT_EQ(look.steel, core.steel);
  EXPECT_EQ(look.relief, core.relief);
  EXPECT_EQ(look.feature_scale, core.feature_scale);
  EXPECT_EQ(look.tone, core.tone);
  EXPECT_EQ(look.growth_exponent, core.growth_exponent);
}

TEST(CliArguments, AtmosphericAcceptsAndRefusesWhatTheLookChecks) {
  // Every value the parser accepts passes check_look_settings, and the first refused does not.
  for (const auto& [option, inside, outside] : std::vector<std::tuple<const char*, const char*, const char*>>{
           {"--relief", "4", "4.01"}, {"--feature-scale", "0.05", "0.049"}, {"--tone", "-1", "-1.01"}}) {
    const LookSettings look =
        parse({"atmospheric", "m.obj", "-o", "d", "--bake", "x", option, inside}).atmospheric.bake_look;
    EXPECT_NO_THROW(check_look_settings(look)) << option;
    EXPECT_THROW(parse({"atmospheric", "m.obj", "-o", "d", "--bake", "x", option, outside}), UsageError) << option;
  }
}

TEST(CliArguments, BadAtmosphericLookSaysWhy) {
  const auto has = [](const std::string& message, const std::string& part) {
    return message.find(part) != std::string::npos;
  };
  const std::string relief = usage_error({"atmospheric", "m.obj", "-o", "d", "--bake", "x", "--relief", "5"});
  EXPECT_TRUE(has(relief, "--relief") && has(relief, "[0, 4]") && has(relief, "5")) << relief;
  const std::string scale = usage_error({"atmospheric", "m.obj", "-o", "d", "--bake", "x", "--feature-scale", "0"});
  EXPECT_TRUE(has(scale, "--feature-scale") && has(scale, "[0.05, 20]")) << scale;
  const std::string tone = usage_error({"atmospheric", "m.obj", "-o", "d", "--bake", "x", "--tone", "2"});
  EXPECT_TRUE(has(tone, "--tone") && has(tone, "[-1, 1]")) << tone;
  const std::string steel = usage_error({"atmospheric", "m.obj", "-o", "d", "--bake", "x", "--steel", "chrome"});
  EXPECT_TRUE(has(steel, "--steel") && has(steel, "chrome") && has(steel, "mill_scale")) << steel;
  const std::string word = usage_error({"atmospheric", "m.obj", "-o", "d", "--bake", "x", "--tone", "old"});
  EXPECT_TRUE(has(word, "--tone") && has(word, "not a finite number")) << word;
  const std::string missing = usage_error({"atmospheric", "m.obj", "-o", "d", "--bake", "x", "--relief"});
  EXPECT_TRUE(has(missing, "--relief") && has(missing, "needs 1 value")) << missing;
  // Without a bake the look would be dropped: say so, naming each option given once.
  const std::string unbaked = usage_error({"atmospheric", "m.obj", "-o", "d", "--relief", "2", "--tone", "0.5",
                                           "--relief", "3"});
  EXPECT_TRUE(has(unbaked, "--relief, --tone need --bake DIR")) << unbaked;
}

TEST(CliArguments, UsageListsBothCommands) {
  const std::string usage = usage_text();
  for (const char* part : {"corrode fields INPUT", "corrode atmospheric MESH --out DIR", "--corrosivity",
                           "--climate", "--partner FILE:METAL", "--mode uniform|pitting", "_rust.exr", "--steel S",
                           "mill_scale", "--relief R", "--feature-scale F", "--tone T"})
    EXPECT_NE(usage.find(part), std::string::npos) << part;
}

}  // namespace
}  // namespace corrode::cli
