// corrode_bench: wall time and throughput of each environment-field stage on generated meshes
// of about 10k, 100k, 1M and 4M triangles and a scene of several objects, with the ray stages set
// beside a bare replay of their identical rays (ray_replay.h) so the share of time spent outside
// Embree is visible. Stages: mesh ingest (raw arrays to a validated SurfaceMesh, as the Python
// binding does), curvature, the ray scene, accessibility, currents, salt, all fields, the
// tendencies of seed 000 sect. 4.1 and the whole seawater run; and the non-ray stages' share of
// the fields' time, all of them timed in turn in one process ("share").
//
//   corrode_bench [--sizes 10k,100k,1m,scene (default); also 4m, 1m-shuffled, or none]
//                 [--stages ingest,curvature,...] [--json build/bench.json] [--threads N]
//                 [--no-share-rays]
//
// --stages runs only those stages (and what they need: the scene for the ray stages, the fields
// for tendencies), so that tests/bench/run_suite.py can run each (mesh, stage) in a
// process of its own and read its peak memory. --no-share-rays runs the ray stages as
// FieldSettings::share_rays = false does: every vertex traces all of its samples.
#include <sys/resource.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "core/fields/accessibility.h"
#include "core/fields/current.h"
#include "core/fields/curvature.h"
#include "core/fields/environment_fields.h"
#include "core/fields/ray_sharing.h"
#include "core/fields/salt_noise.h"
#include "core/fields/visit_frame.h"
#include "core/mesh/mesh_arrays.h"
#include "core/mesh/shape_generators.h"
#include "core/mesh/spatial_order.h"
#include "core/rays/ray_scene.h"
#include "core/seawater/simulation/seawater_simulation.h"
#include "core/seawater/tendency.h"
#include "ray_replay.h"
#include "stopwatch.h"

