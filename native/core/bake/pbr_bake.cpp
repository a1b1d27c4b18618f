#include "core/bake/pbr_bake.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <set>
#include <utility>

#include "core/bake/bake_budget.h"
#include "core/bake/bake_report.h"
#include "core/bake/exr_writer.h"
#include "core/bake/float_plane.h"
#include "core/bake/height_to_normal.h"
#include "core/bake/margin_padding.h"
#include "core/bake/pbr_texels.h"
#include "core/bake/png_writer.h"
#include "core/bake/tangent_frames.h"
#include "core/bake/texel_geometry.h"
#include "core/bake/uv_rasterizer.h"
#include "core/util/errors.h"

namespace corrode {

namespace {

bool is_safe_name(const std::string& name) {
  if (name.empty() || name.size() > 200 || name.front() == '.' || name.find("..") != std::string::npos) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-';
  });
}

bool is_layer_name(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
  });
}

void check_request(const SurfaceMesh& mesh, const PbrBakeRequest& r) {
  if (!is_safe_name(r.name))
    throw InvalidInput("bake name '" + r.name + "' must be letters, digits, '.', '_' or '-', not starting with '.'");
  std::error_code error;
  if (r.directory.empty() || !std::filesystem::is_directory(r.directory, error))
    throw InvalidInput("bake folder '" + r.directory + "' is not an existing folder");
  if (!r.exr && !r.png && r.presets.empty()) throw InvalidInput("bake: no format asked for (exr, png or a preset)");
  if (r.exr_zip_level < 1 || r.exr_zip_level > 9 || r.png_level < 0 || r.png_level > 9)
    throw InvalidInput("bake: compression levels out of range");
  std::set<std::string> names;
  const auto check_name = [&](const std::string& name) {
    if (!is_layer_name(name)) throw InvalidInput("layer name '" + name + "' must be letters, digits and underscores");
    if (!names.insert(name).second) throw InvalidInput("layer '" + name + "' is given twice");
  };
  for (const NamedField& f : r.vertex_layers) {
    check_name(f.name);
    if (f.values.size() != mesh.vertex_count())
      throw InvalidInput("layer '" + f.name + "' has " + std::to_string(f.values.size()) + " values for " +
                         std::to_string(mesh.vertex_count()) + " vertices");
    for (float x : f.values)
      if (!std::isfinite(x)) throw InvalidInput("layer '" + f.name + "' has a non-finite value");
  }
  for (const TexelLayer& t : r.texel_layers) {
    check_name(t.name);
    if (t.width < 1 || t.height < 1 || t.width > 16384 || t.height > 16384 ||
        t.values.size() != static_cast<std::size_t>(t.width) * static_cast<std::size_t>(t.height))
      throw InvalidInput("texel layer '" + t.name + "' must be a width x height map, each side in [1, 16384]");
    for (float x : t.values)
      if (!std::isfinite(x)) throw InvalidInput("texel layer '" + t.name + "' has a non-finite value");
  }
  if (std::none_of(names.begin(), names.end(), [](const std::string& n) { return n != "coverage"; }))
    throw InvalidInput("bake: no layers to bake");
}

// Files written under temporary names, renamed into place together by commit(); removed when
// the bake stops before that.
class PendingFiles {
 public:
  ~PendingFiles() {
    if (committed_) return;
    std::error_code ignored;
    for (const auto& [temporary, final_path] : files_) std::filesystem::remove(temporary, ignored);
  }
  std::string add(const std::string& final_path) {
    files_.emplace_back(final_path + ".part", final_path);
    return files_.back().first;
  }
  void commit() {
    for (const auto& [temporary, final_path] : files_) std::filesystem::rename(temporary, final_path);
    committed_ = true;
  }

 private:
  std::vector<std::pair<std::string, std::string>> files_;
  bool committed_ = false;
};

class StageClock {
 public:
  explicit StageClock(std::vector<BakeStage>& stages)
      : stages_(stages), start_(std::chrono::steady_clock::now()), cpu_start_(std::clock()) {}
  void lap(const std::string& name) {
    const auto now = std::chrono::steady_clock::now();
    const std::clock_t cpu = std::clock();
    stages_.push_back({name, std::chrono::duration<double>(now - start_).count(),
                       static_cast<double>(cpu - cpu_start_) / CLOCKS_PER_SEC});
    start_ = now;
    cpu_start_ = cpu;
  }

