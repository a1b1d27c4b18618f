// What a seawater run's rust looks like at each vertex (core/appearance/vertex_state.h): seed 000
// counts iterations, not years, so the run stands for `years` of immersion, and a rusted vertex
// has lost metal at Melchers' long-term immersion rate (about 0.06 mm a year, shared reference
// physics.md "Seawater") since the iteration it rusted at, by its oxide density. The paper's
// Fe3O4 layer is the black inner oxide; its reddish Fe2O3 layer is taken as marine rust's
// red-brown outer oxides (hematite, lepidocrocite, goethite), with chloride's akaganeite.
#pragma once

#include <vector>

#include "core/appearance/vertex_state.h"
#include "core/seawater/simulation/seawater_simulation.h"

namespace corrode {

inline constexpr double kImmersionLossPerYear = 0.06e-3;  // metres of steel a year, immersed

// What the rust is at one point of a run: its phases, its years under water and the steel lost.
struct SeawaterPointState {
  bool rusted = false;
  PhaseShares shares{};
  double years = 0, loss = 0;
};
SeawaterPointState seawater_point_state(double magnetite, double hematite, double age_iteration,
                                        const SeawaterSettings& settings);

// Fills result.loss and result.look from its layers and ages.
void add_seawater_rust_state(const SurfaceMesh& mesh, const SeawaterSettings& settings, SeawaterResult& result);

}  // namespace corrode
