#include "cli/atmospheric_command.h"

#include <tbb/global_control.h>

#include <cctype>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "cli/fields_command.h"
#include "cli/json_report.h"
#include "cli/mesh_file.h"
#include "cli/ply_writer.h"
#include "cli/progress_log.h"
#include "core/atmospheric/simulation/atmospheric_simulation.h"
#include "core/bake/exr_writer.h"
#include "core/bake/pbr_bake.h"

namespace corrode::cli {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

Json count(std::size_t n) { return Json(static_cast<std::uint64_t>(n)); }

Json report_json(const AtmosphericReport& r) {
  return Json::object()
      .set("target_mass_g", r.target_mass_g)
      .set("lost_mass_g", r.lost_mass_g)
      .set("area_m2", r.area_m2)
      .set("corroded_area_m2", r.corroded_area_m2)
      .set("hole_area_m2", r.hole_area_m2)
      .set("galvanic_factor", r.galvanic_factor)
      .set("is_protected", r.is_protected)
      .set("start_points", count(r.start_points))
      .set("initial_start_points", count(r.initial_start_points))
      .set("holes", count(r.holes))
      .set("steps", count(r.steps))
      .set("texels", count(r.texels))
      .set("seam_links", count(r.seam_links))
      .set("overlapping_texels", count(r.overlapping_texels))
      .set("contact_faces", count(r.contact_faces))
      .set("aeration_faces", count(r.aeration_faces))
      .set("max_loss_m", r.max_loss_m)
      .set("mean_loss_m", r.mean_loss_m)
      .set("exhausted", r.exhausted)
      .set("law", r.law);
}

Json settings_json(const AtmosphericCommand& command) {
  const AtmosphericSettings& s = command.settings;
  Json partners = Json::array();
  for (const PartnerFile& p : command.partners)
    partners.push(Json::object().set("file", p.path).set("metal", p.metal).set("nobility", p.nobility));
  Json occluders = Json::array();
  for (const std::string& o : command.occluders) occluders.push(o);
  return Json::object()
      .set("years", s.years)
      .set("corrosivity", command.corrosivity)
      .set("law", s.law.describe())
      .set("thickness", s.thickness)
      .set("start_points", s.start_points)
      .set("mode", s.pitting ? "pitting" : "uniform")
      .set("pitting_factor", s.pitting_factor)
      .set("resolution", s.resolution)
      .set("seed", static_cast<std::uint64_t>(s.seed))
      .set("metal", command.metal)
      .set("nobility", s.galvanic.nobility)
      .set("partners", std::move(partners))
      .set("occluders", std::move(occluders))
      .set("threads", command.threads > 0 ? Json(command.threads) : Json("all"));
}

// The file name stem of a bake: the input's name with anything but letters, digits, '.', '_'
// and '-' replaced, no leading dot.
std::string safe_stem(const std::string& name) {
  std::string out;
  for (char c : name)
    out += (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.') ? c : '_';
  while (!out.empty() && out.front() == '.') out.erase(out.begin());
  for (std::size_t dots; (dots = out.find("..")) != std::string::npos;) {
    out[dots] = '_';  // ".." -> "_", without replace(), which GCC 12 at -O3 warns about wrongly
    out.erase(dots + 1, 1);
  }
  return out.empty() ? "object" : out;
}

// The run's maps through the baker (docs/baking.md): texel layers, no per-vertex ones, so the
// rust edges are the walk's own; the look of --steel, --relief, --feature-scale and --tone.
PbrBakeResult bake_run_maps(const AtmosphericCommand& command, const UvMeshFile& input, const TexelImage& maps,
                            Progress& progress) {
  PbrBakeRequest r;
  for (std::size_t k = 0; k < maps.channels.size(); ++k)
    r.texel_layers.push_back({maps.channel_names[k], maps.width, maps.height, maps.channels[k]});
  r.width = r.height = command.bake_resolution > 0 ? command.bake_resolution : maps.width;
  r.directory = *command.bake_dir;
  r.name = safe_stem(std::filesystem::path(command.input).stem().string());
  r.exr = command.bake_exr;
  r.png = command.bake_png;
  r.layers_exr = false;  // the run's own NAME_rust.exr holds them
  r.presets = command.bake_presets;
  r.look = command.bake_look;  // its metres_per_unit is 1: the mesh file is in metres
  return bake_pbr(input.mesh, input.uvs, r, progress);
}

void create_output_dir(const std::string& dir) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error || !std::filesystem::is_directory(dir))
    throw std::runtime_error("cannot create output directory '" + dir + "'" +
                             (error ? ": " + error.message() : std::string()));
}

}  // namespace

