#include "cli/arguments.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "core/atmospheric/law/corrosion_law.h"
#include "core/atmospheric/starting/galvanic_series.h"
#include "core/util/errors.h"

namespace corrode::cli {
namespace {

// Reads a whole token as a finite double (from_chars: locale-independent, no trailing junk).
double to_double(std::string_view option, std::string_view token) {
  double value = 0;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value))
    throw UsageError(std::string(option) + ": '" + std::string(token) + "' is not a finite number");
  return value;
}

std::uint64_t to_unsigned(std::string_view option, std::string_view token) {
  std::uint64_t value = 0;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  if (ec != std::errc() || ptr != end)
    throw UsageError(std::string(option) + ": '" + std::string(token) +
                     "' is not a whole number in 0.." + std::to_string(UINT64_MAX));
  return value;
}

int to_count(std::string_view option, std::string_view token, int lowest, int highest) {
  const std::uint64_t value = to_unsigned(option, token);
  if (value < static_cast<std::uint64_t>(lowest) || value > static_cast<std::uint64_t>(highest))
    throw UsageError(std::string(option) + ": " + std::string(token) + " is outside " +
                     std::to_string(lowest) + ".." + std::to_string(highest));
  return static_cast<int>(value);
}

double non_negative(std::string_view option, double value) {
  if (value < 0) throw UsageError(std::string(option) + " must be >= 0 (0 = automatic)");
  return value;
}

// Walks argv, handing out an option's values with a clear message when they run short.
class Tokens {
 public:
  Tokens(int argc, const char* const* argv) : argc_(argc), argv_(argv) {}
  bool done() const { return next_ >= argc_; }
  std::string_view take() { return argv_[next_++]; }
  std::string_view value(std::string_view option, int count, int index) {
    if (done())
      throw UsageError(std::string(option) + " needs " + std::to_string(count) + " value" +
                       (count > 1 ? "s" : "") + ", got " + std::to_string(index));
    return take();
  }

 private:
  int argc_;
  const char* const* argv_;
  int next_ = 1;
};

Vec3 take_vector(Tokens& tokens, std::string_view option, int count) {
  double xyz[3];
  for (int k = 0; k < 3; ++k) xyz[k] = to_double(option, tokens.value(option, count, k));
  return {xyz[0], xyz[1], xyz[2]};
}

FieldsCommand parse_fields(Tokens& tokens) {
  FieldsCommand c;
  while (!tokens.done()) {
    const std::string_view a = tokens.take();
    if (a == "--output" || a == "-o") {
      c.output = tokens.value(a, 1, 0);
    } else if (a == "--json") {
      c.json = std::string(tokens.value(a, 1, 0));
    } else if (a == "--occluder") {
      c.occluders.emplace_back(tokens.value(a, 1, 0));
    } else if (a == "--up") {
      c.settings.up = take_vector(tokens, a, 3);
      if (length(c.settings.up) == 0) throw UsageError("--up must not be the zero vector");
    } else if (a == "--current") {
      Current current;
      current.direction = take_vector(tokens, a, 5);
      current.intensity = to_double(a, tokens.value(a, 5, 3));
      current.spread_degrees = to_double(a, tokens.value(a, 5, 4));
      if (length(current.direction) == 0) throw UsageError("--current: direction must not be zero");
      if (current.intensity < 0) throw UsageError("--current: INTENSITY must be >= 0");
      if (current.spread_degrees < 0 || current.spread_degrees > 90)
        throw UsageError("--current: SPREAD_DEG must be in 0..90");
      c.settings.currents.push_back(current);
    } else if (a == "--current-samples") {
      c.settings.current_samples = to_count(a, tokens.value(a, 1, 0), 1, 4096);
    } else if (a == "--seed") {
      c.settings.seed = to_unsigned(a, tokens.value(a, 1, 0));
    } else if (a == "--salt-scale") {
      c.settings.salt_scale = non_negative(a, to_double(a, tokens.value(a, 1, 0)));
    } else if (a == "--curvature-radius") {
      c.settings.curvature_radius = non_negative(a, to_double(a, tokens.value(a, 1, 0)));
    } else if (a == "--max-accessibility") {
      c.settings.max_accessibility = non_negative(a, to_double(a, tokens.value(a, 1, 0)));
    } else if (a == "--accessibility-rays") {
      c.settings.accessibility_rays = to_count(a, tokens.value(a, 1, 0), 1, 4096);
    } else if (a == "--no-share-rays") {
      c.settings.share_rays = false;
    } else if (a == "--threads") {
      c.threads = to_count(a, tokens.value(a, 1, 0), 1, 4096);
    } else if (a.starts_with("-") && a.size() > 1) {
      throw UsageError("fields: unknown option '" + std::string(a) + "' (see corrode --help)");
    } else if (c.input.empty()) {
      c.input = a;
    } else {
      throw UsageError("fields: more than one INPUT ('" + c.input + "', '" + std::string(a) + "')");
    }
  }
  if (c.input.empty()) throw UsageError("fields: INPUT mesh file missing");
  if (c.output.empty()) throw UsageError("fields: --output OUT.ply missing");
  return c;
}

