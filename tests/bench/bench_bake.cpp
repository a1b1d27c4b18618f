// corrode_bench_bake: the whole bake (docs/baking.md) at 1024^2, 2048^2 and 4096^2 texels on a
// UV-mapped plane of ~130k triangles cut into two islands, half rusted with noisy boundaries,
// pits and blisters: layers EXR, PBR set as EXR and PNG, the glTF preset, split by stage
// (rasterize, layers EXR, look, normal, padding, write EXR, write PNG).
//
//   corrode_bench_bake [--json build/bench_bake.json] [--threads N] [--out DIR] [--min RES] [--max RES]
//                      [--exr-level 1-9] [--png-level 0-9]   (zlib levels, to weigh speed against size)
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "core/atmospheric/surface/uv_test_meshes.h"
#include "core/bake/pbr_bake.h"
#include "stopwatch.h"

namespace corrode::bench {
namespace {

struct Layers {
  std::vector<float> age, hematite, magnetite, pit, blister, loss;
};

// Rust on the left of a wavy line, older and thicker further in; pits in spots.
Layers seawater_like(const SurfaceMesh& mesh) {
  Layers l;
  for (const Vec3& p : mesh.positions()) {
    const double edge = 0.55 + 0.1 * std::sin(9 * p.y) + 0.05 * std::sin(31 * p.y + 2 * p.x);
    const double depth = edge - p.x;  // > 0: rusted
    const bool rusted = depth > 0;
    const double spots = 0.5 + 0.5 * std::sin(40 * p.x) * std::sin(37 * p.y);
    l.age.push_back(rusted ? static_cast<float>(10 * depth) : -1.f);
    l.hematite.push_back(rusted ? static_cast<float>(std::min(1.0, 0.3 + depth)) : 0.f);
    l.magnetite.push_back(rusted ? static_cast<float>(std::min(0.5, 0.2 + 0.5 * depth)) : 0.f);
    l.pit.push_back(rusted && spots > 0.8 ? static_cast<float>(spots) : 0.f);
    l.blister.push_back(rusted ? static_cast<float>(50e-6 * spots) : 0.f);
    l.loss.push_back(rusted ? static_cast<float>(30e-6 * depth) : 0.f);
  }
  return l;
}

int run(int argc, char** argv) {
  std::string json = "build/bench_bake.json";
  std::string out_dir = (std::filesystem::temp_directory_path() / "corrode_bench_bake").string();
  int threads = 0, min_resolution = 0, max_resolution = 4096, exr_level = PbrBakeRequest{}.exr_zip_level, png_level = PbrBakeRequest{}.png_level;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--json" && i + 1 < argc) {
      json = argv[++i];
    } else if (arg == "--threads" && i + 1 < argc) {
      threads = std::atoi(argv[++i]);
    } else if (arg == "--out" && i + 1 < argc) {
      out_dir = argv[++i];
    } else if (arg == "--exr-level" && i + 1 < argc) {
      exr_level = std::atoi(argv[++i]);
    } else if (arg == "--png-level" && i + 1 < argc) {
      png_level = std::atoi(argv[++i]);
    } else if (arg == "--min" && i + 1 < argc) {
      min_resolution = std::atoi(argv[++i]);
    } else if (arg == "--max" && i + 1 < argc) {
      max_resolution = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: corrode_bench_bake [--json PATH] [--threads N] [--out DIR] [--min RES] [--max RES] [--exr-level 1-9] [--png-level 0-9]\n");
      return 2;
    }
  }
  std::optional<tbb::global_control> limit;
  if (threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, threads);
  std::filesystem::create_directories(out_dir);
  const uv_test::UvMesh plane = uv_test::uv_plane(1.0, 256, true);
  const Layers layers = seawater_like(plane.mesh);
  std::printf("corrode_bench_bake: %d threads, plane of %zu triangles in two UV islands, files in %s\n\n",
              tbb::this_task_arena::max_concurrency(), plane.mesh.triangle_count(), out_dir.c_str());

  struct Row {
    int resolution;
    std::vector<BakeStage> stages;
    double wall, cpu;
    std::size_t rust_texels, covered_texels;
  };
  std::vector<Row> rows;
  std::printf("%6s %10s %10s %10s %10s %10s %10s %10s %10s\n", "res", "rasterize", "layers", "look",
              "normal", "padding", "write exr", "write png", "total");
  for (int resolution : {1024, 2048, 4096}) {
    if (resolution > max_resolution || resolution < min_resolution) continue;
    PbrBakeRequest r;
    r.vertex_layers = {{"age", layers.age},         {"hematite", layers.hematite}, {"magnetite", layers.magnetite},
                       {"pit", layers.pit},         {"blister", layers.blister},   {"loss", layers.loss}};
    r.width = r.height = resolution;
    r.margin = 8;
    r.directory = out_dir;
    r.name = "bench_" + std::to_string(resolution);
    r.exr = r.png = true;
    r.presets = {PackingPreset::gltf};
    r.exr_zip_level = exr_level;
    r.png_level = png_level;
    Progress progress;
    const Stopwatch watch;
    const PbrBakeResult result = bake_pbr(plane.mesh, plane.uvs, r, progress);
    const Seconds s = watch.elapsed();
    Row row{resolution, result.stages, s.wall, s.cpu, result.rust_texels, result.covered_texels};
    for (bool cpu : {false, true}) {
      std::printf("%6d", resolution);
      for (const char* stage : {"rasterize", "layers", "look", "normal", "padding", "write exr", "write png"}) {
        double seconds = 0;
        for (const BakeStage& b : result.stages)
          if (b.name == stage) seconds = cpu ? b.cpu_seconds : b.seconds;
        std::printf(" %10.3f", seconds);
      }
      std::printf(" %10.3f %s\n", cpu ? s.cpu : s.wall, cpu ? "cpu s" : "wall s");
    }
    std::fflush(stdout);
    rows.push_back(row);
  }
  const std::filesystem::path p(json);
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
  std::ofstream out(p);
  out << "{\n  \"threads\": " << tbb::this_task_arena::max_concurrency() << ",\n  \"triangles\": "
      << plane.mesh.triangle_count() << ",\n  \"vertices\": " << plane.mesh.vertex_count()
      << ",\n  \"rows\": [\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    out << "    {\"resolution\": " << r.resolution << ", \"seconds\": " << r.wall << ", \"cpu_seconds\": " << r.cpu
        << ", \"covered_texels\": " << r.covered_texels << ", \"rust_texels\": " << r.rust_texels << ", \"stages\": {";
    for (std::size_t k = 0; k < r.stages.size(); ++k)
      out << (k ? ", " : "") << "\"" << r.stages[k].name << "\": {\"seconds\": " << r.stages[k].seconds
          << ", \"cpu_seconds\": " << r.stages[k].cpu_seconds << "}";
    out << "}}" << (i + 1 < rows.size() ? "," : "") << "\n";
  }
  out << "  ]\n}\n";
  std::printf("\nwritten %s\n", json.c_str());
  return 0;
}

}  // namespace
}  // namespace corrode::bench

int main(int argc, char** argv) { return corrode::bench::run(argc, argv); }
