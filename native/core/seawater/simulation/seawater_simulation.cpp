#include "core/seawater/simulation/seawater_simulation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <variant>

#include "core/seawater/environment/current_schedule.h"
#include "core/seawater/environment/feedback.h"
#include "core/seawater/environment/graph_transfer.h"
#include "core/seawater/environment/seed_selection.h"
#include "core/seawater/environment/surface_graph.h"
#include "core/seawater/lsystem/derivation.h"
#include "core/seawater/query/seawater_query.h"
#include "core/seawater/simulation/current_tendencies.h"
#include "core/seawater/simulation/seawater_maps.h"
#include "core/seawater/simulation/seawater_rust_state.h"
#include "core/util/errors.h"
#include "core/util/memory_budget.h"
#include "core/util/random.h"
#include "core/util/release_storage.h"

namespace corrode {

namespace {

using TypeArrays = std::array<std::vector<float>, kRustTypeCount>;
constexpr std::uint32_t kNoSeed = 0xffffffffu;

void validate(const SeawaterSettings& s) {
  const auto require = [](bool ok, const std::string& what) {
    if (!ok) throw InvalidInput("seawater: " + what);
  };
  require(s.iterations >= 0 && s.iterations <= 100000, "iterations must be in [0, 100000]");
  require(std::isfinite(s.years) && s.years > 0 && s.years <= 1000, "years must be in (0, 1000]");
  require(s.map_resolution >= 8 && s.map_resolution <= 16384, "map_resolution must be in [8, 16384]");
  require(s.seed_count >= 1 && s.seed_count <= 1000000, "seed_count must be in [1, 1000000]");
  require(s.seed_quantile >= 0 && s.seed_quantile <= 1, "seed_quantile must be in [0, 1]");
  require(std::isfinite(s.spacing) && s.spacing >= 0, "spacing must be finite and >= 0");
  require(std::isfinite(s.feedback_strength) && s.feedback_strength >= 0, "feedback_strength must be finite and >= 0");
  require(std::isfinite(s.feedback_radius) && s.feedback_radius >= 0, "feedback_radius must be finite and >= 0");
  require(std::isfinite(s.blister_scale) && s.blister_scale >= 0, "blister_scale must be finite and >= 0");
  require(s.steps_per_current >= 1 && s.steps_per_current <= 100000, "steps_per_current must be in [1, 100000]");
  require(s.steady_current >= -1 &&
              (s.steady_current < 0 || static_cast<std::size_t>(s.steady_current) < s.fields.currents.size()),
          "steady_current must name one of the currents (or be -1 for the swing)");
  require(s.T1 <= 0, "T1 must be < 0 (0 = default)");
  require(s.L1 >= 1 && s.L1 <= 100000, "L1 must be in [1, 100000]");
  require(std::isfinite(s.seed_cell_spacings) && s.seed_cell_spacings >= 1 && s.seed_cell_spacings <= 1e6,
          "seed_cell_spacings must be in [1, 1e6]");
  require(std::isfinite(s.trigger_deviations), "trigger_deviations must be finite");
  require(std::isfinite(s.pit_trigger_deviations), "pit_trigger_deviations must be finite");
  require(std::isfinite(s.crack_trigger_deviations), "crack_trigger_deviations must be finite");
  for (const auto& row : s.weights)
    for (double w : row) require(std::isfinite(w), "weights must be finite");
}

// Density of rust t where it formed: its tendency relative to the distribution's range ("the
// tendency distribution reasonably describes the density of rust", seed 000 sect. 6), never
// below a quarter so every rusted node shows.
float density(float value, float low, float high) {
  if (!(high > low)) return 1.0f;
  return std::clamp((value - low) / (high - low), 0.25f, 1.0f);
}

constexpr std::uint64_t kSeedCellStream = 0x5eedce11ull;

// Seeds by position (SeawaterSettings::seeds_by_position): cubes of side `cell` from the world
// origin; a cube holding c nodes gets the key log(u) / c with u hashed from (seed, cube), so the
// k cubes of largest key are a sample weighted by the surface inside them (Efraimidis-Spirakis),
// and each chosen cube gives its eligible node nearest to a point hashed inside it. Cubes whose
// nodes are all ineligible are skipped. Fewer than k cubes: the rest uniformly among the other
// eligible nodes. Ascending node order, like select_seeds.
std::vector<std::uint32_t> seeds_by_position(std::span<const Vec3> positions, std::span<const float> first_layer,
                                             std::size_t count, double quantile, double cell,
                                             std::uint64_t seed) {
  const std::size_t n = positions.size();
  if (n == 0 || count == 0) return {};
  std::vector<float> sorted(first_layer.begin(), first_layer.end());
  const auto rank = static_cast<std::size_t>(std::floor(quantile * static_cast<double>(n - 1)));
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(rank), sorted.end());
  const float cut = sorted[rank];

