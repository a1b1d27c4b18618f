// corrode_bench_atmospheric: the atmospheric model (seed 001) on a UV-mapped torus of ~100k
// triangles at 512^2, 1024^2 and 2048^2 texels: the texel surface (raster, areas, neighbours
// across the seam) and the whole run, 10 years in C4, uniform and pitting, plus 1 year at 2048^2.
// Cost per corroded texel shows that the walk grows with the rust, not with the map. Each run
// prints a digest of everything it returns (maps, vertex values, report), so a change meant to
// leave results as they are can be checked bit for bit, and the process's peak memory so far.
//
//   corrode_bench_atmospheric [--json build/bench_atmospheric.json] [--threads N]
//                             [--resolutions 512,1024,2048|none]   (none: start-up only)
#include <sys/resource.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "core/atmospheric/simulation/atmospheric_simulation.h"
#include "core/atmospheric/surface/texel_surface.h"
#include "stopwatch.h"

namespace corrode::bench {
namespace {

struct UvTorus {
  SurfaceMesh mesh;
  std::vector<float> uvs;
};

// Torus around +Z (R, r), major x minor quads; UVs unwrapped on the grid (u around the ring,
// v around the tube), so the layout has one seam along each wrap.
UvTorus uv_torus(double R, double r, int major, int minor) {
  std::vector<Vec3> p;
  for (int i = 0; i < major; ++i)
    for (int j = 0; j < minor; ++j) {
      const double u = 2 * M_PI * i / major, v = 2 * M_PI * j / minor;
      p.push_back({(R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v)});
    }
  std::vector<Triangle> t;
  std::vector<float> uv;
  const auto index = [&](int i, int j) { return static_cast<std::uint32_t>((i % major) * minor + (j % minor)); };
  const auto corner = [&](int i, int j) {
    uv.push_back(static_cast<float>(i) / static_cast<float>(major));
    uv.push_back(static_cast<float>(j) / static_cast<float>(minor));
  };
  for (int i = 0; i < major; ++i)
    for (int j = 0; j < minor; ++j) {
      t.push_back({index(i, j), index(i + 1, j), index(i + 1, j + 1)});
      corner(i, j), corner(i + 1, j), corner(i + 1, j + 1);
      t.push_back({index(i, j), index(i + 1, j + 1), index(i, j + 1)});
      corner(i, j), corner(i + 1, j + 1), corner(i, j + 1);
    }
  return {SurfaceMesh(std::move(p), std::move(t)), std::move(uv)};
}

struct Row {
  std::string stage;
  int resolution = 0;
  double seconds = 0, cpu = 0;
  std::size_t texels = 0, corroded = 0, steps = 0;
  std::uint64_t digest = 0;  // of the run's maps, vertex values and report: changes show up here
  double peak_mb = 0;        // the process's peak resident set so far (which stage raised it)
};

double peak_rss_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // kilobytes on Linux
}

// FNV-1a over the bytes of everything a run returns, so a change that alters any output bit
// (not only the timings) shows in the table.
std::uint64_t digest_of(const AtmosphericResult& r) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  const auto add = [&](const void* data, std::size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
  };
  for (const auto& plane : r.maps.channels) add(plane.data(), plane.size() * sizeof(float));
  for (const auto& values : r.vertex_values) add(values.data(), values.size() * sizeof(float));
  const AtmosphericReport& a = r.report;
  for (const double x : {a.target_mass_g, a.lost_mass_g, a.area_m2, a.corroded_area_m2, a.hole_area_m2, a.max_loss_m,
                         a.mean_loss_m})
    add(&x, sizeof x);
  for (const std::size_t x : {a.start_points, a.initial_start_points, a.holes, a.steps, a.texels, a.seam_links})
    add(&x, sizeof x);
  return h;
}