// "a,b,c" as exactly `count` finite numbers.
std::vector<double> number_list(std::string_view option, std::string_view token, std::size_t count,
                                std::string_view form) {
  std::vector<double> values;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = token.find(',', start);
    values.push_back(to_double(option, token.substr(start, comma == std::string_view::npos ? comma : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (values.size() != count)
    throw UsageError(std::string(option) + " takes " + std::string(form) + ", got '" + std::string(token) + "'");
  return values;
}

// The core's own InvalidInput (unknown class, law out of range, unknown metal) is bad usage here.
template <class Make>
auto as_usage(std::string_view option, Make make) {
  try {
    return make();
  } catch (const InvalidInput& e) {
    throw UsageError(std::string(option) + ": " + e.what());
  }
}

// "a,b,,c" -> {"a", "b", "c"}.
std::vector<std::string> comma_list(std::string_view token) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= token.size()) {
    const std::size_t comma = std::min(token.find(',', start), token.size());
    if (comma > start) out.emplace_back(token.substr(start, comma - start));
    start = comma + 1;
  }
  return out;
}

// {"--relief", "--tone"} -> "--relief, --tone".
std::string joined(const std::vector<std::string>& options) {
  std::string out;
  for (const std::string& option : options) out += (out.empty() ? "" : ", ") + option;
  return out;
}

// Shortest round-trip text of a number, for messages ("1000", not "1000.000000").
std::string text(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

// --corrosivity: a seed 001 Table 3 name or ISO 9223 class, or a power law "k,n".
CorrosionLaw corrosivity_law(std::string_view option, std::string_view token) {
  if (token.find(',') != std::string_view::npos) {
    const std::vector<double> kn = number_list(option, token, 2, "a class, a name or k,n");
    return as_usage(option, [&] { return CorrosionLaw::power(kn[0], kn[1]); });
  }
  return as_usage(option, [&] { return CorrosionLaw::named(token); });
}

// --climate T,RH,SO2,Cl: the ISO 9223 dose-response rate under ISO 9224.
CorrosionLaw climate_law(std::string_view option, std::string_view token) {
  const std::vector<double> c = number_list(option, token, 4, "T,RH,SO2,Cl");
  return as_usage(option, [&] {
    return CorrosionLaw::iso9224(CorrosionLaw::dose_response_um_per_year(c[0], c[1], c[2], c[3]));
  });
}

// A metal by name (the galvanic series) or directly by its position in the series.
double nobility_of(std::string_view option, std::string_view token) {
  double position = 0;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, position);
  if (ec == std::errc() && ptr == end) {
    const double last = static_cast<double>(galvanic_series().size() - 1);
    if (!(position >= 0 && position <= last))
      throw UsageError(std::string(option) + ": position " + std::string(token) + " is outside the galvanic series (0.." +
                       text(last) + ")");
    return position;
  }
  return as_usage(option, [&] { return metal_nobility(token); });
}

double in_range(std::string_view option, double value, double lo, double hi, bool open_below = false) {
  if ((open_below ? value <= lo : value < lo) || value > hi)
    throw UsageError(std::string(option) + " must be in " + (open_below ? "(" : "[") + text(lo) + ", " +
                     text(hi) + "], got " + text(value));
  return value;
}

bool is_look_option(std::string_view a) {
  return a == "--steel" || a == "--relief" || a == "--feature-scale" || a == "--tone";
}

// One of the look's options (is_look_option), into the settings of the baked maps; the ranges
// are check_look_settings' own.
void parse_look_option(Tokens& tokens, std::string_view a, LookSettings& look) {
  const std::string_view v = tokens.value(a, 1, 0);
  if (a == "--steel")
    look.steel = as_usage(a, [&] { return steel_condition(v); });
  else if (a == "--relief")
    look.relief = in_range(a, to_double(a, v), 0, 4);
  else if (a == "--feature-scale")
    look.feature_scale = in_range(a, to_double(a, v), 0.05, 20);
  else
    look.tone = in_range(a, to_double(a, v), -1, 1);
}

AtmosphericCommand parse_atmospheric(Tokens& tokens) {
  AtmosphericCommand c;
  bool law_given = false;
  const auto set_law = [&](std::string_view option, CorrosionLaw law, std::string_view described) {
    if (law_given) throw UsageError(std::string(option) + ": give one of --corrosivity and --climate, once");
    law_given = true;
    c.settings.law = law;
    c.corrosivity = described;
  };
  AtmosphericSettings& s = c.settings;
  std::vector<std::string> bake_options;  // the options given that only a bake uses, each once
  while (!tokens.done()) {
    const std::string_view a = tokens.take();
    if ((a.starts_with("--bake-") || is_look_option(a)) &&
        std::find(bake_options.begin(), bake_options.end(), a) == bake_options.end())
      bake_options.emplace_back(a);
    if (is_look_option(a)) {
      parse_look_option(tokens, a, c.bake_look);
    } else if (a == "--out" || a == "-o") {
      c.output_dir = tokens.value(a, 1, 0);
    } else if (a == "--years") {
      s.years = in_range(a, to_double(a, tokens.value(a, 1, 0)), 0, 1000);
    } else if (a == "--corrosivity") {
      const std::string_view v = tokens.value(a, 1, 0);
      set_law(a, corrosivity_law(a, v), v);
    } else if (a == "--climate") {
      const std::string_view v = tokens.value(a, 1, 0);
      set_law(a, climate_law(a, v), "climate " + std::string(v));
    } else if (a == "--thickness") {
      s.thickness = in_range(a, to_double(a, tokens.value(a, 1, 0)), 0, 1, true);
    } else if (a == "--start-points") {
      s.start_points = to_count(a, tokens.value(a, 1, 0), 1, 1000000);
    } else if (a == "--mode") {
      const std::string_view v = tokens.value(a, 1, 0);
      if (v != "uniform" && v != "pitting")
        throw UsageError("--mode: '" + std::string(v) + "' is neither uniform nor pitting");
      s.pitting = v == "pitting";
    } else if (a == "--pitting-factor") {
      s.pitting_factor = in_range(a, to_double(a, tokens.value(a, 1, 0)), 1, 1000);
    } else if (a == "--resolution") {
      s.resolution = to_count(a, tokens.value(a, 1, 0), 8, 16384);
    } else if (a == "--seed") {
      s.seed = to_unsigned(a, tokens.value(a, 1, 0));
    } else if (a == "--nobility") {
      const std::string_view v = tokens.value(a, 1, 0);
      s.galvanic.nobility = nobility_of(a, v);
      c.metal = v;
    } else if (a == "--partner") {
      const std::string_view v = tokens.value(a, 1, 0);
      const std::size_t colon = v.rfind(':');
      if (colon == std::string_view::npos || colon == 0 || colon + 1 == v.size())
        throw UsageError("--partner takes FILE:METAL, got '" + std::string(v) + "'");
      const std::string_view metal = v.substr(colon + 1);
      c.partners.push_back({std::string(v.substr(0, colon)), std::string(metal), nobility_of(a, metal)});
    } else if (a == "--occluder") {
      c.occluders.emplace_back(tokens.value(a, 1, 0));
    } else if (a == "--threads") {
      c.threads = to_count(a, tokens.value(a, 1, 0), 1, 4096);
    } else if (a == "--bake") {
      c.bake_dir = std::string(tokens.value(a, 1, 0));
    } else if (a == "--bake-resolution") {
      c.bake_resolution = to_count(a, tokens.value(a, 1, 0), 1, 16384);
    } else if (a == "--bake-formats") {
      c.bake_exr = c.bake_png = false;
      for (const std::string& f : comma_list(tokens.value(a, 1, 0))) {
        if (f == "exr") c.bake_exr = true;
        else if (f == "png") c.bake_png = true;
        else throw UsageError("--bake-formats: '" + f + "' is neither exr nor png");
      }
    } else if (a == "--bake-preset") {
      for (const std::string& p : comma_list(tokens.value(a, 1, 0)))
        c.bake_presets.push_back(as_usage(a, [&] { return packing_preset_named(p); }));
    } else if (a.starts_with("-") && a.size() > 1) {
      throw UsageError("atmospheric: unknown option '" + std::string(a) + "' (see corrode --help)");
    } else if (c.input.empty()) {
      c.input = a;
    } else {
      throw UsageError("atmospheric: more than one MESH ('" + c.input + "', '" + std::string(a) + "')");
    }
  }
  if (c.input.empty()) throw UsageError("atmospheric: MESH file missing");
  if (c.output_dir.empty()) throw UsageError("atmospheric: --out DIR missing");
  if (!c.bake_dir && !bake_options.empty())
    throw UsageError("atmospheric: " + joined(bake_options) + " need --bake DIR: they set the baked maps");
  return c;
}

}  // namespace

