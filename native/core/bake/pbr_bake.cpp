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
#include "core/util/release_storage.h"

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
  // Time since the last lap, added to the stage's total (a stage may come back: files are
  // written between other stages).
  void lap(const std::string& name) {
    const auto now = std::chrono::steady_clock::now();
    const std::clock_t cpu = std::clock();
    const double wall = std::chrono::duration<double>(now - start_).count();
    const double seconds = static_cast<double>(cpu - cpu_start_) / CLOCKS_PER_SEC;
    const auto found = std::find_if(stages_.begin(), stages_.end(), [&](const BakeStage& s) { return s.name == name; });
    if (found == stages_.end()) {
      stages_.push_back({name, wall, seconds});
    } else {
      found->seconds += wall;
      found->cpu_seconds += seconds;
    }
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
  // Every per-vertex layer in one pass, so the coverage (16 bytes a texel) is read once.
  const std::size_t vertex_layers = r.vertex_layers.size();
  for (const NamedField& f : r.vertex_layers) {
    out.names.push_back(f.name);
    out.planes.emplace_back(texels);
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, texels, 8192), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      const std::int32_t t = coverage.triangle[i];
      if (t < 0) {
        for (std::size_t k = 0; k < vertex_layers; ++k) out.planes[k][i] = 0.f;
        continue;
      }
      const Triangle& tri = mesh.triangle(static_cast<std::size_t>(t));
      const float* w = &coverage.barycentric[3 * i];
      for (std::size_t k = 0; k < vertex_layers; ++k) {
        const std::span<const float> v = r.vertex_layers[k].values;
        out.planes[k][i] = w[0] * v[tri[0]] + w[1] * v[tri[1]] + w[2] * v[tri[2]];
      }
    }
  });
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

// The PBR set's files, written in whatever order frees memory soonest and listed in the fixed
// order of the contract (EXR files, then PNG files, each in the order of the maps).
class PbrFiles {
 public:
  PbrFiles(BakeContext& context, std::size_t count) : context_(context), count_(count) {}