 private:
  std::vector<BakeStage>& stages_;
  std::chrono::steady_clock::time_point start_;
  std::clock_t cpu_start_;
};

const TexelLayer* find_coverage(const std::vector<TexelLayer>& layers) {
  for (const TexelLayer& t : layers)
    if (t.name == "coverage") return &t;
  return nullptr;
}

// The "layers" EXR: every layer as given (per-vertex ones interpolated plainly, per-texel ones
// resampled), padded. Each plane is written texel by texel in parallel (FloatPlane: no memset).
struct LayerPlanes {
  std::vector<std::string> names;
  std::vector<FloatPlane> planes;
};

LayerPlanes bake_layer_planes(const SurfaceMesh& mesh, const TexelCoverage& coverage, const PbrBakeRequest& r,
                         const PaddingPlan& plan) {
  LayerPlanes out;
  const TexelLayer* mask = find_coverage(r.texel_layers);
  const std::size_t texels = coverage.triangle.size();
  for (const NamedField& f : r.vertex_layers) {
    FloatPlane plane(texels);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, texels, 8192), [&](const tbb::blocked_range<std::size_t>& range) {
      for (std::size_t i = range.begin(); i != range.end(); ++i) {
        const std::int32_t t = coverage.triangle[i];
        if (t < 0) {
          plane[i] = 0.f;
          continue;
        }
        const Triangle& tri = mesh.triangle(static_cast<std::size_t>(t));
        const float* w = &coverage.barycentric[3 * i];
        plane[i] = w[0] * f.values[tri[0]] + w[1] * f.values[tri[1]] + w[2] * f.values[tri[2]];
      }
    });
    out.names.push_back(f.name);
    out.planes.push_back(std::move(plane));
  }
  for (const TexelLayer& t : r.texel_layers) {
    if (&t == mask) continue;
    const TexelMapSampler sampler(t, mask, r.width, r.height);
    FloatPlane plane(texels);
    tbb::parallel_for(0, r.height, [&](int y) {
      for (int x = 0; x < r.width; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * r.width + x;
        plane[i] = coverage.triangle[i] >= 0 ? sampler.at(x, y) : 0.f;
      }
    });
    out.names.push_back(t.name);
    out.planes.push_back(std::move(plane));
  }
  tbb::parallel_for(std::size_t{0}, out.planes.size(), [&](std::size_t c) { apply_padding(plan, out.planes[c]); });
  return out;
}

// What the two halves of a bake share.
struct BakeContext {
  const SurfaceMesh& mesh;
  std::span<const float> uvs;
  const PbrBakeRequest& r;
  const TexelCoverage& coverage;
  const PaddingPlan& plan;
  const std::filesystem::path& folder;
  PendingFiles& pending;
  PbrBakeResult& result;
  StageClock& clock;
  Progress& progress;
  const ExrOptions &exr_options, &noisy_exr_options;
  const PngOptions& png_options;

  std::string path_of(const std::string& stem, const char* extension) const {
    return (folder / (r.name + "_" + stem + extension)).string();
  }
};

