#include "cli/fields_command.h"

#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "cli/json_report.h"
#include "cli/mesh_file.h"
#include "cli/ply_writer.h"
#include "cli/progress_log.h"
#include "core/fields/environment_fields.h"

#ifndef CORRODE_VERSION
#define CORRODE_VERSION "unknown"
#endif

namespace corrode::cli {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

Json vector_json(const Vec3& v) { return Json::array({v.x, v.y, v.z}); }

Json stats_json(std::span<const float> values) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, sum = 0;
  for (const float x : values) {
    lo = std::min(lo, static_cast<double>(x));
    hi = std::max(hi, static_cast<double>(x));
    sum += x;
  }
  Json stats = Json::object();
  if (values.empty()) return stats.set("min", Json()).set("max", Json()).set("mean", Json());
  return stats.set("min", lo).set("max", hi).set("mean", sum / static_cast<double>(values.size()));
}

Json settings_json(const FieldsCommand& command, const EnvironmentFields& fields) {
  const FieldSettings& s = command.settings;
  Json currents = Json::array();
  for (const Current& c : s.currents)
    currents.push(Json::object()
                      .set("direction", vector_json(c.direction))
                      .set("intensity", c.intensity)
                      .set("spread_degrees", c.spread_degrees));
  Json occluders = Json::array();
  for (const std::string& o : command.occluders) occluders.push(o);
  return Json::object()
      .set("up", vector_json(s.up))
      .set("currents", std::move(currents))
      .set("current_samples", s.current_samples)
      .set("occluders", std::move(occluders))
      .set("seed", static_cast<std::uint64_t>(s.seed))
      .set("salt_scale", fields.salt_scale)
      .set("curvature_radius", s.curvature_radius)
      .set("max_accessibility", fields.max_accessibility)
      .set("accessibility_rays", s.accessibility_rays)
      .set("share_rays", s.share_rays)
      .set("threads", command.threads > 0 ? Json(command.threads) : Json("all"));
}

}  // namespace

const char* version() { return CORRODE_VERSION; }

void run_fields(const FieldsCommand& command, std::ostream* log) {
  const Clock::time_point start = Clock::now();
  std::unique_ptr<tbb::global_control> thread_limit;
  if (command.threads > 0)
    thread_limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                         static_cast<std::size_t>(command.threads));

  const SurfaceMesh mesh = read_mesh_file(command.input);
  std::vector<SurfaceMesh> occluders;
  for (const std::string& path : command.occluders) occluders.push_back(read_mesh_file(path));
  const double read_seconds = seconds_since(start);

  const Clock::time_point compute_start = Clock::now();
  Progress progress = stage_logger(log);
  const EnvironmentFields fields = compute_environment_fields(mesh, occluders, command.settings, progress);
  const double compute_seconds = seconds_since(compute_start);

  // Property names of the data contract (ARCHITECTURE.md, "Fields").
  std::vector<std::pair<std::string, const VertexRow*>> columns = {
      {"curvature_max", &fields.curvature_max},
      {"curvature_gaussian", &fields.curvature_gaussian},
      {"curvature_mean", &fields.curvature_mean},
      {"accessibility", &fields.accessibility},
      {"orientation", &fields.orientation}};
  for (std::size_t k = 0; k < fields.current.size(); ++k)
    columns.emplace_back("current_" + std::to_string(k + 1), &fields.current[k]);
  columns.emplace_back("salt", &fields.salt);

  const Clock::time_point write_start = Clock::now();
  std::vector<PlyProperty> properties;
  for (const auto& [name, values] : columns) properties.push_back({name, *values});
  write_ply(command.output, mesh.positions(), mesh.triangles(), properties);
  const double write_seconds = seconds_since(write_start);

  if (command.json) {
    std::size_t degenerate = 0;
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) degenerate += mesh.is_degenerate(t);
    Json field_stats = Json::object();
    for (const auto& [name, values] : columns) field_stats.set(name, stats_json(*values));
    const Json report = Json::object()
                            .set("corrode_version", version())
                            .set("command", "fields")
                            .set("input", command.input)
                            .set("output", command.output)
                            .set("vertices", static_cast<std::uint64_t>(mesh.vertex_count()))
                            .set("triangles", static_cast<std::uint64_t>(mesh.triangle_count()))
                            .set("degenerate_triangles", static_cast<std::uint64_t>(degenerate))
                            .set("bounding_diagonal", mesh.bounding_diagonal())
                            .set("settings", settings_json(command, fields))
                            .set("fields", std::move(field_stats))
                            .set("timings_seconds", Json::object()
                                                        .set("read", read_seconds)
                                                        .set("fields", compute_seconds)
                                                        .set("write", write_seconds)
                                                        .set("total", seconds_since(start)));
    write_text_file(*command.json, report.dump());
  }
  if (log) *log << "corrode: wrote " << command.output << std::endl;
}

}  // namespace corrode::cli
