#include "core/bake/pbr_texels.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include <tbb/enumerable_thread_specific.h>

#include "core/appearance/front_distance.h"
#include "core/appearance/rust_look.h"
#include "core/appearance/rust_state.h"
#include "core/util/errors.h"
#include "core/util/parallel.h"

namespace corrode {

namespace {

// The length of a texel on the surface, in metres: each triangle's texel footprint
// (|dP/du x dP/dv| / texels per unit area), the median over the map's area. The look's noises
// leave out what is finer than this (LookEvaluator::set_finest_length): the map cannot hold it.
double texel_length(const SurfaceMesh& mesh, const TexelGeometry& geometry, int width, int height, double metres_per_unit) {
  std::vector<std::pair<double, double>> lengths;  // (texel length, the triangle's texels)
  lengths.reserve(mesh.triangle_count());
  double total = 0;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const SurfaceDerivatives d = geometry.derivatives(static_cast<std::int32_t>(t));
    const double per_unit = length(cross(d.dpdu, d.dpdv));  // object area per unit of UV area
    const double area = mesh.triangle_area(t);
    if (!(per_unit > 0) || !(area > 0) || !std::isfinite(per_unit)) continue;
    const double texels = area / per_unit * width * height;
    lengths.emplace_back(std::sqrt(per_unit / (static_cast<double>(width) * height)) * metres_per_unit, texels);
    total += texels;
  }
  if (lengths.empty() || !(total > 0)) return 0;
  std::sort(lengths.begin(), lengths.end());
  double seen = 0;
  for (const auto& [length, texels] : lengths) {
    seen += texels;
    if (seen >= 0.5 * total) return length;
  }
  return lengths.back().first;
}

// Where one state layer comes from: a per-vertex field, a per-texel map, or nothing.
struct Source {
  const float* vertex = nullptr;
  std::optional<TexelMapSampler> texel;
  bool present() const { return vertex || texel; }
};

// The look graph's per-point inputs the bake feeds, and the layer each reads.
enum Slot { kColorR, kColorG, kColorB, kFront, kThickness, kLoss, kThrough, kPit, kCrack, kBlister, kDeposit, kSlots };
constexpr std::array<std::string_view, kSlots> kSlotLayer = {"color_r", "color_g", "color_b", "front", "thickness", "loss",
                                                             "through", "pit", "crack", "blister", "deposit"};

}  // namespace