  void exr(std::size_t order, const char* kind, std::vector<ExrChannel> channels, const ExrOptions& options) {
    const std::string path = context_.path_of(kind, ".exr");
    write_exr(context_.pending.add(path), context_.r.width, context_.r.height, channels, options);
    std::vector<std::string> names;
    for (const ExrChannel& c : channels) names.push_back(c.name);
    done({{kExrFile, order}, {kind, "exr", path, names}}, "write exr");
  }
  void png(std::size_t order, const std::string& kind, const std::string& stem, const std::vector<PngChannel>& channels,
           std::vector<std::string> meanings) {
    const std::string path = context_.path_of(stem, ".png");
    write_png16(context_.pending.add(path), context_.r.width, context_.r.height, channels, context_.png_options);
    done({{kPngFile, order}, {kind, "png", path, std::move(meanings)}}, "write png");
  }
  // Fraction of the whole bake reached once `files_written` files are written (files span 0.5
  // to 0.92, the normal map's 0.06 inside it).
  double fraction(std::size_t files_written, bool normal_done) const {
    return 0.5 + 0.36 * static_cast<double>(files_written) / static_cast<double>(std::max<std::size_t>(count_, 1)) +
           (normal_done ? 0.06 : 0.0);
  }
  std::size_t written() const { return listed_.size(); }
  void normal_done() { normal_done_ = true; }
  void list_in_order() {
    std::sort(listed_.begin(), listed_.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (auto& [order, file] : listed_) context_.result.files.push_back(std::move(file));
  }

 private:
  // Where a file is listed: EXR files before PNG files, each by the order of its map.
  enum Format { kExrFile, kPngFile };
  using ListPlace = std::pair<Format, std::size_t>;
  void done(std::pair<ListPlace, BakedFile> file, const char* stage) {
    listed_.push_back(std::move(file));
    context_.clock.lap(stage);
    context_.progress.report(fraction(listed_.size(), normal_done_), stage);
  }
  BakeContext& context_;
  std::size_t count_;
  bool normal_done_ = false;
  std::vector<std::pair<ListPlace, BakedFile>> listed_;
};

// The PBR set (the look, normal, padding, EXR and PNG files, presets); every plane it makes
// is freed on return. The base colour's files go first and its planes are given back, so that
// the normal map is made on their pages (large_buffer::ReuseScope) rather than on fresh ones:
// on a virtual machine a fresh page costs more than the texels written into it.
void write_pbr_set(BakeContext& context) {
  const PbrBakeRequest& r = context.r;
  const CornerFrames frames = corner_frames(context.mesh, context.uvs, r.corner_normals, r.corner_tangents);
  const TexelGeometry geometry(context.mesh, context.uvs, frames);
  PbrLayers layers;
  layers.vertex = r.vertex_layers;
  layers.texel_coverage = find_coverage(r.texel_layers);
  for (const TexelLayer& t : r.texel_layers)
    if (&t != layers.texel_coverage) layers.texel.push_back(t);
  PbrTexels maps = evaluate_pbr_texels(context.mesh, context.coverage, geometry, layers, r.look,
                                       Progress::Span(context.progress, 0.12, 0.5, "look"));
  context.result.covered_texels = maps.covered_texels;
  context.result.rust_texels = maps.rust_texels;
  const double lo = maps.height_min, hi = maps.height_max;
  context.result.height_min = lo;
  context.result.height_max = hi;
  context.clock.lap("look");

  const auto pad = [&](std::vector<FloatPlane*> planes) {
    tbb::parallel_for(std::size_t{0}, planes.size(), [&](std::size_t p) { apply_padding(context.plan, *planes[p]); });
    context.clock.lap("padding");
  };
  // Every map but the height, which the normal map reads unpadded.
  std::vector<FloatPlane*> padded_first = {&maps.base_color[0], &maps.base_color[1], &maps.base_color[2], &maps.roughness,
                                           &maps.metallic, &maps.opacity, &maps.rust};
  if (maps.has_age) padded_first.push_back(&maps.age);
  pad(padded_first);

  // Values in [0, 1] go to EXR as half floats (11 significant bits, finer than any 8-bit map and
  // half the bytes to compress); height (micrometres to millimetres) and age stay 32-bit.
  const ExrOptions &exr = context.exr_options, &noisy_exr = context.noisy_exr_options;
  const std::size_t exr_count = r.exr ? (maps.has_age ? 7 : 6) : 0, png_count = (r.png ? 6 : 0) + r.presets.size();
  PbrFiles files(context, exr_count + png_count);
  if (r.exr)
    files.exr(0, "base_color", {{"R", maps.base_color[0].data(), true}, {"G", maps.base_color[1].data(), true},
                                {"B", maps.base_color[2].data(), true}}, exr);
  if (r.png)
    files.png(0, "base_color", "base_color",
              {{maps.base_color[0].data(), 1, 0, true}, {maps.base_color[1].data(), 1, 0, true}, {maps.base_color[2].data(), 1, 0, true}},
              {"R", "G", "B"});
  for (FloatPlane& plane : maps.base_color) release_storage(plane);

  std::array<FloatPlane, 3> normal;
  const double normal_from = files.fraction(files.written(), false);
  height_to_normal(maps.height, context.coverage, geometry, normal,
                   Progress::Span(context.progress, normal_from, normal_from + 0.06, "normal"));
  files.normal_done();
  context.clock.lap("normal");
  pad({&maps.height, &normal[0], &normal[1], &normal[2]});

  if (r.exr) {
    files.exr(1, "roughness", {{"Y", maps.roughness.data(), true}}, exr);
    files.exr(2, "metallic", {{"Y", maps.metallic.data(), true}}, exr);
    files.exr(3, "normal", {{"R", normal[0].data(), true}, {"G", normal[1].data(), true}, {"B", normal[2].data(), true}}, exr);
    files.exr(4, "height", {{"Y", maps.height.data()}}, noisy_exr);
    files.exr(5, "opacity", {{"Y", maps.opacity.data(), true}}, exr);
    if (maps.has_age) files.exr(6, "age", {{"Y", maps.age.data()}}, noisy_exr);
  }
  if (r.png) {
    const float range = static_cast<float>(hi - lo);
    const PngChannel height = range > 0 ? PngChannel{maps.height.data(), 1.0f / range, static_cast<float>(-lo / (hi - lo)), false}
                                        : PngChannel{nullptr, 1, 0, false};
    files.png(1, "roughness", "roughness", {{maps.roughness.data()}}, {"Y"});
    files.png(2, "metallic", "metallic", {{maps.metallic.data()}}, {"Y"});
    files.png(3, "normal", "normal", {{normal[0].data()}, {normal[1].data()}, {normal[2].data()}}, {"R", "G", "B"});
    files.png(4, "height", "height", {height}, {"Y"});
    files.png(5, "opacity", "opacity", {{maps.opacity.data()}}, {"Y"});
  }
  for (std::size_t k = 0; k < r.presets.size(); ++k) {
    const PackingPreset preset = r.presets[k];
    const PackingPlanes sources{maps.roughness.data(), maps.metallic.data(), maps.rust.data()};
    files.png(6 + k, std::string(packing_preset_name(preset)), std::string(packing_file_stem(preset)),
              packed_channels(preset, sources), packing_channel_meanings(preset));
  }
  files.list_in_order();
}

// The "layers" EXR: every layer as given, padded.
void write_layers(BakeContext& context) {
  const LayerPlanes layers = bake_layer_planes(context.mesh, context.coverage, context.r, context.plan);
  std::vector<ExrChannel> channels;
  for (std::size_t k = 0; k < layers.planes.size(); ++k) channels.push_back({layers.names[k], layers.planes[k].data()});
  const std::string path = context.path_of("rust", ".exr");
  write_exr(context.pending.add(path), context.r.width, context.r.height, channels, context.noisy_exr_options);
  context.result.files.insert(context.result.files.begin(), {"layers", "exr", path, layers.names});  // listed first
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
  check_look_settings(r.look);
  const std::filesystem::path folder(r.directory);
  PendingFiles pending;
  StageClock clock(result.stages);
  const ExrOptions exr_options{0, r.exr_zip_level};
  // 32-bit planes of interpolated values (the layers, the height, the age): RLE, see ExrCompression.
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