namespace corrode::bench {
namespace {

struct Case {
  std::string name;
  SurfaceMesh mesh;
  std::vector<SurfaceMesh> occluders;
};

struct Row {
  std::string mesh;
  std::size_t triangles = 0, vertices = 0;  // triangles of every mesh; vertices of the object
  std::size_t all_vertices = 0;              // of the object and its occluders: the memory budget's
  std::string stage;
  Seconds time;          // the stage
  double rays = 0;       // rays traced by the stage, 0 for stages without rays
  Seconds raw;           // replay of the same rays with the same query
  Seconds raw_occluded;  // replay of the same rays with occlusion queries
  std::string raw_query;
  std::size_t peak_rss = 0;  // the process's max resident set right after the stage's first run
  // "non-ray share" only: each non-ray stage's time and the fields', timed in turn (time: their sum).
  std::vector<std::pair<std::string, Seconds>> parts;
  Seconds fields;
};

constexpr Seconds kNever{1e300, 1e300};

// The process's peak resident set so far, bytes (Linux gives ru_maxrss in KiB). Read right after
// a stage's first run, before the bench's replay buffers exist, it bounds what the stage needed.
std::size_t peak_rss() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<std::size_t>(usage.ru_maxrss) * 1024;
}

Seconds timed(const std::function<void()>& fn) {
  const Stopwatch watch;
  fn();
  return watch.elapsed();
}

// The fastest of `reps` runs: on a shared machine, the one least disturbed by other work.
Seconds timed(int reps, const std::function<void()>& fn) {
  Seconds best = kNever;
  for (int r = 0; r < reps; ++r) best = fastest(best, timed(fn));
  return best;
}

// Enough repetitions of a stage that took `first` to fill about a second, at least 3; stages of
// more than a second (the 1M and 4M meshes) run twice, the first run included.
int repetitions(const Seconds& first) {
  if (first.wall > 1.0) return 1;
  return std::clamp(static_cast<int>(1.0 / std::max(first.wall, 1e-6)), 3, 15);
}

// The ray stages alternate with their replay, at least five pairs under a second: on this
// host a stage's fastest of three still varied by 5 % from one process to the next (it makes
// fresh buffers each time, the replay's are made untimed), which moved the ratio by as much.
int ray_stage_repetitions(const Seconds& first) {
  return first.wall > 1.0 ? 1 : std::max(5, repetitions(first));
}

// Tori of 2 * major * minor triangles (tube radius 0.35 of the ring radius), and a scene: the
// 100k torus among four other generated objects that shadow it and bound its accessibility (a
// sphere in its hole, a box beside it, an ellipsoid above, the ground plane under it).
// One at a time: the 4M torus alone takes about a gigabyte.
Case make_case(const std::string& size) {
  if (size == "10k") return {"torus 10k", shapes::torus(1.0, 0.35, 100, 50), {}};
  if (size == "100k") return {"torus 100k", shapes::torus(1.0, 0.35, 316, 158), {}};
  if (size == "1m") return {"torus 1m", shapes::torus(1.0, 0.35, 1000, 500), {}};
  if (size == "4m") return {"torus 4m", shapes::torus(1.0, 0.35, 2000, 1000), {}};
  if (size == "1m-shuffled")
    return {"torus 1m shuffled", shapes::with_shuffled_vertices(shapes::torus(1.0, 0.35, 1000, 500)), {}};
  if (size == "scene")
    return {"scene 5 objects", shapes::torus(1.0, 0.35, 316, 158),
            {shapes::icosphere(0.5, 5), shapes::translated(shapes::box(0.6, 3.0, 1.5, 30), {1.9, 0, 0}),
             shapes::translated(shapes::ellipsoid(0.8, 0.5, 0.3, 64, 128), {-0.4, 0.3, 1.0}),
             shapes::translated(shapes::plane(6.0, 100), {0, 0, -0.4})}};
  std::fprintf(stderr, "unknown size '%s' (use 10k, 100k, 1m, 4m, scene, 1m-shuffled)\n", size.c_str());
  std::exit(2);
}

// The mesh as the Python binding receives it: float32 (N, 3) positions, int32 (M, 3) indices.
struct RawArrays {
  std::vector<float> positions;
  std::vector<std::int32_t> triangles;
};

RawArrays raw_arrays(const SurfaceMesh& mesh) {
  RawArrays raw;
  raw.positions.reserve(3 * mesh.vertex_count());
  for (const Vec3& p : mesh.positions())
    for (int k = 0; k < 3; ++k) raw.positions.push_back(static_cast<float>(p[k]));
  raw.triangles.reserve(3 * mesh.triangle_count());
  for (const Triangle& t : mesh.triangles())
    for (std::uint32_t i : t) raw.triangles.push_back(static_cast<std::int32_t>(i));
  return raw;
}

// Mesh ingest as the Python binding does it (native/python/array_input.cpp calls the same
// function): widen the positions, range-check and narrow the indices, then build and validate
// the SurfaceMesh (connectivity, normals, bounds).
SurfaceMesh ingest(const RawArrays& raw) {
  return mesh_from_flat_arrays(std::span<const float>(raw.positions),
                               std::span<const std::int32_t>(raw.triangles));
}

FieldSettings bench_settings(bool share_rays) {
  FieldSettings s;  // 32 accessibility rays, 16 current samples
  s.share_rays = share_rays;
  s.currents = {{{1, 0, -0.2}, 1.0, 15.0}, {{0, 1, -0.2}, 0.8, 15.0}, {{-1, -1, 0.1}, 0.5, 25.0}};
  s.seed = 2024;
  return s;
}

std::size_t count_mismatches(std::span<const float> a, std::span<const float> b, float tolerance) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!(std::abs(a[i] - b[i]) <= tolerance)) ++n;
  return n;
}

// Stage keys for --stages, in run order.
const std::vector<std::string> kStages = {"ingest", "curvature", "scene",      "accessibility",
                                          "currents", "salt",     "fields",     "tendencies",
                                          "seawater", "share"};

// Rounds of the non-ray share: each round times every part once; enough rounds for about 6 s,
// at least 3 (the 4M torus's fields take 4 s), at most 15.
int share_rounds(const Seconds& first_round) {
  return std::clamp(static_cast<int>(6.0 / std::max(first_round.wall, 1e-6)), 3, 15);
}