int run(int argc, char** argv) {
  std::string json = "build/bench_atmospheric.json";
  int threads = 0;
  std::vector<int> resolutions = {512, 1024, 2048};
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--json" && i + 1 < argc) {
      json = argv[++i];
    } else if (arg == "--threads" && i + 1 < argc) {
      threads = std::atoi(argv[++i]);
    } else if (arg == "--resolutions" && i + 1 < argc) {
      resolutions.clear();
      std::stringstream list(argv[++i]);
      for (std::string item; std::getline(list, item, ',');)
        if (!item.empty() && item != "none") resolutions.push_back(std::atoi(item.c_str()));
    } else {
      std::fprintf(stderr, "usage: corrode_bench_atmospheric [--json PATH] [--threads N] [--resolutions 512,1024,2048]\n");
      return 2;
    }
  }
  std::optional<tbb::global_control> limit;
  if (threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, threads);
  const UvTorus torus = uv_torus(1.0, 0.35, 316, 158);
  std::printf("corrode_bench_atmospheric: %d threads, torus of %zu triangles (%.2f m^2)\n\n",
              tbb::this_task_arena::max_concurrency(), torus.mesh.triangle_count(), [&] {
                double a = 0;
                for (std::size_t k = 0; k < torus.mesh.triangle_count(); ++k) a += torus.mesh.triangle_area(k);
                return a;
              }());
  std::printf("%-24s %6s %10s %10s %10s %8s %8s %12s  %-16s %8s\n", "stage", "res", "texels", "corroded", "steps", "wall s",
              "cpu s", "us/corroded", "digest", "peak MB");
  std::vector<Row> rows;
  Progress progress;
  const auto print = [&](Row r) {
    r.peak_mb = peak_rss_mb();
    std::printf("%-24s %6d %10zu %10zu %10zu %8.3f %8.3f %12s  %016llx %8.1f\n", r.stage.c_str(), r.resolution, r.texels,
                r.corroded, r.steps, r.seconds, r.cpu,
                r.corroded ? std::to_string(1e6 * r.seconds / static_cast<double>(r.corroded)).substr(0, 7).c_str() : "",
                static_cast<unsigned long long>(r.digest), r.peak_mb);
    std::fflush(stdout);
    rows.push_back(r);
  };
  for (int resolution : resolutions) {
    {
      Row r{"texel surface", resolution};
      const Stopwatch watch;
      const TexelSurface surface(torus.mesh, torus.uvs, resolution, Progress::Span(progress, 0, 1, "texels"));
      const Seconds s = watch.elapsed();
      r.seconds = s.wall, r.cpu = s.cpu, r.texels = surface.count();
      print(r);
    }
    for (const auto& [name, years, pitting] :
         std::vector<std::tuple<const char*, double, bool>>{{"10 a C4 uniform", 10.0, false}, {"10 a C4 pitting", 10.0, true},
                                                           {"1 a C4 uniform", 1.0, false}}) {
      if (years < 10 && resolution != 2048) continue;
      AtmosphericSettings s;
      s.years = years;
      s.law = CorrosionLaw::named("C4");
      s.pitting = pitting;
      s.resolution = resolution;
      s.seed = 2024;
      Row r{std::string("run ") + name, resolution};
      const Stopwatch watch;
      const AtmosphericResult result = simulate_atmospheric(torus.mesh, torus.uvs, {}, {}, s, progress);
      const Seconds t = watch.elapsed();
      r.seconds = t.wall, r.cpu = t.cpu, r.texels = result.report.texels, r.steps = result.report.steps;
      r.digest = digest_of(result);
      r.corroded = static_cast<std::size_t>(std::llround(result.report.corroded_area_m2 / result.report.area_m2 *
                                                         static_cast<double>(result.report.texels)));
      print(r);
    }
  }
  const std::filesystem::path p(json);
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
  std::ofstream out(p);
  out << "{\n  \"threads\": " << tbb::this_task_arena::max_concurrency() << ",\n  \"triangles\": "
      << torus.mesh.triangle_count() << ",\n  \"vertices\": " << torus.mesh.vertex_count() << ",\n  \"rows\": [\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    out << "    {\"stage\": \"" << r.stage << "\", \"resolution\": " << r.resolution << ", \"seconds\": " << r.seconds
        << ", \"cpu_seconds\": " << r.cpu << ", \"texels\": " << r.texels << ", \"corroded_texels\": " << r.corroded
        << ", \"steps\": " << r.steps << ", \"digest\": \"" << std::hex << r.digest << std::dec << "\"}" << (i + 1 < rows.size() ? "," : "") << "\n";
  }
  out << "  ]\n}\n";
  std::printf("\nwritten %s\n", json.c_str());
  return 0;
}

}  // namespace
}  // namespace corrode::bench

int main(int argc, char** argv) { return corrode::bench::run(argc, argv); }