Command parse_arguments(int argc, const char* const* argv) {
  Tokens tokens(argc, argv);
  if (tokens.done()) throw UsageError("no command given (see corrode --help)");
  const std::string_view first = tokens.take();
  Command command;
  if (first == "--help" || first == "-h" || first == "help") {
    command.kind = Command::Kind::help;
  } else if (first == "--version") {
    command.kind = Command::Kind::version;
  } else if (first == "fields") {
    command.kind = Command::Kind::fields;
    command.fields = parse_fields(tokens);
  } else if (first == "atmospheric") {
    command.kind = Command::Kind::atmospheric;
    command.atmospheric = parse_atmospheric(tokens);
  } else {
    throw UsageError("unknown command '" + std::string(first) + "' (see corrode --help)");
  }
  return command;
}

std::string usage_text() {
  return R"(usage: corrode fields INPUT --output OUT.ply [options]
       corrode atmospheric MESH --out DIR [options]
       corrode --help | --version

commands:
  fields        environment fields per vertex, written as PLY vertex properties
  atmospheric   the atmospheric rust model of seed 001 on a UV-mapped mesh: texel maps (EXR),
                per-vertex values (PLY) and a report (JSON)

fields: computes the environment fields of seed 000 sect. 4.1 per vertex of INPUT (OBJ, PLY, OFF,
STL; units are metres) and writes OUT.ply (binary) with the vertex properties curvature_max,
curvature_gaussian, curvature_mean, accessibility, orientation, current_1..k, salt.

  -o, --output OUT.ply       PLY file to write (required)
  --json REPORT.json         also write a run report: counts, per-field min/max/mean, settings, timings
  --up X Y Z                 world up, gravity is -up (default 0 0 1)
  --current DX DY DZ INTENSITY SPREAD_DEG
                             a sea current flowing along D; repeat for several (default: none)
  --current-samples N        stratified samples per vertex and current (default 16)
  --occluder FILE            another mesh that shadows currents and bounds accessibility; repeatable
  --seed N                   seed of the salt noise and the ray jitter (default 0)
  --salt-scale M             salt noise feature size, metres (default 0 = bbox diagonal / 4)
  --curvature-radius M       read curvature over balls of M metres (default 0 = per one-ring)
  --max-accessibility M      cap of the tangent-sphere radius, metres (default 0 = 5% of bbox diagonal)
  --accessibility-rays N     hemisphere rays per vertex (default 32)
  --no-share-rays            every vertex traces all of its rays (default: on dense meshes
                             neighbouring vertices share theirs, two to four times faster)
  --threads N                use at most N threads (default: all cores)

atmospheric: runs the atmospheric model of seed 001 (corrosivity law, starting points, galvanic
contact, differential aeration, the random walk over the texels of MESH's UV layout) until the
metal has lost the mass the law gives after --years, and writes to DIR, NAME being MESH's file
name without extension:
  NAME_rust.exr     every map as a 32-bit float channel: loss (m), hole, magnetite, hematite,
                    goethite, lepidocrocite, maghemite, age (years, -1 clean), front (m to the
                    rust's front, > 0 on rust), through (loss / thickness), coverage
  NAME_rust.ply     the mesh with the per-vertex means as float properties rust_loss .. rust_age,
                    and what the look reads: rust_color_r/g/b, rust_thickness (m), rust_front (m)
  NAME_report.json  lost and target mass, areas, start points, steps, galvanic factor, settings
MESH must carry UV coordinates (OBJ vt, PLY u v / s t, OFF texcoords, OM); units are metres.

  -o, --out DIR              directory to write to (created if missing; required)
  --years T                  years of exposure, 0..1000 (default 10)
  --corrosivity C            seed 001 Table 3 name (very low, low, medium, high, very high), ISO 9223
                             class (C1 .. C5, CX) or a power law k,n (w = k t^n g/m^2) (default medium)
  --climate T,RH,SO2,Cl      instead of --corrosivity: ISO 9223 dose-response from temperature (deg C),
                             relative humidity (%), SO2 and chloride deposition (mg/(m^2 d)), ISO 9224 law
  --thickness M              sheet thickness, metres (default 1.2e-3)
  --start-points N           starting points n0 (default 5)
  --mode uniform|pitting     uniform loss, or pits deepening by --pitting-factor (default uniform)
  --pitting-factor F         deepest pit over mean loss in pitting mode, 1..1000 (default 10)
  --resolution N             texels per side of the UV square, 8..16384 (default 1024)
  --seed N                   seed of every random choice (default 0)
  --nobility METAL           this object's metal, by name or position in the galvanic series
                             (default "carbon steel"); the series, least noble first: magnesium, zinc,
                             aluminium, carbon steel, cast iron, lead, tin, brass, copper, bronze,
                             stainless steel, titanium, gold
  --partner FILE:METAL       another metal object for galvanic contact; repeatable
  --occluder FILE            a mesh that shelters the object (differential aeration); repeatable
  --threads N                use at most N threads (default: all cores)
  --bake DIR                 also bake the maps into the PBR set of docs/baking.md in DIR (created if
                             missing): NAME_base_color, _roughness, _metallic, _normal, _height,
                             _opacity, _age and NAME_bake.json (the layers are the run's NAME_rust.exr)
  --bake-resolution N        texels per side of the baked maps (default: --resolution)
  --bake-formats exr,png     exr, png or both (default exr)
  --bake-preset P            packed PNGs: gltf, unreal, unity, comma-separated
  the look of the baked maps (docs/look.md; with --bake only):
  --steel S                  the bare steel: weathered (grey, matte; default), machined (bright,
                             smooth) or mill_scale (hot-rolled blue-black oxide, rough)
  --relief R                 the rust's relief times R, 0 (flat) .. 4 (default 1, as measured)
  --feature-scale F          every feature length times F, 0.05 .. 20 (default 1: specks 0.3-2 mm,
                             pit craters 0.3-3 mm, plates 2-20 mm, blotches 5-30 mm)
  --tone T                   the rust's tone, -1 (fresher, orange) .. 1 (older, darker brown)
                             (default 0)

exit status: 0 done, 2 bad usage or unusable input, 1 anything else (e.g. output not writable).
)";
}

}  // namespace corrode::cli