AtmosphericOutputs atmospheric_outputs(const AtmosphericCommand& command) {
  const std::filesystem::path dir(command.output_dir);
  const std::string name = std::filesystem::path(command.input).stem().string();
  return {(dir / (name + "_rust.exr")).string(), (dir / (name + "_rust.ply")).string(),
          (dir / (name + "_report.json")).string()};
}

void run_atmospheric(const AtmosphericCommand& command, std::ostream* log) {
  const Clock::time_point start = Clock::now();
  std::unique_ptr<tbb::global_control> thread_limit;
  if (command.threads > 0)
    thread_limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                         static_cast<std::size_t>(command.threads));

  const UvMeshFile input = read_uv_mesh_file(command.input);
  std::vector<GalvanicPartner> partners;
  for (const PartnerFile& p : command.partners) partners.push_back({read_mesh_file(p.path), p.nobility});
  std::vector<SurfaceMesh> occluders;
  for (const std::string& path : command.occluders) occluders.push_back(read_mesh_file(path));
  const double read_seconds = seconds_since(start);
  // Before the long run, so an unwritable DIR fails at once.
  create_output_dir(command.output_dir);
  const AtmosphericOutputs out = atmospheric_outputs(command);

  const Clock::time_point simulate_start = Clock::now();
  Progress progress = stage_logger(log);
  const AtmosphericResult result =
      simulate_atmospheric(input.mesh, input.uvs, partners, occluders, command.settings, progress);
  const double simulate_seconds = seconds_since(simulate_start);

  const Clock::time_point write_start = Clock::now();
  write_exr(out.exr, result.maps);
  // Property names as the add-on's POINT attributes (rust_loss, rust_hole, ...).
  std::vector<PlyProperty> properties;
  for (std::size_t i = 0; i < result.vertex_names.size() && i < result.vertex_values.size(); ++i)
    properties.push_back({"rust_" + result.vertex_names[i], result.vertex_values[i]});
  write_ply(out.ply, input.mesh.positions(), input.mesh.triangles(), properties);
  const double write_seconds = seconds_since(write_start);

  Json baked = Json::array();
  double bake_seconds = 0;
  if (command.bake_dir) {
    const Clock::time_point bake_start = Clock::now();
    create_output_dir(*command.bake_dir);
    const PbrBakeResult bake = bake_run_maps(command, input, result.maps, progress);
    for (const BakedFile& f : bake.files) baked.push(Json::object().set("kind", f.kind).set("format", f.format).set("path", f.path));
    bake_seconds = seconds_since(bake_start);
  }

  Json channels = Json::array();
  for (const std::string& c : result.maps.channel_names) channels.push(c);
  const Json report = Json::object()
                          .set("corrode_version", version())
                          .set("command", "atmospheric")
                          .set("input", command.input)
                          .set("outputs", Json::object().set("exr", out.exr).set("ply", out.ply).set("report", out.report))
                          .set("baked", std::move(baked))
                          .set("vertices", count(input.mesh.vertex_count()))
                          .set("triangles", count(input.mesh.triangle_count()))
                          .set("map_size", Json::array({result.maps.width, result.maps.height}))
                          .set("channels", std::move(channels))
                          .set("settings", settings_json(command))
                          .set("report", report_json(result.report))
                          .set("timings_seconds", Json::object()
                                                      .set("read", read_seconds)
                                                      .set("simulate", simulate_seconds)
                                                      .set("write", write_seconds)
                                                      .set("bake", bake_seconds)
                                                      .set("total", seconds_since(start)));
  write_text_file(out.report, report.dump());

  if (log) {
    const AtmosphericReport& r = result.report;
    if (r.overlapping_texels > 0)
      *log << "corrode: warning: " << r.overlapping_texels
           << " texels lie in more than one triangle (overlapping UVs)" << std::endl;
    if (r.exhausted) *log << "corrode: warning: the metal is eaten through before the target mass" << std::endl;
    *log << "corrode: lost " << r.lost_mass_g << " g of " << r.target_mass_g << " g; wrote " << out.exr << ", "
         << out.ply << ", " << out.report << std::endl;
  }
}

}  // namespace corrode::cli