std::vector<Row> run_case(const Case& c, const std::set<std::string>& stages, bool share_rays) {
  const auto want = [&](const char* key) { return stages.count(key) != 0; };
  const FieldSettings settings = bench_settings(share_rays);
  const SurfaceMesh& mesh = c.mesh;
  const double diagonal = mesh.bounding_diagonal();
  const double max_radius = 0.05 * diagonal;
  Progress progress;
  auto span = [&](const char* stage) { return Progress::Span(progress, 0, 1, stage); };
  std::vector<Row> rows;
  auto row = [&](std::string stage) {
    Row r;
    r.mesh = c.name;
    r.triangles = mesh.triangle_count();
    for (const SurfaceMesh& o : c.occluders) r.triangles += o.triangle_count();
    r.vertices = mesh.vertex_count();
    r.all_vertices = r.vertices;
    for (const SurfaceMesh& o : c.occluders) r.all_vertices += o.vertex_count();
    r.stage = std::move(stage);
    return r;
  };
  auto simple = [&](std::string stage, const std::function<void()>& fn) {
    Row r = row(std::move(stage));
    const Seconds first = timed(fn);
    r.peak_rss = peak_rss();
    r.time = fastest(first, timed(repetitions(first), fn));
    return r;
  };
  // The stages that trace nothing, timed alone below and in turn with the fields ("share").
  const auto curvature_stage = [&] {
    return compute_curvature_rows(mesh, settings.curvature_radius, span("curvature"));
  };
  const auto salt_stage = [&] { return compute_salt(mesh, diagonal / 4, settings.seed, span("salt")); };
  const TendencyWeights weights = table2_weights();  // Table 2, for the first current (sect. 4.1)
  const auto tendencies_stage = [&](const EnvironmentFields& of) { return tendencies(of, 0, weights); };

  if (want("ingest")) {
    const RawArrays raw = raw_arrays(mesh);
    std::size_t vertices = 0;
    rows.push_back(simple("mesh ingest", [&] { vertices += ingest(raw).vertex_count(); }));
    if (vertices == 0) std::fprintf(stderr, "warning: empty ingest\n");
  }
  if (want("curvature")) {
    rows.push_back(simple("curvature", [&] { curvature_stage(); }));
  }
  std::unique_ptr<RayScene> scene;
  if (want("scene") || want("accessibility") || want("currents")) {
    // Repeated like the other stages when it is the stage asked for: the first build in a
    // process also starts Embree's and TBB's threads and touches fresh pages (a 10k build takes
    // 5 ms the first time, 1.3 ms after), which is no cost per vertex. Built once when the ray
    // stages only need it, so that their peak memory is not that of the builds before.
    Row r = row("scene build");
    const auto build = [&] {
      scene.reset();  // one scene at a time: the 4M torus's takes 300 MB
      scene = std::make_unique<RayScene>(mesh, c.occluders);
    };
    const Seconds first = timed(build);
    r.peak_rss = peak_rss();
    r.time = want("scene") ? fastest(first, timed(repetitions(first), build)) : first;
    rows.push_back(r);
  }
  double ray_count = 0;
  // The stages' visiting order, for the replays (the stages compute their own, timed).
  const LargeVector<std::uint32_t> order =
      want("accessibility") || want("currents") ? spatial_order(mesh) : LargeVector<std::uint32_t>{};
  // And the rays the stages share on dense meshes (core/fields/ray_sharing.h), for the replays.
  const RaySharing sharing =
      order.empty() || !share_rays ? RaySharing{} : plan_ray_sharing(mesh, order, max_radius);
  // The plan a stage makes for itself, with the mesh's copy in the visiting order where it
  // shares rays, as compute_environment_fields does (none without sharing).
  const auto stage_plan = [&](std::span<const std::uint32_t> visit, std::optional<VisitFrame>& frame) {
    return share_rays ? plan_ray_sharing(mesh, visit, max_radius, &frame) : RaySharing{};
  };
  if (want("accessibility")) {
    Row r = row("accessibility");
    VertexRow field;
    // As compute_environment_fields runs it: the visiting order and the sharing plan made in
    // the stage (the fields make them once for every ray stage).
    auto stage = [&] {
      const LargeVector<std::uint32_t> visit = spatial_order(mesh);
      std::optional<VisitFrame> frame;
      const RaySharing plan = stage_plan(visit, frame);
      field = compute_accessibility(mesh, *scene, max_radius, settings.accessibility_rays,
                                    settings.seed, span("accessibility"), visit,
                                    share_rays ? &plan : nullptr, frame ? &*frame : nullptr);
    };
    // Stage and replay alternate so that load from elsewhere falls on both alike.
    const Seconds first = timed(stage);
    r.peak_rss = peak_rss();
    const int reps = ray_stage_repetitions(first);
    r.time = r.raw = r.raw_occluded = kNever;
    for (int k = 0; k < reps; ++k) {
      r.time = fastest(r.time, timed(stage));
      const Replay replay = sharing.active()
                                ? replay_accessibility_shared(mesh, *scene, max_radius,
                                                              settings.accessibility_rays, settings.seed,
                                                              order, sharing)
                                : replay_accessibility(mesh, *scene, max_radius,
                                                       settings.accessibility_rays, settings.seed, order);
      r.raw = fastest(r.raw, replay.closest);
      r.raw_occluded = fastest(r.raw_occluded, replay.occluded);
      r.rays = static_cast<double>(replay.rays);
      if (k == 0) {
        if (const std::size_t bad = count_mismatches(field, replay.field, 0.0f))
          std::fprintf(stderr, "warning: %s accessibility differs from its replay at %zu "
                       "vertices\n", c.name.c_str(), bad);
      }
    }
    r.raw_query = "closest-hit";
    ray_count += r.rays;
    rows.push_back(r);
  }
  if (want("currents")) {
    Row r = row("currents (3)");
    const std::size_t k_count = settings.currents.size();
    std::vector<VertexRow> fields(k_count);
    std::vector<std::uint64_t> seeds;
    for (std::size_t k = 0; k < k_count; ++k) seeds.push_back(settings.seed + k);
    // The visiting order computed once for the three, and the three in one call, as
    // compute_environment_fields does.
    auto stage = [&] {
      const LargeVector<std::uint32_t> visit = spatial_order(mesh);
      std::optional<VisitFrame> frame;
      const RaySharing plan = stage_plan(visit, frame);
      fields = compute_currents(mesh, *scene, settings.currents, settings.current_samples, seeds,
                                span("currents"), visit, share_rays ? &plan : nullptr,
                                frame ? &*frame : nullptr);
    };
    const Seconds first = timed(stage);
    r.peak_rss = peak_rss();
    const int reps = ray_stage_repetitions(first);
    r.time = r.raw = kNever;
    for (int rep = 0; rep < reps; ++rep) {
      r.time = fastest(r.time, timed(stage));
      Seconds replay_time;
      double rays = 0;
      for (std::size_t k = 0; k < k_count; ++k) {
        const Replay replay =
            sharing.active()
                ? replay_current_shared(mesh, *scene, settings.currents[k], settings.current_samples,
                                        settings.seed + k, order, sharing)
                : replay_current(mesh, *scene, settings.currents[k], settings.current_samples,
                                 settings.seed + k, order);
        replay_time += replay.occluded;
        rays += static_cast<double>(replay.rays);
        if (rep == 0) {
          if (const std::size_t bad = count_mismatches(fields[k], replay.field, 1e-5f))
            std::fprintf(stderr, "warning: %s current %zu differs from its replay at %zu "
                         "vertices\n", c.name.c_str(), k + 1, bad);
        }
      }
      r.raw = fastest(r.raw, replay_time);
      r.rays = rays;
    }
    r.raw_occluded = r.raw;
    r.raw_query = "occluded";
    ray_count += r.rays;
    rows.push_back(r);
  }
  if (want("salt")) {
    rows.push_back(simple("salt", [&] { salt_stage(); }));
  }
  EnvironmentFields fields;
  Seconds fields_time;
  if (want("fields")) {
    Row r = simple("all fields", [&] {
      fields = compute_environment_fields(mesh, c.occluders, settings, progress);
    });
    r.rays = ray_count;
    fields_time = r.time;
    rows.push_back(r);
  }
  if (want("tendencies")) {
    // Table 2's weighted sums over the normalised fields, for the first current (sect. 4.1).
    if (fields.accessibility.empty())
      fields = compute_environment_fields(mesh, c.occluders, settings, progress);
    float checksum = 0;
    rows.push_back(simple("tendencies", [&] {
      const auto t = tendencies_stage(fields);
      checksum += t[0].empty() ? 0.0f : t[0][0];
    }));
    if (!std::isfinite(checksum)) std::fprintf(stderr, "warning: non-finite tendency\n");
  }
  if (want("share")) {
    // The non-ray stages' share of the fields' time, their timings taken in turn in this one
    // process, round after round, the fastest of each kept: a share made of times from separate
    // processes moved with the host's speed between them (a fifth, in one run of the suite).
    Row r = row("non-ray share");
    const RawArrays raw = raw_arrays(mesh);
    EnvironmentFields round_fields;
    std::size_t checksum = 0;
    const std::vector<std::pair<std::string, std::function<void()>>> parts = {
        {"mesh ingest", [&] { checksum += ingest(raw).vertex_count(); }},
        {"curvature", [&] { checksum += curvature_stage().gaussian.size(); }},
        {"salt", [&] { checksum += salt_stage().size(); }},
        {"all fields", [&] { round_fields = compute_environment_fields(mesh, c.occluders, settings, progress); }},
        {"tendencies", [&] { checksum += tendencies_stage(round_fields)[0].size(); }}};
    std::vector<Seconds> best(parts.size(), kNever);
    const auto round = [&] {
      const Stopwatch watch;
      for (std::size_t k = 0; k < parts.size(); ++k) best[k] = fastest(best[k], timed(parts[k].second));
      return watch.elapsed();
    };
    const int rounds = share_rounds(round());
    for (int k = 1; k < rounds; ++k) round();
    if (checksum == 0) std::fprintf(stderr, "warning: empty share stages\n");
    for (std::size_t k = 0; k < parts.size(); ++k) {
      if (parts[k].first == "all fields") {
        r.fields = best[k];
        continue;
      }
      r.parts.emplace_back(parts[k].first, best[k]);
      r.time += best[k];
    }
    rows.push_back(r);
  }
  if (want("seawater")) {
    // The whole seawater model (seed 000): the same fields, the surface graph, 69 L-system steps
    // and the transfer back, measured once: at 1M triangles a run takes seconds. "beyond fields"
    // is its time less the fields' measured in this process.
    SeawaterSettings seawater;
    seawater.fields = settings;
    seawater.seed = settings.seed;
    Row r = row("seawater (69)");
    r.time = timed([&] { simulate_seawater(mesh, c.occluders, seawater, progress); });
    r.peak_rss = peak_rss();
    // The fields once more in this process when they were not asked for, so that the difference
    // is between two timings taken side by side.
    if (!want("fields"))
      fields_time = timed([&] { compute_environment_fields(mesh, c.occluders, settings, progress); });
    Row beyond = row("  beyond fields");
    beyond.time = {r.time.wall - fields_time.wall, r.time.cpu - fields_time.cpu};
    rows.push_back(r);
    rows.push_back(beyond);
  }
  return rows;
}