// The PBR set (detail, BRDF, normal, padding, EXR and PNG files, presets); every plane it makes
// is freed on return.
void write_pbr_set(BakeContext& context) {
  const SurfaceMesh& mesh = context.mesh;
  const std::span<const float> uvs = context.uvs;
  const PbrBakeRequest& r = context.r;
  const TexelCoverage& coverage = context.coverage;
  const PaddingPlan& plan = context.plan;
  PendingFiles& pending = context.pending;
  PbrBakeResult& result = context.result;
  StageClock& clock = context.clock;
  Progress& progress = context.progress;
  const ExrOptions& exr_options = context.exr_options;
  const ExrOptions& noisy_exr_options = context.noisy_exr_options;
  const PngOptions& png_options = context.png_options;
  const auto path_of = [&](const std::string& stem, const char* extension) { return context.path_of(stem, extension); };

  const CornerFrames frames = corner_frames(mesh, uvs, r.corner_normals, r.corner_tangents);
  const TexelGeometry geometry(mesh, uvs, frames);
  PbrLayers layers;
  layers.vertex = r.vertex_layers;
  layers.texel_coverage = find_coverage(r.texel_layers);
  for (const TexelLayer& t : r.texel_layers)
    if (&t != layers.texel_coverage) layers.texel.push_back(t);
  PbrTexels maps = evaluate_pbr_texels(mesh, coverage, geometry, layers, result.detail, r.appearance,
                                       Progress::Span(progress, 0.12, 0.5, "boundary detail"));
  result.covered_texels = maps.covered_texels;
  result.rust_texels = maps.rust_texels;
  clock.lap("detail+brdf");

  std::array<FloatPlane, 3> normal;
  height_to_normal(maps.height, coverage, geometry, normal, Progress::Span(progress, 0.5, 0.6, "normal"));
  const double lo = maps.height_min, hi = maps.height_max;
  result.height_min = lo;
  result.height_max = hi;
  clock.lap("normal");

  std::vector<FloatPlane*> planes = {&maps.base_color[0], &maps.base_color[1], &maps.base_color[2],
                                             &maps.roughness, &maps.metallic, &maps.height, &maps.opacity,
                                             &maps.rust, &normal[0], &normal[1], &normal[2]};
  if (maps.has_age) planes.push_back(&maps.age);
  tbb::parallel_for(std::size_t{0}, planes.size(), [&](std::size_t p) { apply_padding(plan, *planes[p]); });
  progress.report(0.62, "padding");
  clock.lap("padding");

  const int w = r.width, h = r.height;
  if (r.exr) {
    // Values in [0, 1] as half floats (11 significant bits, finer than any 8-bit map and half the
    // bytes to compress); height (micrometres to millimetres) and age stay 32-bit.
    struct ExrMap {
      const char* kind;
      std::vector<ExrChannel> channels;
      const ExrOptions* options;
    };
    std::vector<ExrMap> exr_maps = {
        {"base_color", {{"R", maps.base_color[0].data(), true}, {"G", maps.base_color[1].data(), true}, {"B", maps.base_color[2].data(), true}}, &exr_options},
        {"roughness", {{"Y", maps.roughness.data(), true}}, &exr_options},
        {"metallic", {{"Y", maps.metallic.data(), true}}, &exr_options},
        {"normal", {{"R", normal[0].data(), true}, {"G", normal[1].data(), true}, {"B", normal[2].data(), true}}, &exr_options},
        {"height", {{"Y", maps.height.data()}}, &noisy_exr_options},
        {"opacity", {{"Y", maps.opacity.data(), true}}, &exr_options}};
    if (maps.has_age) exr_maps.push_back({"age", {{"Y", maps.age.data()}}, &exr_options});
    for (std::size_t k = 0; k < exr_maps.size(); ++k) {
      const std::string path = path_of(exr_maps[k].kind, ".exr");
      write_exr(pending.add(path), w, h, exr_maps[k].channels, *exr_maps[k].options);
      std::vector<std::string> names;
      for (const ExrChannel& c : exr_maps[k].channels) names.push_back(c.name);
      result.files.push_back({exr_maps[k].kind, "exr", path, names});
      progress.report(0.62 + 0.14 * static_cast<double>(k + 1) / static_cast<double>(exr_maps.size()), "write exr");
    }
    clock.lap("write exr");
  }

  struct PngMap {
    std::string kind, stem;
    std::vector<PngChannel> channels;
    std::vector<std::string> meanings;
  };
  std::vector<PngMap> png_maps;
  if (r.png) {
    const float range = static_cast<float>(hi - lo);
    const PngChannel height = range > 0 ? PngChannel{maps.height.data(), 1.0f / range, static_cast<float>(-lo / (hi - lo)), false}
                                        : PngChannel{nullptr, 1, 0, false};
    png_maps = {{"base_color", "base_color",
                 {{maps.base_color[0].data(), 1, 0, true}, {maps.base_color[1].data(), 1, 0, true}, {maps.base_color[2].data(), 1, 0, true}},
                 {"R", "G", "B"}},
                {"roughness", "roughness", {{maps.roughness.data()}}, {"Y"}},
                {"metallic", "metallic", {{maps.metallic.data()}}, {"Y"}},
                {"normal", "normal", {{normal[0].data()}, {normal[1].data()}, {normal[2].data()}}, {"R", "G", "B"}},
                {"height", "height", {height}, {"Y"}},
                {"opacity", "opacity", {{maps.opacity.data()}}, {"Y"}}};
  }
  for (PackingPreset preset : r.presets) {
    const PackingPlanes sources{maps.roughness.data(), maps.metallic.data(), maps.rust.data()};
    png_maps.push_back({std::string(packing_preset_name(preset)), std::string(packing_file_stem(preset)),
                        packed_channels(preset, sources), packing_channel_meanings(preset)});
  }
  // One file after another, each deflated in parallel bands (png_writer.cpp).
  for (std::size_t k = 0; k < png_maps.size(); ++k) {
    const std::string path = path_of(png_maps[k].stem, ".png");
    write_png16(pending.add(path), w, h, png_maps[k].channels, png_options);
    result.files.push_back({png_maps[k].kind, "png", path, png_maps[k].meanings});
    progress.report(0.76 + 0.14 * static_cast<double>(k + 1) / static_cast<double>(png_maps.size()), "write png");
  }
  if (!png_maps.empty()) clock.lap("write png");

}