PbrTexels evaluate_pbr_texels(const SurfaceMesh& mesh, const TexelCoverage& coverage, const TexelGeometry& geometry,
                              const PbrLayers& layers, const LookSettings& look, Progress::Span progress) {
  check_look_settings(look);
  const int w = coverage.width, h = coverage.height;
  const std::size_t n = mesh.vertex_count();
  const auto vertex_layer = [&](std::string_view name) -> const float* {
    for (const NamedField& f : layers.vertex)
      if (f.name == name) {
        if (f.values.size() != n) throw InvalidInput("layer '" + f.name + "' must have one value per vertex");
        return f.values.data();
      }
    return nullptr;
  };
  const auto texel_layer = [&](std::string_view name) -> const TexelLayer* {
    for (const TexelLayer& t : layers.texel)
      if (t.name == name) return &t;
    return nullptr;
  };
  std::array<Source, kSlots> source;
  for (std::size_t s = 0; s < kSlots; ++s) {
    if (const float* v = vertex_layer(kSlotLayer[s])) {
      source[s].vertex = v;
    } else if (const TexelLayer* t = texel_layer(kSlotLayer[s])) {
      source[s].texel.emplace(*t, layers.texel_coverage, w, h);
    }
  }
  // Holes: the share of metal eaten through where given, else the hole layer (a per-vertex hole
  // share opens at 0.5 and is made ragged by noise; a per-texel map is its own edge).
  bool through_from_texels = source[kThrough].texel.has_value();
  if (!source[kThrough].present()) {
    if (const float* v = vertex_layer("hole")) {
      source[kThrough].vertex = v;
    } else if (const TexelLayer* t = texel_layer("hole")) {
      source[kThrough].texel.emplace(*t, layers.texel_coverage, w, h);
      through_from_texels = true;
    }
  }
  std::vector<TexelMapSampler> texel_samplers;  // every texel layer, to tell rust where no front is given
  for (const TexelLayer& t : layers.texel) texel_samplers.emplace_back(t, layers.texel_coverage, w, h);
  const float* vertex_age = vertex_layer("age");
  const TexelLayer* texel_age_layer = texel_layer("age");
  std::optional<TexelMapSampler> texel_age;
  if (!vertex_age && texel_age_layer) texel_age.emplace(*texel_age_layer, layers.texel_coverage, w, h);

  // What per-vertex state is left out, derived from the layers (see the header).
  std::vector<std::uint8_t> rusted(n, 0);
  if (vertex_age) {
    for (std::size_t v = 0; v < n; ++v) rusted[v] = vertex_age[v] >= 0;
  } else {
    for (const NamedField& f : layers.vertex)
      for (std::size_t v = 0; v < n; ++v) rusted[v] = rusted[v] || f.values[v] > 0;
  }
  std::array<const float*, kConstituentCount> phases{};
  std::array<std::optional<TexelMapSampler>, kConstituentCount> texel_phases;
  bool any_phase = false;
  for (std::size_t c = 0; c < kConstituentCount; ++c) {
    phases[c] = vertex_layer(kConstituentNames[c]);
    if (!phases[c])
      if (const TexelLayer* t = texel_layer(kConstituentNames[c])) texel_phases[c].emplace(*t, layers.texel_coverage, w, h);
    any_phase = any_phase || phases[c] || texel_phases[c];
  }
  const bool vertex_state = !layers.vertex.empty();
  std::vector<float> derived_front, derived_color[3], derived_thickness;
  if (vertex_state && !source[kFront].present()) {
    derived_front = signed_front_distance(n, rusted, kFrontDistanceCap, [&](std::size_t i, auto&& f) {
      for (const std::uint32_t j : mesh.vertex_neighbours(i)) f(j, length(mesh.position(j) - mesh.position(i)) * look.metres_per_unit);
    });
    source[kFront].vertex = derived_front.data();
  }
  const auto vertex_shares = [&](std::size_t v) {
    PhaseShares shares{};
    for (std::size_t c = 0; c < kConstituentCount; ++c) shares[c] = phases[c] ? phases[c][v] : 0.0;
    return shares;
  };
  if (vertex_state && !source[kColorR].present() && !texel_phases[0] && !texel_phases[1]) {
    for (auto& plane : derived_color) plane.resize(n);
    for (std::size_t v = 0; v < n; ++v) {
      const LinearRgb c = rust_color(vertex_shares(v), {3.0, 0.0, 0.0});
      derived_color[0][v] = static_cast<float>(c.r), derived_color[1][v] = static_cast<float>(c.g);
      derived_color[2][v] = static_cast<float>(c.b);
    }
    for (int c = 0; c < 3; ++c) source[kColorR + c].vertex = derived_color[c].data();
  }
  const float* vertex_loss = source[kLoss].vertex;
  if (vertex_state && !source[kThickness].present() && !source[kLoss].texel) {
    derived_thickness.resize(n);
    for (std::size_t v = 0; v < n; ++v) {
      const PhaseShares shares = vertex_shares(v);
      double density = 0;
      for (double s : shares) density += s;
      derived_thickness[v] = static_cast<float>(vertex_loss ? vertex_loss[v] * rust_expansion(shares)
                                                            : 1e-4 * std::min(1.0, density));
    }
    source[kThickness].vertex = derived_thickness.data();
  }

  const LookGraph& graph = rust_look_graph();
  const std::size_t position_input = graph.input("Position");
  std::array<std::size_t, kSlots> slot_input{};
  const std::array<std::string_view, kSlots> slot_name = {"Rust Color", "Rust Color", "Rust Color", "Front", "Thickness",
                                                         "Loss", "Through", "Pit", "Crack", "Blister", "Deposit"};
  for (std::size_t s = 0; s < kSlots; ++s) slot_input[s] = graph.input(slot_name[s]);
  const std::size_t out_color = graph.output("Base Color"), out_roughness = graph.output("Roughness"),
                    out_metallic = graph.output("Metallic"), out_height = graph.output("Height"),
                    out_alpha = graph.output("Alpha"), out_rust = graph.output("Rust");

  const std::size_t texels = coverage.triangle.size();
  PbrTexels out;
  for (FloatPlane* plane : {&out.base_color[0], &out.base_color[1], &out.base_color[2], &out.roughness, &out.metallic,
                            &out.height, &out.opacity, &out.age, &out.rust})
    plane->resize(texels);  // every texel is written below
  out.has_age = vertex_age || texel_age;
  struct RowTotals {
    std::size_t covered = 0, rust = 0;
    double height_min = std::numeric_limits<double>::infinity(), height_max = -std::numeric_limits<double>::infinity();
  };
  std::vector<RowTotals> row_totals(static_cast<std::size_t>(h));
  const double finest_length = texel_length(mesh, geometry, w, h, look.metres_per_unit);
  tbb::enumerable_thread_specific<std::unique_ptr<LookEvaluator>> evaluators;
  struct RowScratch {
    std::vector<int> columns;
    std::array<std::vector<float>, 3> position, color;
    std::array<std::vector<float>, kSlots> value;
    std::vector<float> age, roughness, metallic, height, alpha, rust;
  };
  tbb::enumerable_thread_specific<RowScratch> scratches;

  parallel_for_reporting(static_cast<std::size_t>(h), progress, [&](std::size_t row) {
    const int y = static_cast<int>(row);
    const std::size_t base = static_cast<std::size_t>(y) * w;
    // The row's working arrays, kept by the thread from row to row: made anew, each row's
    // would be fresh pages from the kernel.
    RowScratch& scratch = scratches.local();
    std::vector<int>& columns = scratch.columns;  // covered texels of the row
    columns.clear();
    for (int x = 0; x < w; ++x) {
      const std::size_t i = base + x;
      if (coverage.triangle[i] >= 0) {
        columns.push_back(x);
        continue;
      }
      for (FloatPlane* plane : {&out.base_color[0], &out.base_color[1], &out.base_color[2], &out.roughness,
                                &out.metallic, &out.height, &out.opacity, &out.rust})
        (*plane)[i] = 0.f;
      out.age[i] = -1.f;
    }
    const std::size_t m = columns.size();
    if (m == 0) return;
    std::array<std::vector<float>, 3>& position = scratch.position;
    for (auto& p : position) p.resize(m);
    std::array<std::vector<float>, kSlots>& value = scratch.value;
    for (auto& v : value) v.clear();
    for (std::size_t s = 0; s < kSlots; ++s)
      if (source[s].present() || (s == kFront && !texel_samplers.empty())) value[s].resize(m);
    const bool texel_color = !source[kColorR].present(), texel_thickness = !source[kThickness].present();
    if (texel_color)
      for (int c = 0; c < 3; ++c) value[kColorR + c].resize(m);
    if (texel_thickness) value[kThickness].resize(m);
    std::vector<float>& age = scratch.age;
    age.assign(m, -1.f);
    for (std::size_t k = 0; k < m; ++k) {
      const int x = columns[k];
      const std::size_t i = base + x;
      const std::int32_t t = coverage.triangle[i];
      const float* bary = &coverage.barycentric[3 * i];
      const Triangle& tri = mesh.triangle(static_cast<std::size_t>(t));
      const Vec3 p = geometry.position(t, bary) * look.metres_per_unit;
      position[0][k] = static_cast<float>(p.x), position[1][k] = static_cast<float>(p.y), position[2][k] = static_cast<float>(p.z);
      for (std::size_t s = 0; s < kSlots; ++s) {
        if (source[s].vertex) {
          const float* v = source[s].vertex;
          value[s][k] = bary[0] * v[tri[0]] + bary[1] * v[tri[1]] + bary[2] * v[tri[2]];
        } else if (source[s].texel) {
          value[s][k] = source[s].texel->at(x, y);
        }
      }
      if (texel_color || texel_thickness) {  // from the constituents of the texel maps
        PhaseShares shares{};
        double density = 0;
        for (std::size_t c = 0; c < kConstituentCount; ++c) {
          shares[c] = texel_phases[c] ? texel_phases[c]->at(x, y) : 0.0;
          density += shares[c];
        }
        if (texel_color) {
          // A texel's age is the years since it rusted (the atmospheric maps'); up, the object's +Z.
          const double years = texel_age ? std::max(0.0f, texel_age->at(x, y)) : 3.0;
          const LinearRgb c = rust_color(shares, {years, geometry.frame(t, bary).normal.z, 0.0});
          value[kColorR][k] = static_cast<float>(c.r), value[kColorG][k] = static_cast<float>(c.g);
          value[kColorB][k] = static_cast<float>(c.b);
        }
        if (texel_thickness)
          value[kThickness][k] = static_cast<float>(source[kLoss].present() ? value[kLoss][k] * rust_expansion(shares)
                                                                            : 1e-4 * std::min(1.0, density));
      }
      if (!source[kFront].present() && !texel_samplers.empty()) {
        // Texel maps without a front: rusted (age >= 0, or without an age any layer > 0) or not.
        bool rusted_texel = false;
        if (texel_age) {
          rusted_texel = texel_age->at(x, y) >= 0;
        } else {
          for (const TexelMapSampler& sampler : texel_samplers) rusted_texel = rusted_texel || sampler.at(x, y) > 0;
        }
        value[kFront][k] = rusted_texel ? static_cast<float>(kFrontDistanceCap) : -static_cast<float>(kFrontDistanceCap);
      }
      if (vertex_age) {  // the mean age of the rusted corners
        double sum = 0, weight = 0;
        for (int c = 0; c < 3; ++c)
          if (rusted[tri[c]]) sum += bary[c] * vertex_age[tri[c]], weight += bary[c];
        age[k] = weight > 0 ? static_cast<float>(sum / weight) : -1.f;
      } else if (texel_age) {
        age[k] = texel_age->at(x, y);
      }
    }
    if (!any_phase && texel_color) {
      // Nothing says what the rust is made of: fresh rust's colour (the run's own is not known).
      const LinearRgb c = rust_color({}, {0.0, 0.0, 0.0});
      std::fill(value[kColorR].begin(), value[kColorR].end(), static_cast<float>(c.r));
      std::fill(value[kColorG].begin(), value[kColorG].end(), static_cast<float>(c.g));
      std::fill(value[kColorB].begin(), value[kColorB].end(), static_cast<float>(c.b));
    }

    // One evaluator a thread, its settings written once: each made anew would clear its planes
    // (fresh pages) and its noise caches for every row.
    std::unique_ptr<LookEvaluator>& kept = evaluators.local();
    if (!kept) {
      kept = std::make_unique<LookEvaluator>(graph);
      apply_look_settings(*kept, graph, look);
      kept->set_finest_length(finest_length);
      kept->set_uniform(graph.input("Time"), 1e30f);  // the end state
      // A per-texel field is its own edge (a little raggedness at most); a per-vertex hole share
      // is made ragged by noise.
      kept->set_uniform(graph.input("Through Noise"), through_from_texels ? 0.05f : 0.3f);
    }
    LookEvaluator& evaluator = *kept;
    evaluator.set_varying(position_input, position[0].data(), position[1].data(), position[2].data());
    if (!value[kColorR].empty())
      evaluator.set_varying(slot_input[kColorR], value[kColorR].data(), value[kColorG].data(), value[kColorB].data());
    for (std::size_t s = kFront; s < kSlots; ++s)
      if (!value[s].empty()) evaluator.set_varying(slot_input[s], value[s].data());
    std::array<std::vector<float>, 3>& color = scratch.color;
    for (auto& c : color) c.resize(m);
    std::vector<float>&roughness = scratch.roughness, &metallic = scratch.metallic, &height = scratch.height,
                       &alpha = scratch.alpha, &rust = scratch.rust;
    for (std::vector<float>* plane : {&roughness, &metallic, &height, &alpha, &rust}) plane->resize(m);
    evaluator.bind_output(out_color, color[0].data(), color[1].data(), color[2].data());
    evaluator.bind_output(out_roughness, roughness.data());
    evaluator.bind_output(out_metallic, metallic.data());
    evaluator.bind_output(out_height, height.data());
    evaluator.bind_output(out_alpha, alpha.data());
    evaluator.bind_output(out_rust, rust.data());
    evaluator.run(m);

    RowTotals& totals = row_totals[row];
    // The normal map's slopes are taken in object space (TexelGeometry): heights in object units.
    const float to_object_units = static_cast<float>(1.0 / look.metres_per_unit);
    for (std::size_t k = 0; k < m; ++k) {
      const std::size_t i = base + columns[k];
      for (int c = 0; c < 3; ++c) out.base_color[c][i] = color[c][k];
      out.roughness[i] = roughness[k];
      out.metallic[i] = metallic[k];
      out.height[i] = height[k] * to_object_units;
      out.opacity[i] = alpha[k];
      out.rust[i] = rust[k] > 0.5f ? 1.f : 0.f;
      out.age[i] = out.has_age && out.rust[i] > 0 ? age[k] : -1.f;
      ++totals.covered;
      totals.rust += out.rust[i] > 0;
      totals.height_min = std::min(totals.height_min, static_cast<double>(out.height[i]));
      totals.height_max = std::max(totals.height_max, static_cast<double>(out.height[i]));
    }
  });
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const RowTotals& totals : row_totals) {
    out.covered_texels += totals.covered;
    out.rust_texels += totals.rust;
    lo = std::min(lo, totals.height_min);
    hi = std::max(hi, totals.height_max);
  }
  if (lo <= hi) {
    out.height_min = lo;
    out.height_max = hi;
  }
  return out;
}

}  // namespace corrode
