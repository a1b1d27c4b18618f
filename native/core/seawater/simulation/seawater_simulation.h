// The seawater model of seed 000 run end to end (sect. 3 Fig. 4): the environment fields and
// tendencies (sect. 4.1) on an even surface graph of a physical spacing, the rusting module's
// L-system (sect. 5) stepping over it, the seawater module answering its queries (sect. 4) and
// updating tendencies after each step (feedback, the dynamic current of sect. 4.2), and the
// layers carried back to the mesh's vertices.
//
// Call path: corrode.sim.simulate_seawater (addon/corrode/sim/seawater.py)
//   -> corrode._native.simulate_seawater (native/python/bind_seawater.cpp)
//   -> corrode::simulate_seawater (this header).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/appearance/vertex_state.h"
#include "core/bake/texel_image.h"
#include "core/fields/environment_fields.h"
#include "core/mesh/surface_mesh.h"
#include "core/seawater/lsystem/modules.h"
#include "core/seawater/tendency.h"
#include "core/util/progress.h"

namespace corrode {

// Nodes a crack may still claim when it germinates (p20; see lsystem::Parameters::crack_lifespan):
// 0, the paper's rule. Cracks mostly end where no neighbour qualifies long before their life runs
// out (a cap of 8 changes the crack share of a torus from 2.5% to 1.9%, of a 1 m plate not at all).
inline constexpr int kDefaultCrackLifespan = 0;

struct SeawaterSettings {
  int iterations = 69;          // derivation steps (seed 000 Fig. 15 runs to 69)
  double years = 5;             // years of immersion the run stands for (its look: seawater_rust_state.h)
  // With UVs (M * 3 * 2 floats, kept by the caller), the layers per texel of their layout too, at
  // map_resolution texels a side (seawater_maps.h).
  std::span<const float> uvs;
  int map_resolution = 1024;
  std::uint64_t seed = 0;       // seeds, graph sampling, field jitter, salt noise
  FieldSettings fields;         // currents, up, salt scale, rays ... (fields.seed is overridden)
  int steps_per_current = 1;    // q = 1 / frequency of Table 1
  int steady_current = -1;      // >= 0: that current always (steady flow); -1: the swing
  TendencyWeights weights = table2_weights();
  int seed_count = 24;          // k seeds of the axiom (24: see docs/seawater.md)
  double seed_quantile = 0.5;   // seeds among nodes whose oxide tendency is above this quantile
  // Seeds drawn by position (true): space is cut into cubes of seed_cell_spacings x h from the
  // world origin; each cube holding nodes gets a key hashed from (seed, cube), weighted by its
  // node count, and the k best cubes each give the eligible node nearest to a hashed point in
  // them. The draw then depends on where the surface is, not on how it is tessellated or sampled,
  // so two tessellations of one shape start from the same places. false: uniform among the
  // eligible node indices (environment/seed_selection.h).
  bool seeds_by_position = true;
  double seed_cell_spacings = 4;
  // Trigger rule (sect. 4): an upper type is bred at an oxide node when its z-score there exceeds
  // this many standard deviations. The paper says one; with Table 2's correlated tendencies one
  // deviation breeds blisters and deposits on half the oxide nodes and pits and cracks on a
  // quarter (measured, docs/seawater.md), so the defaults ask more, pits and cracks most.
  double trigger_deviations = 1.5;        // blister, deposit
  double pit_trigger_deviations = 2.5;    // pit (one node each)
  double crack_trigger_deviations = 2.0;  // crack (a line of nodes each)
  double spacing = 0;           // graph spacing h in metres; 0 = bounding diagonal / 200
  // Tendency drop at a new rusty node (Fig. 14). 0.003: on Table 2 tendencies (spread ~0.1)
  // oxide then covers ~23% of a torus by step 15, ~47% by 30 and ~60% by 69 from 24 seeds;
  // stronger drops spread faster, 0 stalls (measured; see docs/seawater.md).
  double feedback_strength = 0.003;
  double feedback_radius = 0;      // metres; 0 = 3 h
  double blister_scale = 0;        // metres of blister height per unit of a blister node's l; 0 = h / 200
  int T1 = 0;                      // torpid steps (< 0); 0 = -(q (k - 1)), at least -1 (sect. 5)
  int T2 = 5, T3 = 9, m = 2;       // bud steps, blister lifespan, torpid episodes (lsystem::Parameters)
  int L1 = lsystem::kL1;
  // Crack apex life at germination (lsystem::Parameters::crack_lifespan; 0: the paper's l - 1).
  int crack_lifespan = kDefaultCrackLifespan;
};

// One row per iteration, for plots and tests.
struct SeawaterStep {
  std::size_t living_apices = 0;
  std::size_t torpid_apices = 0;
  std::size_t buds = 0;
  std::array<std::size_t, kRustTypeCount> rusted{};  // nodes carrying each type
  int current = -1;                                  // 0-based current in force, -1 without currents
};

struct SeawaterResult {
  // Per vertex (ARCHITECTURE.md): layer densities in [0, 1] (0 where clean), blister height in
  // metres along the normal, and the iteration at which the vertex first rusted (-1: never).
  std::array<std::vector<float>, kRustTypeCount> layer;  // [type - 1]
  std::vector<float> blister_height;
  std::vector<float> age;
  std::vector<float> loss;  // metres of steel lost (seawater_rust_state.h)
  VertexRustState look;     // the rust's colour, thickness and front (core/appearance/vertex_state.h)
  TexelImage maps;          // per texel when UVs are given (seawater_maps.h), else empty
  std::vector<SeawaterStep> history;
  std::size_t graph_nodes = 0;
  double spacing = 0;
};

SeawaterResult simulate_seawater(const SurfaceMesh& mesh, const std::vector<SurfaceMesh>& occluders,
                                 const SeawaterSettings& settings, Progress& progress);

}  // namespace corrode
