#include "core/fields/environment_fields.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <span>
#include <sstream>
#include <string>

#include "core/fields/accessibility.h"
#include "core/fields/current.h"
#include "core/fields/curvature.h"
#include "core/fields/salt_noise.h"
#include "core/fields/visit_frame.h"
#include "core/mesh/spatial_order.h"
#include "core/rays/ray_scene.h"
#include "core/util/errors.h"
#include "core/util/memory_budget.h"
#include "core/util/parallel.h"
#include "core/util/random.h"

namespace corrode {

namespace {

constexpr int kMaxSamples = 4096;
constexpr std::uint64_t kCurrentSeedStream = 0x5eed0c022ull;  // per-current seeds

bool finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

[[noreturn]] void refuse(const std::string& setting, const std::string& rule, double value) {
  std::ostringstream what;
  what << "FieldSettings." << setting << " must be " << rule << ", got " << value;
  throw InvalidInput(what.str());
}

void check_scale(const std::string& setting, double value) {
  if (!std::isfinite(value) || value < 0) refuse(setting, "finite and >= 0 (0 = default)", value);
}

void check_count(const std::string& setting, int value) {
  if (value < 1 || value > kMaxSamples)
    refuse(setting, "in [1, " + std::to_string(kMaxSamples) + "]", value);
}

void validate(const FieldSettings& s) {
  if (!finite(s.up) || length_squared(s.up) == 0)
    throw InvalidInput("FieldSettings.up must be a finite vector of nonzero length");
  for (std::size_t k = 0; k < s.currents.size(); ++k) {
    const Current& c = s.currents[k];
    const std::string name = "currents[" + std::to_string(k) + "]";
    if (!finite(c.direction) || length_squared(c.direction) == 0)
      throw InvalidInput("FieldSettings." + name +
                         ".direction must be a finite vector of nonzero length");
    if (!std::isfinite(c.intensity) || c.intensity < 0)
      refuse(name + ".intensity", "finite and >= 0", c.intensity);
    if (!(c.spread_degrees >= 0 && c.spread_degrees < 90))
      refuse(name + ".spread_degrees", "in [0, 90)", c.spread_degrees);
  }
  check_count("current_samples", s.current_samples);
  check_count("accessibility_rays", s.accessibility_rays);
  check_scale("salt_scale", s.salt_scale);
  check_scale("curvature_radius", s.curvature_radius);
  check_scale("max_accessibility", s.max_accessibility);
}

// Vertices per parallel task of the passes below (each vertex alone: the split changes no bit).
constexpr std::size_t kVerticesPerBlock = 16384;

}  // namespace

EnvironmentFields compute_environment_fields(const SurfaceMesh& mesh,
                                             const std::vector<SurfaceMesh>& occluders,
                                             const FieldSettings& settings, Progress& progress) {
  validate(settings);
  std::size_t triangles = mesh.triangle_count();
  for (const SurfaceMesh& o : occluders) triangles += o.triangle_count();
  check_memory_budget(mesh.vertex_count() * kFieldBytesPerVertex + triangles * kFieldBytesPerTriangle,
                      "the fields of a mesh of " + std::to_string(mesh.vertex_count()) + " vertices and " +
                          std::to_string(triangles) + " triangles (occluders included)",
                      "decimate the mesh or its occluders");
  EnvironmentFields fields;
  // Defaults scale with the object; a mesh collapsed to a point still gets a usable scale.
  const double diagonal = mesh.bounding_diagonal() > 0 ? mesh.bounding_diagonal() : 1.0;
  fields.salt_scale = settings.salt_scale > 0 ? settings.salt_scale : diagonal / 4;
  fields.max_accessibility =
      settings.max_accessibility > 0 ? settings.max_accessibility : 0.05 * diagonal;

  // Progress shares by rough per-vertex cost: rays dominate, curvature and noise are cheap.
  std::vector<std::string> stages{"curvature", "accessibility"};
  std::vector<double> weights{2.0, static_cast<double>(settings.accessibility_rays)};
  // The currents in one stage: where they share rays they are computed in one sweep.
  const bool any_current = !settings.currents.empty();
  if (any_current) {
    double current_weight = 0;
    for (const Current& current : settings.currents)
      current_weight += current.spread_degrees == 0 ? 1.0 : settings.current_samples;
    stages.push_back("currents");
    weights.push_back(current_weight);
  }
  stages.push_back("salt");
  weights.push_back(1.0);
  double total = 0;
  for (double w : weights) total += w;
  std::vector<double> bounds{0.0};
  for (double w : weights) bounds.push_back(bounds.back() + w / total);
  bounds.back() = 1.0;
  auto span = [&](std::size_t stage) {
    return Progress::Span(progress, bounds[stage], bounds[stage + 1], stages[stage]);
  };

  {
    CurvatureRows curvature = compute_curvature_rows(mesh, settings.curvature_radius, span(0));
    fields.curvature_max = std::move(curvature.max_principal);
    fields.curvature_gaussian = std::move(curvature.gaussian);
    fields.curvature_mean = std::move(curvature.mean);
  }

  // Orientation of seed 000 sect. 4.1: the normal against gravity, -1 on undersides.
  const Vec3 up = normalized(settings.up);
  fields.orientation.resize(mesh.vertex_count());
  parallel_blocks(mesh.vertex_count(), kVerticesPerBlock, [&](std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v != end; ++v) {
      const double o = std::clamp(dot(mesh.vertex_normal(v), up), -1.0, 1.0);
      fields.orientation[v] = static_cast<float>(o);
    }
  });

  // One scene serves accessibility and every current.
  progress.report(bounds[1], stages[1]);
  const RayScene scene(mesh, occluders);
  const LargeVector<std::uint32_t> order = spatial_order(mesh);  // for every ray stage
  // Dense regions share rays among neighbours at the fields' scale (ray_sharing.h), unless the
  // settings ask for every ray.
  // With the plan, where it shares rays, the mesh's data in that order for the ray stages
  // (visit_frame.h).
  std::optional<VisitFrame> frame;
  const RaySharing plan =
      settings.share_rays ? plan_ray_sharing(mesh, order, fields.max_accessibility, &frame) : RaySharing{};
  const RaySharing* sharing = settings.share_rays ? &plan : nullptr;
  const VisitFrame* shared_frame = frame ? &*frame : nullptr;
  fields.accessibility = compute_accessibility(mesh, scene, fields.max_accessibility,
                                               settings.accessibility_rays, settings.seed, span(1),
                                               order, sharing, shared_frame);
  if (any_current) {
    // Each current jitters its samples independently of the others.
    std::vector<std::uint64_t> seeds;
    for (std::size_t k = 0; k < settings.currents.size(); ++k)
      seeds.push_back(hash_combine(settings.seed, kCurrentSeedStream, k));
    fields.current = compute_currents(mesh, scene, settings.currents, settings.current_samples,
                                      seeds, span(2), order, sharing, shared_frame);
  }

  fields.salt = compute_salt(mesh, fields.salt_scale, settings.seed, span(stages.size() - 1));
  return fields;
}

}  // namespace corrode