  struct Cell {
    std::array<std::int64_t, 3> key;
    std::uint32_t node;
  };
  std::vector<Cell> cells(n);
  for (std::size_t v = 0; v < n; ++v) {
    for (int a = 0; a < 3; ++a) cells[v].key[a] = static_cast<std::int64_t>(std::floor(positions[v][a] / cell));
    cells[v].node = static_cast<std::uint32_t>(v);
  }
  std::sort(cells.begin(), cells.end(), [](const Cell& a, const Cell& b) {
    return a.key != b.key ? a.key < b.key : a.node < b.node;
  });
  struct Pick {
    double key;
    std::uint32_t node;
  };
  std::vector<Pick> picks;
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j < n && cells[j].key == cells[i].key) ++j;
    std::uint64_t h = hash_combine(seed, kSeedCellStream, static_cast<std::uint64_t>(cells[i].key[0]));
    h = hash_combine(h, kSeedCellStream, static_cast<std::uint64_t>(cells[i].key[1]));
    h = hash_combine(h, kSeedCellStream, static_cast<std::uint64_t>(cells[i].key[2]));
    Random random(h, kSeedCellStream);
    const double u = std::max(random.uniform(), 1e-300);
    const double ox = random.uniform(), oy = random.uniform(), oz = random.uniform();
    const Vec3 target{(static_cast<double>(cells[i].key[0]) + ox) * cell, (static_cast<double>(cells[i].key[1]) + oy) * cell,
                      (static_cast<double>(cells[i].key[2]) + oz) * cell};
    std::uint32_t best = kNoSeed;
    double best_d = 0;
    for (std::size_t k = i; k < j; ++k) {
      const std::uint32_t v = cells[k].node;
      if (first_layer[v] < cut) continue;
      const double d = length_squared(positions[v] - target);
      if (best == kNoSeed || d < best_d) {
        best = v;
        best_d = d;
      }
    }
    if (best != kNoSeed) picks.push_back({std::log(u) / static_cast<double>(j - i), best});
    i = j;
  }
  std::sort(picks.begin(), picks.end(), [](const Pick& a, const Pick& b) {
    return a.key != b.key ? a.key > b.key : a.node < b.node;
  });
  std::vector<std::uint32_t> out;
  for (std::size_t i = 0; i < picks.size() && out.size() < count; ++i) out.push_back(picks[i].node);
  if (out.size() < count) {
    // The nodes already chosen drop to the lowest finite tendency (select_seeds refuses
    // non-finite ones); a node chosen twice, possible only when that is also the cut, is dropped
    // below.
    std::vector<float> rest(first_layer.begin(), first_layer.end());
    for (std::uint32_t v : out) rest[v] = std::numeric_limits<float>::lowest();
    SeedThreshold absolute;
    absolute.kind = SeedThreshold::Kind::Absolute;
    absolute.value = std::nextafter(static_cast<double>(cut), -std::numeric_limits<double>::infinity());
    for (std::uint32_t v : select_seeds(rest, count - out.size(), absolute, seed)) out.push_back(v);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace

SeawaterResult simulate_seawater(const SurfaceMesh& mesh, const std::vector<SurfaceMesh>& occluders,
                                 const SeawaterSettings& settings, Progress& progress) {
  validate(settings);
  if (!settings.uvs.empty()) {
    if (settings.uvs.size() != mesh.triangle_count() * 6)
      throw InvalidInput("uvs must hold one (u, v) per triangle corner");
    const std::size_t texels = static_cast<std::size_t>(settings.map_resolution) * settings.map_resolution;
    check_memory_budget(texels * kSeawaterMapBytesPerTexel,
                        "seawater maps of " + std::to_string(settings.map_resolution) + " x " +
                            std::to_string(settings.map_resolution) + " texels",
                        "choose a lower map resolution");
  }
  FieldSettings field_settings = settings.fields;
  field_settings.seed = settings.seed;
  Progress::Span fields_span(progress, 0.0, 0.5, "fields");
  Progress fields_progress([&](double f, std::string_view) {
    fields_span.report(f);
    return true;
  });
  // The fields are read only to make the tendencies below; they are freed once those exist.
  EnvironmentFields fields = compute_environment_fields(mesh, occluders, field_settings, fields_progress);

  progress.report(0.5, "surface graph");
  SurfaceGraphSettings graph_settings;
  graph_settings.spacing = settings.spacing;
  graph_settings.seed = settings.seed;
  const SurfaceGraph graph(mesh, graph_settings);
  const double h = graph.spacing();
  if (graph.node_count() == 0)
    throw InvalidInput("seawater: spacing " + std::to_string(h) +
                       " m is too coarse for this mesh: the surface graph has no nodes");

  SeawaterResult result;
  result.graph_nodes = graph.node_count();
  result.spacing = h;
  // What the run leaves per node; the run's own state (tendencies, module string, feedback) is
  // scoped to the block below so that it is freed before the transfer's lookup grid is built.
  TypeArrays node_layer;
  std::vector<float> height;
  std::vector<float> node_age;
  {
    // The tendencies under each current (current_tendencies.h).
    CurrentTendencies base(mesh, graph, fields, settings.weights);
    const std::size_t current_count = base.current_count();
    const bool has_currents = !fields.current.empty();
    fields = EnvironmentFields{};
    const CurrentSchedule schedule =
        settings.steady_current >= 0 ? CurrentSchedule::steady(current_count, static_cast<std::size_t>(settings.steady_current))
                                     : CurrentSchedule::swing(current_count, static_cast<std::size_t>(settings.steps_per_current));

    lsystem::Parameters parameters;
    parameters.L1 = settings.L1;
    parameters.T1 = settings.T1 < 0 ? settings.T1 : -static_cast<int>(default_torpid_steps(schedule));
    parameters.T2 = settings.T2;
    parameters.T3 = settings.T3;
    parameters.m = settings.m;
    parameters.crack_lifespan = settings.crack_lifespan;
    parameters.validate();

    TendencyFeedback feedback(graph.positions(), graph.neighbour_start(), graph.neighbour_index(),
                              FeedbackSettings::uniform(settings.feedback_strength,
                                                        settings.feedback_radius > 0 ? settings.feedback_radius : 3 * h));

    // The axiom: seeds among the nodes where the first layer is likely (sect. 5).
    // The tendencies in force, rewritten at the start of every step.
    TypeArrays tendency;
    const std::size_t first = schedule.current_at(1);
    SeedThreshold threshold;
    threshold.value = settings.seed_quantile;
    base.write(first, tendency);
    const auto first_layer = first_layer_tendency(tendency[0], tendency[1]);
    const auto seeds =
        settings.seeds_by_position
            ? seeds_by_position(graph.positions(), first_layer, static_cast<std::size_t>(settings.seed_count),
                                settings.seed_quantile, settings.seed_cell_spacings * h, settings.seed)
            : select_seeds(first_layer, static_cast<std::size_t>(settings.seed_count), threshold, settings.seed);
    lsystem::ModuleString string = lsystem::axiom(seeds, parameters);

    const std::size_t n = graph.node_count();
    std::array<std::vector<std::uint8_t>, seawater::kLayerCount> rusted;
    std::array<std::vector<std::uint8_t>, seawater::kLayerCount> layer_type;  // which type holds the layer
    // resize, which zero-fills these empty rows as assign(n, 0) would: g++ 14 at -O3 misreads the
    // latter's length as unbounded (-Wstringop-overflow).
    for (auto& r : rusted) r.resize(n);
    for (auto& r : layer_type) r.resize(n);
    std::vector<int> first_rusted(n, -1);
    std::array<std::size_t, kRustTypeCount> rusted_count{};

    seawater::Environment environment;
    environment.graph = {graph.neighbour_start(), graph.neighbour_index()};
    environment.tendency = &tendency;
    environment.rusted = &rusted;
    environment.positions = graph.positions();
    for (int u = 3; u <= 4; ++u) environment.trigger_deviations[static_cast<std::size_t>(u - 1)] = settings.trigger_deviations;
    environment.upper_layers_need_oxide = true;
    environment.trigger_deviations[4] = settings.pit_trigger_deviations;
    environment.trigger_deviations[5] = settings.crack_trigger_deviations;
    // Where each running crack came from, so it keeps its direction (p7 follows M[0]): a crack's
    // query at p records p for the candidates it hands on; the queries are answered in string
    // order, so this is deterministic.
    std::vector<std::uint32_t> crack_from(graph.node_count(), seawater::kNoNode);
    const lsystem::QueryFunction ask = [&](const lsystem::Query& pending, const lsystem::Apex& apex) {
      const bool crack = lsystem::rust_type(apex.t, parameters.P) == 6;
      const bool running = pending.c > 0 || lsystem::torpid_episodes(apex.t, parameters.P) > 0;
      const std::uint32_t from = crack && running ? crack_from[apex.p] : seawater::kNoNode;
      seawater::QueryResult answer = seawater::query(environment, apex.p, apex.t, pending.c, parameters.P, from);
      if (crack)
        for (std::size_t i = 0; i < std::min<std::size_t>(2, answer.candidates.size()); ++i)
          crack_from[answer.candidates[i]] = apex.p;
      return lsystem::Query{std::move(answer.candidates), answer.count, answer.trigger};
    };
    const lsystem::TakenFunction taken = [&](lsystem::VertexId v, int layer) {
      return rusted[static_cast<std::size_t>(layer)][v] != 0;
    };

    for (int iteration = 1; iteration <= settings.iterations; ++iteration) {
      // The environment at the start of the step: the current in force, minus the feedback.
      const std::size_t current = schedule.current_at(static_cast<std::size_t>(iteration));
      base.write(current, tendency);
      for (std::size_t t = 0; t < kRustTypeCount; ++t) feedback.lower(static_cast<RustType>(t + 1), tendency[t]);
      environment.stats = seawater::distribution_stats(tendency);

      lsystem::Derivation derived = lsystem::step(std::move(string), parameters, ask, taken);
      string = std::move(derived.string);

      // Update (sect. 3): the new rust nodes claim their layer and lower the tendencies around them.
      std::vector<RustEvent> events;
      for (const lsystem::Rust& r : derived.report.new_rust) {
        const int type = lsystem::rust_type(r.t, parameters.P);
        if (type < 1 || type > 6) continue;
        const auto layer = static_cast<std::size_t>(lsystem::rust_layer(type));
        if (!rusted[layer][r.p]) {
          rusted[layer][r.p] = 1;
          layer_type[layer][r.p] = static_cast<std::uint8_t>(type);
          ++rusted_count[static_cast<std::size_t>(type - 1)];
        }
        if (first_rusted[r.p] < 0) first_rusted[r.p] = iteration;
        events.push_back({r.p, static_cast<RustType>(type)});
      }
      feedback.apply(events);

      SeawaterStep row;
      for (const lsystem::Module& module : string) {
        if (std::holds_alternative<lsystem::Apex>(module)) ++row.living_apices;
        if (const auto* bud = std::get_if<lsystem::Bud>(&module)) (bud->d < 0 ? row.torpid_apices : row.buds) += 1;
      }
      row.rusted = rusted_count;
      row.current = has_currents ? static_cast<int>(current) : -1;
      result.history.push_back(row);
      progress.report(0.55 + 0.4 * iteration / std::max(1, settings.iterations), "seawater steps");
    }

    // Per node: layer densities, blister heights (p21: proportional to the node's l).
    progress.report(0.95, "transfer");
    const std::size_t last = schedule.current_at(static_cast<std::size_t>(std::max(1, settings.iterations)));
    const double blister_scale = settings.blister_scale > 0 ? settings.blister_scale : h / 200;
    height.assign(n, 0.f);
    for (const lsystem::Module& module : string)
      if (const auto* r = std::get_if<lsystem::Rust>(&module))
        if (lsystem::rust_type(r->t, parameters.P) == 3 && r->l > 0)
          height[r->p] = std::max(height[r->p], static_cast<float>(r->l * blister_scale));
    // The string is done with: its memory goes before the layers'. The layers' densities read
    // the base tendencies under the last current.
    release_storage(string);
    base.write(last, tendency);
    for (std::size_t t = 0; t < kRustTypeCount; ++t) {
      const auto& base_t = tendency[t];
      const auto [low, high] = std::minmax_element(base_t.begin(), base_t.end());
      const auto layer = static_cast<std::size_t>(lsystem::rust_layer(static_cast<int>(t + 1)));
      node_layer[t].assign(n, 0.f);
      for (std::size_t v = 0; v < n; ++v)
        if (layer_type[layer][v] == t + 1) node_layer[t][v] = density(base_t[v], *low, *high);
    }
    node_age.assign(first_rusted.begin(), first_rusted.end());
  }

  if (!settings.uvs.empty()) {
    SeawaterNodeValues values;
    for (std::size_t t = 0; t < kRustTypeCount; ++t) values.layer[t] = node_layer[t];
    values.blister_height = height;
    values.age = node_age;
    result.maps = seawater_maps(mesh, settings.uvs, settings.map_resolution, graph, values, settings,
                                Progress::Span(progress, 0.95, 0.99, "maps"));
  }
  const NodeToVertexTransfer transfer(mesh, graph);
  for (std::size_t t = 0; t < kRustTypeCount; ++t) {
    result.layer[t] = transfer.smooth(node_layer[t]);
    release_storage(node_layer[t]);
  }
  result.blister_height = transfer.smooth(height);
  result.age = transfer.nearest<float>(node_age);
  // The layer order (seed 000 sect. 2): nothing above where no oxide lies below. A vertex on no
  // triangle (isolated, or only on degenerate ones) is not on the surface: it stays clean rather
  // than reading the nearest node however far.
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    if (mesh.vertex_triangles(v).empty()) {
      result.layer[0][v] = result.layer[1][v] = 0;
      result.age[v] = -1;
    }
    if (result.layer[0][v] > 0 || result.layer[1][v] > 0) continue;
    for (std::size_t t = 2; t < kRustTypeCount; ++t) result.layer[t][v] = 0;
    result.blister_height[v] = 0;
  }
  add_seawater_rust_state(mesh, settings, result);
  progress.report(1.0, "transfer");
  return result;
}

}  // namespace corrode