std::string number(const char* format, double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, format, x);
  return buf;
}

std::string format_row(const Row& r) {
  const bool rays = r.rays > 0, raw = r.raw.wall > 0;
  char line[320];
  std::snprintf(line, sizeof line,
                "%-18s %9zu %8zu  %-14s %8.4f %8.4f %8.3f %8s %8s %6s %6s %8s  %s", r.mesh.c_str(),
                r.triangles, r.vertices, r.stage.c_str(), r.time.wall, r.time.cpu,
                static_cast<double>(r.vertices) / r.time.wall / 1e6,
                rays ? number("%8.2f", r.rays / r.time.wall / 1e6).c_str() : "",
                raw ? number("%8.2f", r.rays / r.raw.wall / 1e6).c_str() : "",
                raw ? number("%5.0f%%", 100.0 * r.raw.wall / r.time.wall).c_str() : "",
                raw ? number("%5.0f%%", 100.0 * r.raw.cpu / r.time.cpu).c_str() : "",
                raw ? number("%8.2f", r.rays / r.raw_occluded.wall / 1e6).c_str() : "",
                r.raw_query.c_str());
  return line;
}

std::string json_number(double x) {
  if (!std::isfinite(x)) return "null";
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

void write_json(const std::string& path, int threads, const std::vector<Row>& rows) {
  const std::filesystem::path p(path);
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
  std::ofstream out(p);
  out << "{\n  \"threads\": " << threads << ",\n  \"embree_api\": " << CORRODE_EMBREE_MAJOR
      << ",\n  \"rows\": [\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    out << "    {\"mesh\": \"" << r.mesh << "\", \"triangles\": " << r.triangles
        << ", \"vertices\": " << r.vertices << ", \"all_vertices\": " << r.all_vertices
        << ", \"stage\": \"" << r.stage
        << "\", \"seconds\": " << json_number(r.time.wall)
        << ", \"cpu_seconds\": " << json_number(r.time.cpu)
        << ", \"vertices_per_s\": " << json_number(static_cast<double>(r.vertices) / r.time.wall)
        << ", \"peak_rss_bytes\": " << r.peak_rss;
    if (r.rays > 0) {
      out << ", \"rays\": " << json_number(r.rays)
          << ", \"mrays_per_s\": " << json_number(r.rays / r.time.wall / 1e6);
    }
    if (!r.parts.empty()) {
      out << ", \"fields_seconds\": " << json_number(r.fields.wall) << ", \"parts\": {";
      for (std::size_t k = 0; k < r.parts.size(); ++k)
        out << (k ? ", " : "") << "\"" << r.parts[k].first << "\": " << json_number(r.parts[k].second.wall);
      out << "}";
    }
    if (r.raw.wall > 0) {
      out << ", \"raw_query\": \"" << r.raw_query << "\""
          << ", \"raw_seconds\": " << json_number(r.raw.wall)
          << ", \"raw_cpu_seconds\": " << json_number(r.raw.cpu)
          << ", \"raw_mrays_per_s\": " << json_number(r.rays / r.raw.wall / 1e6)
          << ", \"ratio\": " << json_number(r.raw.wall / r.time.wall)
          << ", \"ratio_cpu\": " << json_number(r.raw.cpu / r.time.cpu)
          << ", \"raw_occluded_mrays_per_s\": " << json_number(r.rays / r.raw_occluded.wall / 1e6);
    }
    out << "}" << (i + 1 < rows.size() ? "," : "") << "\n";
  }
  out << "  ]\n}\n";
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> parts;
  std::stringstream in(s);
  for (std::string part; std::getline(in, part, ',');)
    if (!part.empty()) parts.push_back(part);
  return parts;
}

int run(int argc, char** argv) {
  std::vector<std::string> sizes = {"10k", "100k", "1m", "scene"};  // 4m on request
  std::set<std::string> stages(kStages.begin(), kStages.end());
  std::string json = "build/bench.json";
  int threads = 0;
  bool share_rays = true;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--sizes" && has_value) {
      sizes = split(argv[++i]);
    } else if (arg == "--stages" && has_value) {
      stages.clear();
      for (const std::string& s : split(argv[++i])) {
        if (std::find(kStages.begin(), kStages.end(), s) == kStages.end()) {
          std::fprintf(stderr, "unknown stage '%s'\n", s.c_str());
          return 2;
        }
        stages.insert(s);
      }
    } else if (arg == "--json" && has_value) {
      json = argv[++i];
    } else if (arg == "--threads" && has_value) {
      threads = std::atoi(argv[++i]);
    } else if (arg == "--no-share-rays") {
      share_rays = false;
    } else {
      std::fprintf(stderr,
                   "usage: corrode_bench [--sizes 10k,100k,1m,4m,scene,1m-shuffled] [--stages ingest,curvature,"
                   "scene,accessibility,currents,salt,fields,tendencies,seawater,share] [--json PATH] "
                   "[--threads N] [--no-share-rays]\n");
      return 2;
    }
  }
  std::optional<tbb::global_control> limit;
  if (threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, threads);
  const int concurrency = tbb::this_task_arena::max_concurrency();

  RayScene warm_up(shapes::plane(1.0, 1), {});  // creates the Embree device outside the timings
  std::printf("corrode_bench: %d threads, Embree API %d. Mrays/s from wall time; raw = bare "
              "replay of the stage's identical rays;\nratio = raw time / stage time (wall, and "
              "cpu = process CPU time); raw occl = the same rays as occlusion queries\n\n",
              concurrency, CORRODE_EMBREE_MAJOR);
  std::printf("%-18s %9s %8s  %-14s %8s %8s %8s %8s %8s %6s %6s %8s  %s\n", "mesh", "tris",
              "verts", "stage", "wall s", "cpu s", "Mvert/s", "Mrays/s", "raw", "ratio", "cpu",
              "raw occl", "raw query");
  std::vector<Row> all;
  for (const std::string& size : sizes) {
    if (size == "none") continue;  // start-up only: the baseline of run_suite.py's peak memory
    const Case c = make_case(size);
    for (const Row& r : run_case(c, stages, share_rays)) {
      std::printf("%s\n", format_row(r).c_str());
      if (!r.parts.empty()) {
        std::printf("%-18s   ", "");
        for (const auto& [name, t] : r.parts) std::printf(" %s %.4f s,", name.c_str(), t.wall);
        std::printf(" all fields %.4f s: %.1f %%\n", r.fields.wall, 100.0 * r.time.wall / r.fields.wall);
      }
      std::fflush(stdout);
      all.push_back(r);
    }
    std::printf("\n");
  }
  write_json(json, concurrency, all);
  std::printf("written %s\n", json.c_str());
  return 0;
}

}  // namespace
}  // namespace corrode::bench

int main(int argc, char** argv) { return corrode::bench::run(argc, argv); }
