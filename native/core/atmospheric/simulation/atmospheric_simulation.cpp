#include "core/atmospheric/simulation/atmospheric_simulation.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <memory>
#include <string>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/appearance/vertex_state.h"
#include "core/atmospheric/simulation/rust_constituents.h"
#include "core/atmospheric/simulation/through_map.h"
#include "core/atmospheric/starting/start_points.h"
#include "core/atmospheric/surface/texel_front.h"
#include "core/atmospheric/surface/texel_surface.h"
#include "core/atmospheric/walk/corrosion_walk.h"
#include "core/util/errors.h"
#include "core/util/memory_budget.h"
#include "core/util/random.h"
#include "core/util/release_storage.h"

namespace corrode {

namespace {

// Channels of the maps, in order; the vertex attributes are the same but "coverage".
const std::vector<std::string> kChannels = {"loss",      "hole", "magnetite", "hematite", "goethite", "lepidocrocite",
                                            "maghemite", "age",  "front",     "through",  "coverage"};
enum Channel { kLoss, kHole, kOxide0, kAge = kOxide0 + 5, kFront, kThrough, kCoverage, kChannelCount };

void validate(const AtmosphericSettings& s) {
  const auto require = [](bool ok, const std::string& what) {
    if (!ok) throw InvalidInput(what);
  };
  require(s.resolution >= 8 && s.resolution <= 16384, "resolution must be in [8, 16384]");
  // The walk takes galvanic factors up to 1e4 (corrosion_walk.cpp): a larger clamp would fail
  // there, after the contact search, only when a small part touches a huge nobler one.
  require(s.galvanic.max_factor >= 1 && s.galvanic.max_factor <= 1e4, "max galvanic factor must be in [1, 1e4]");
  for (const float k : s.wetness)
    require(std::isfinite(k) && k >= 1 && k <= 16, "every wetness factor must be in [1, 16]");
}

Progress::Span span(Progress& p, double a, double b, const char* stage) { return Progress::Span(p, a, b, stage); }

}  // namespace

AtmosphericResult simulate_atmospheric(const SurfaceMesh& mesh, std::span<const float> uvs,
                                       const std::vector<GalvanicPartner>& partners,
                                       const std::vector<SurfaceMesh>& occluders,
                                       const AtmosphericSettings& s, Progress& progress) {
  validate(s);
  if (!s.wetness.empty() && s.wetness.size() != mesh.vertex_count())
    throw InvalidInput("wetness must have one value per vertex");
  WalkSettings walk;
  walk.years = s.years;
  walk.thickness = s.thickness;
  walk.start_points = s.start_points;
  walk.add_start_points = s.add_start_points;
  walk.pitting = s.pitting;
  walk.pitting_factor = s.pitting_factor;
  walk.pit_share = s.pit_share;
  walk.time_step = s.time_step;
  walk.delta_spread = s.delta_spread;
  walk.seed = s.seed;

  const std::size_t texels = static_cast<std::size_t>(s.resolution) * static_cast<std::size_t>(s.resolution);
  check_memory_budget(texels * kAtmosphericBytesPerTexel,
                      "an atmospheric run at " + std::to_string(s.resolution) + " x " + std::to_string(s.resolution) +
                          " texels",
                      "choose a lower resolution");
  TexelSurface surface(mesh, uvs, s.resolution, span(progress, 0.0, 0.15, "texels"));

  // External conditions (seed 001 sect. 3.1): galvanic contact first; a protected object does not
  // corrode, so nothing else is needed for it.
  AtmosphericReport report;
  std::vector<std::uint8_t> external(mesh.triangle_count(), 0);
  GalvanicContact contact;
  if (!partners.empty()) {
    contact = find_galvanic_contact(mesh, partners, s.galvanic, span(progress, 0.15, 0.25, "galvanic contact"));
    if (contact.contact_face.size() == external.size())
      for (std::size_t t = 0; t < external.size(); ++t) external[t] |= contact.contact_face[t];
  }
  walk.galvanic_factor = contact.factor;
  if (s.differential_aeration && !contact.is_protected) {
    std::vector<SurfaceMesh> others;
    others.reserve(partners.size() + occluders.size());
    for (const GalvanicPartner& p : partners) others.push_back(p.mesh);
    for (const SurfaceMesh& o : occluders) others.push_back(o);
    AerationSettings aeration = s.aeration;
    aeration.seed = s.seed;
    const DifferentialAeration air =
        find_differential_aeration(mesh, others, aeration, span(progress, 0.25, 0.4, "differential aeration"));
    for (std::size_t t = 0; t < external.size(); ++t) external[t] |= air.uneven_face[t];
    report.aeration_faces = air.uneven_faces;
  }

  StartPointFactors factors;
  factors.scratch = s.scratch;
  factors.grease = s.grease;
  factors.external = external;
  factors.k_ext = s.k_ext;
  std::vector<double> weights = start_point_weights(mesh, factors);
  if (contact.is_protected) std::fill(weights.begin(), weights.end(), 0.0);  // the nobler metal: p_i = 0
  const StartPointSampler sampler(std::move(weights));
  // The walk's randomness in space: susceptibility and pit sites at physical lengths.
  TexelFieldSettings field_settings;
  field_settings.susceptibility_spread = s.delta_spread;
  field_settings.pit_share = s.pitting ? s.pit_share : 0.0;
  field_settings.seed = s.seed;
  field_settings.wetness = s.wetness;
  auto fields = std::make_unique<const TexelFields>(mesh, surface, field_settings);
  walk.fields = fields.get();
  WalkResult w = run_corrosion_walk(surface, sampler, s.law, walk, span(progress, 0.4, 0.93, "random walk"));
  // What only the walk needed goes first (the front below still needs the texels' links).
  walk.fields = nullptr;
  fields.reset();
  release_storage(w.pit);
  const std::size_t count = surface.count();
  // The rust's front along the texels, while their links are still there (docs/look.md).
  std::vector<float> texel_front;
  {
    Progress::Span front_span = span(progress, 0.93, 0.95, "front");
    std::vector<std::uint8_t> rusted(count);
    for (std::size_t k = 0; k < count; ++k) rusted[k] = w.state[k] != TexelState::Clean;
    texel_front = texel_front_distance(mesh, surface, rusted);
    front_span.report(1.0);
  }
  // Where the metal goes on across a seam, for the scraps the holes leave (through_map.h).
  const std::vector<std::uint32_t> seam_texels = surface.seam_image_indices();
  // What only the walk needed goes before the maps come, and the maps come in two rounds, the
  // walk's per-texel doubles freed in between, so the run's peak stays near that of the maps.
  surface.release_walk_structures();

  // Per texel maps: first what the loss and the age make (each texel in parallel, the sums over
  // them in texel order so they come out the same on any thread count).
  Progress::Span out_span = span(progress, 0.95, 1.0, "maps");
  AtmosphericResult result;
  TexelImage& maps = result.maps;
  maps.width = surface.width();
  maps.height = surface.height();
  maps.channel_names = kChannels;
  const std::size_t image_size = static_cast<std::size_t>(maps.width) * static_cast<std::size_t>(maps.height);
  maps.channels.resize(kChannelCount);
  const auto allocate = [&](std::initializer_list<int> channels) {
    for (const int c : channels) maps.channels[static_cast<std::size_t>(c)].assign(image_size, 0.f);
  };
  const auto each_texel = [&](const auto& f) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 4096), [&](const tbb::blocked_range<std::size_t>& range) {
      for (std::size_t k = range.begin(); k != range.end(); ++k) f(k, surface.image_index(k));
    });
  };
  allocate({kLoss, kOxide0, kOxide0 + 1, kOxide0 + 2, kOxide0 + 3, kOxide0 + 4, kAge, kThrough});
  each_texel([&](std::size_t k, std::size_t i) {
    maps.channels[kAge][i] = -1.f;
    if (w.state[k] == TexelState::Clean) return;
    const double age = std::max(0.0, s.years - w.corroded_years[k]);
    const double depth_share = w.loss[k] / s.thickness;
    const auto oxide = rust_constituents(age, depth_share);
    maps.channels[kLoss][i] = static_cast<float>(w.loss[k]);
    maps.channels[kThrough][i] = static_cast<float>(std::min(1.0, depth_share));  // loss / thickness, for now
    for (std::size_t c = 0; c < oxide.size(); ++c) maps.channels[kOxide0 + c][i] = oxide[c];
    maps.channels[kAge][i] = static_cast<float>(age);
  });
  double corroded_area = 0, hole_area = 0, loss_sum = 0, max_loss = 0;
  for (std::size_t k = 0; k < count; ++k) {
    if (w.state[k] == TexelState::Clean) continue;
    const double area = surface.area(k);
    corroded_area += area;
    if (w.state[k] == TexelState::Hole) hole_area += area;
    loss_sum += w.loss[k] * area;
    max_loss = std::max(max_loss, w.loss[k]);
  }
  // Swapped with an empty one to free the storage (= {} would only clear it).
  release_storage(w.loss);
  release_storage(w.corroded_years);
  // Then what the state alone makes.
  allocate({kHole, kFront, kCoverage});
  each_texel([&](std::size_t k, std::size_t i) {
    maps.channels[kCoverage][i] = 1.f;
    maps.channels[kFront][i] = texel_front[k];
    if (w.state[k] == TexelState::Clean) return;
    maps.channels[kHole][i] = w.state[k] == TexelState::Hole ? 1.f : 0.f;
  });
  release_storage(texel_front);
  // Holes where the metal is gone over a patch, not at single texels (through_map.h).
  {
    const double texel_size = std::sqrt(surface.total_area() / static_cast<double>(std::max<std::size_t>(count, 1)));
    through_field(maps.channels[kThrough], maps.channels[kHole], maps.channels[kCoverage], maps.width, maps.height,
                  kHoleSmoothing / texel_size, texel_size * texel_size, seam_texels);
  }
  out_span.report(0.5);

  // Per vertex: each texel splats onto its triangle's corners by its barycentric weight x area.
  // Age is averaged over corroded texels only, and kept where most of the neighbourhood is rust.
  const std::size_t n = mesh.vertex_count();
  std::vector<double> weight(n, 0.0), rusted_weight(n, 0.0);
  std::vector<std::vector<double>> sum(kAge + 1, std::vector<double>(n, 0.0));
  for (std::size_t k = 0; k < surface.count(); ++k) {
    const std::size_t i = surface.image_index(k);
    const Triangle& tri = mesh.triangle(surface.triangle(k));
    const float* b = surface.barycentric(k);
    const bool rusted = w.state[k] != TexelState::Clean;
    for (int c = 0; c < 3; ++c) {
      // A centre on an edge has a corner weight a rounding below 0: as 0, so every vertex value
      // stays a convex mean of texels (else a vertex of such weights alone averages out of range).
      const double wt = std::max(0.0, static_cast<double>(b[c])) * surface.area(k);
      weight[tri[c]] += wt;
      for (int ch = 0; ch < kAge; ++ch) sum[ch][tri[c]] += wt * maps.channels[ch][i];
      if (rusted) {
        rusted_weight[tri[c]] += wt;
        sum[kAge][tri[c]] += wt * maps.channels[kAge][i];
      }
    }
  }
  // Triangles too small for a texel take the values of the texel that adopted them.
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const std::int64_t k = surface.adopted(t);
    if (k < 0) continue;
    const std::size_t i = surface.image_index(static_cast<std::size_t>(k));
    const bool rusted = w.state[static_cast<std::size_t>(k)] != TexelState::Clean;
    const double wt = mesh.triangle_area(t) / 3.0;
    for (std::uint32_t v : mesh.triangle(t)) {
      weight[v] += wt;
      for (int ch = 0; ch < kAge; ++ch) sum[ch][v] += wt * maps.channels[ch][i];
      if (rusted) {
        rusted_weight[v] += wt;
        sum[kAge][v] += wt * maps.channels[kAge][i];
      }
    }
  }
  result.vertex_names.assign(kChannels.begin(), kChannels.begin() + kAge + 1);
  result.vertex_values.assign(kAge + 1, std::vector<float>(n, 0.f));
  for (std::size_t v = 0; v < n; ++v) {
    if (weight[v] <= 0) {  // a vertex of triangles too small for the map: clean metal
      result.vertex_values[kAge][v] = -1.f;
      continue;
    }
    for (int ch = 0; ch < kAge; ++ch) result.vertex_values[ch][v] = static_cast<float>(sum[ch][v] / weight[v]);
    result.vertex_values[kAge][v] =
        rusted_weight[v] >= 0.5 * weight[v] ? static_cast<float>(sum[kAge][v] / rusted_weight[v]) : -1.f;
  }
  // What the look reads at the vertices: the rust's colour, its layer and its front.
  {
    std::vector<std::uint8_t> rusted(n);
    std::vector<PhaseShares> shares(n);
    for (std::size_t v = 0; v < n; ++v) {
      rusted[v] = result.vertex_values[kAge][v] >= 0;
      for (std::size_t c = 0; c < kConstituentCount; ++c) shares[v][c] = result.vertex_values[kOxide0 + c][v];
    }
    const VertexRustInput input{rusted, shares, result.vertex_values[kAge], result.vertex_values[kLoss], 0.0, s.up};
    VertexRustState look = vertex_rust_state(mesh, input);
    for (int c = 0; c < 3; ++c) {
      std::vector<float> plane(n);
      for (std::size_t v = 0; v < n; ++v) plane[v] = look.color[3 * v + c];
      result.vertex_names.push_back(std::string("color_") + "rgb"[c]);
      result.vertex_values.push_back(std::move(plane));
    }
    result.vertex_names.push_back("thickness");
    result.vertex_values.push_back(std::move(look.thickness));
    result.vertex_names.push_back("front");
    result.vertex_values.push_back(std::move(look.front));
  }
  out_span.report(1.0);

  report.target_mass_g = w.target_mass_g;
  report.lost_mass_g = w.lost_mass_g;
  report.area_m2 = surface.total_area();
  report.corroded_area_m2 = corroded_area;
  report.hole_area_m2 = hole_area;
  report.galvanic_factor = contact.factor;
  report.is_protected = contact.is_protected;
  report.start_points = w.start_points;
  report.initial_start_points = w.initial_start_points;
  report.holes = w.holes;
  report.steps = w.steps;
  report.texels = surface.count();
  report.seam_links = surface.seam_links();
  report.overlapping_texels = surface.overlapping_texels();
  report.contact_faces = contact.contact_faces;
  report.max_loss_m = max_loss;
  report.mean_loss_m = corroded_area > 0 ? loss_sum / corroded_area : 0;
  report.exhausted = w.exhausted;
  report.law = s.law.describe();
  result.report = std::move(report);
  return result;
}

}  // namespace corrode
