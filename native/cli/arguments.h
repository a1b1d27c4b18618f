// The `corrode` command line, parsed: which command, and for `fields` and `atmospheric` every
// setting.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/appearance/look_settings.h"
#include "core/atmospheric/simulation/atmospheric_simulation.h"
#include "core/bake/channel_packing.h"
#include "core/fields/environment_fields.h"

namespace corrode::cli {

// Bad usage: the message says which argument and why; the CLI exits with status 2.
struct UsageError : std::runtime_error {
  explicit UsageError(const std::string& what) : std::runtime_error(what) {}
};

struct FieldsCommand {
  std::string input;                    // mesh file (OBJ, PLY, OFF, STL)
  std::string output;                   // PLY written with the fields as vertex properties
  std::optional<std::string> json;      // run report, when asked for
  std::vector<std::string> occluders;   // further mesh files that shadow and bound the object
  FieldSettings settings;               // as given; 0 keeps the core's scale-derived defaults
  int threads = 0;                      // TBB worker limit; 0 = all cores
};

// Another metal object the atmospheric run looks for galvanic contact with (--partner FILE:METAL).
struct PartnerFile {
  std::string path;
  std::string metal;      // as given
  double nobility = 3;    // its position in the galvanic series
};

struct AtmosphericCommand {
  std::string input;                    // UV-mapped mesh file (OBJ, PLY, OFF, OM)
  std::string output_dir;               // gets <name>_rust.exr, <name>_rust.ply, <name>_report.json
  std::vector<PartnerFile> partners;
  std::vector<std::string> occluders;   // further mesh files that shelter the object from the air
  std::string corrosivity = "medium";   // the law as given (--corrosivity or --climate), for the report
  std::string metal = "carbon steel";   // this object's metal (--nobility), for the report
  AtmosphericSettings settings;         // law, years, ... with settings.galvanic.nobility from --nobility
  int threads = 0;                      // TBB worker limit; 0 = all cores
  // --bake DIR: the run's maps baked into the PBR set of docs/baking.md.
  std::optional<std::string> bake_dir;
  int bake_resolution = 0;              // --bake-resolution; 0: the run's --resolution
  bool bake_exr = true, bake_png = false;  // --bake-formats exr,png
  std::vector<PackingPreset> bake_presets;  // --bake-preset gltf[,unreal,unity]
  // --steel, --relief, --feature-scale, --tone; metres_per_unit stays 1: the mesh is in metres.
  LookSettings bake_look;
};

struct Command {
  enum class Kind { help, version, fields, atmospheric } kind = Kind::help;
  FieldsCommand fields;             // for Kind::fields
  AtmosphericCommand atmospheric;   // for Kind::atmospheric
};

// Parses argv[1..argc). Throws UsageError for anything it cannot accept.
Command parse_arguments(int argc, const char* const* argv);

// The text `corrode --help` prints.
std::string usage_text();

}  // namespace corrode::cli