// The "layers" EXR: every layer as given, padded.
void write_layers(BakeContext& context) {
  const LayerPlanes layers = bake_layer_planes(context.mesh, context.coverage, context.r, context.plan);
  std::vector<ExrChannel> channels;
  for (std::size_t k = 0; k < layers.planes.size(); ++k) channels.push_back({layers.names[k], layers.planes[k].data()});
  const std::string path = context.path_of("rust", ".exr");
  write_exr(context.pending.add(path), context.r.width, context.r.height, channels, context.noisy_exr_options);
  context.result.files.insert(context.result.files.begin(), {"layers", "exr", path, layers.names});
  context.progress.report(0.98, "layers");
  context.clock.lap("layers");
}

}  // namespace

PbrBakeResult bake_pbr(const SurfaceMesh& mesh, std::span<const float> uvs, const PbrBakeRequest& r, Progress& progress) {
  check_request(mesh, r);
  // Planes freed by one stage serve the next (core/util/large_buffer.h).
  const large_buffer::ReuseScope reuse;
  const std::size_t layer_planes = r.vertex_layers.size() + r.texel_layers.size();
  check_bake_budget(r.width, r.height, std::max<std::size_t>(layer_planes, 13) + 2);
  PbrBakeResult result;
  result.detail = resolve_boundary_detail(r.detail, mesh.bounding_diagonal());
  const std::filesystem::path folder(r.directory);
  PendingFiles pending;
  StageClock clock(result.stages);
  const ExrOptions exr_options{0, r.exr_zip_level};
  // 32-bit planes of interpolated values (the layers, the height): RLE, see ExrCompression.
  const ExrOptions noisy_exr_options{0, r.exr_zip_level, ExrCompression::rle};
  const PngOptions png_options{r.png_level};

  const TexelCoverage coverage = rasterize_uvs(mesh, uvs, r.width, r.height, Progress::Span(progress, 0.0, 0.12, "rasterize"));
  const PaddingPlan plan = plan_padding(coverage, r.margin);
  clock.lap("rasterize");

  BakeContext context{mesh, uvs, r, coverage, plan, folder, pending, result, clock, progress,
                      exr_options, noisy_exr_options, png_options};
  write_pbr_set(context);
  // The layers EXR last, on the pages the PBR planes gave back (`reuse`); listed first.
  if (r.exr && r.layers_exr) write_layers(context);

  const std::string report_path = context.path_of("bake", ".json");
  result.files.push_back({"report", "json", report_path, {}});
  {
    std::ofstream report(pending.add(report_path));
    report << bake_report_json(r, result);
    if (!report) throw std::runtime_error("cannot write '" + report_path + "'");
  }
  progress.report(1.0, "done");
  pending.commit();
  return result;
}

}  // namespace corrode
