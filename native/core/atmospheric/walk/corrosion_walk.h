// The random walk of seed 001 sect. 3.2 ("corrosion spread", "calculating δ") on a TexelSurface,
// in SI units (ATMOSPHERIC-WALK.md):
// - each iteration spreads from a random corroded texel with a clean neighbour to one of those
//   neighbours, and deepens a random corroded texel with no clean neighbour (pitting mode: pits,
//   the texels of the fields' pit sites or else a random share, dig the pitting factor deeper);
// - δ of a texel comes from its local time: invert the law at its loss, take the increment of
//   the next time step, randomise it around that (U uniform in [1 - s, 1 + s]);
// - a texel whose loss reaches the sheet thickness is a hole and is chosen no more;
// - each time the surface-wide time passes a time step, a random number in [0, n0] of new start
//   points is added (the paper's surface-state variation);
// - when the rust can spread no further while clean metal remains (islands no start point fell
//   on, metal cut off by holes), a new start point is drawn, with or without add_start_points;
// - the walk stops when the mass lost equals w(T) A g, the last increment scaled to land on it.
// The walk is one sequential stream of random numbers: the same seed gives the same walk on any
// number of threads.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/atmospheric/law/corrosion_law.h"
#include "core/atmospheric/starting/start_points.h"
#include "core/atmospheric/surface/texel_fields.h"
#include "core/atmospheric/surface/texel_surface.h"
#include "core/util/large_buffer.h"
#include "core/util/progress.h"

namespace corrode {

struct WalkSettings {
  double years = 10;                 // T
  double thickness = 1.2e-3;         // metres
  double galvanic_factor = 1;        // g: the law runs g times faster (seed 001 sect. 2.2)
  int start_points = 5;              // n0
  bool add_start_points = true;      // the surface-state variation above
  bool pitting = false;
  double pitting_factor = 10;
  double pit_share = 0.05;           // pitting mode: share of newly corroded texels made pits
  double time_step = 1;              // years (Δt)
  double delta_spread = 0.5;         // s
  std::uint64_t seed = 0;
  // Where the metal corrodes faster and where pits form, at physical lengths (texel_fields.h);
  // null: δ's factor drawn per visit alone, pits at the start points and a random share of texels.
  const TexelFields* fields = nullptr;
};

enum class TexelState : std::uint8_t { Clean = 0, Corroded = 1, Hole = 2 };

// Per texel arrays on large_buffer pages (written in parallel, freed by the caller as it goes).
struct WalkResult {
  LargeVector<double> loss;               // per texel, metres, <= thickness
  LargeVector<TexelState> state;
  LargeVector<std::uint8_t> pit;          // 1 for pit texels (pitting mode)
  LargeVector<double> corroded_years;     // surface-wide time at which the texel corroded, -1 clean
  double target_mass_g = 0, lost_mass_g = 0;
  std::size_t start_points = 0, initial_start_points = 0, steps = 0, holes = 0;
  bool exhausted = false;                 // nothing left to corrode before the target
};

// Throws InvalidInput for settings out of range. `sampler` places start points (empty: nothing
// corrodes, as on a galvanically protected object).
WalkResult run_corrosion_walk(const TexelSurface& surface, const StartPointSampler& sampler,
                              const CorrosionLaw& law, const WalkSettings& settings, Progress::Span progress);

}  // namespace corrode
