// The seawater model (native/core/seawater/simulation/seawater_simulation.h): a small mesh and
// settings from bytes -> simulate_seawater over a few iterations on a coarse graph -> layers in
// [0, 1], finite blister heights, ages -1 or in [0, iterations], one history row per iteration.
//
// Input: the mesh (at most 16 vertices, 24 triangles), then the settings (see below).
#include "core/seawater/simulation/seawater_simulation.h"
#include "fuzz_input.h"

namespace {

using namespace corrode;
using corrode::fuzz::ByteReader;
using corrode::fuzz::require_finite;

void check(const SurfaceMesh& mesh, const SeawaterSettings& s, const SeawaterResult& r) {
  const std::size_t n = mesh.vertex_count();
  for (const auto& layer : r.layer) {
    if (layer.size() != n) std::abort();
    for (float x : layer) {
      require_finite(x, "layer");
      if (x < 0 || x > 1) std::abort();
    }
  }
  if (r.blister_height.size() != n || r.age.size() != n) std::abort();
  for (float x : r.blister_height) require_finite(x, "blister_height");
  for (float x : r.age) {
    require_finite(x, "age");
    if (x != -1 && (x < 0 || x > static_cast<float>(s.iterations))) std::abort();
  }
  if (r.history.size() != static_cast<std::size_t>(s.iterations)) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 4096) return 0;
  ByteReader in(data, size);
  return corrode::fuzz::run_one([&] {
    const SurfaceMesh mesh = corrode::fuzz::read_mesh(in, 16, 24);
    SeawaterSettings s;
    s.iterations = in.in_range(-1, 8);
    s.seed = in.u64();
    // A coarse graph keeps one input to milliseconds: spacing a share of the diagonal.
    const double share = in.parameter(1.0 / 24, 1.0 / 3);
    s.spacing = std::isfinite(share) ? mesh.bounding_diagonal() * share : share;
    const int currents = in.u8() % 3;
    for (int k = 0; k < currents; ++k)
      s.fields.currents.push_back(Current{{in.parameter(-1, 1), in.parameter(-1, 1), in.parameter(-1, 1)},
                                          in.parameter(0, 2), in.parameter(0, 60)});
    s.fields.current_samples = in.in_range(1, 3);
    s.fields.accessibility_rays = in.in_range(1, 3);
    s.fields.up = {in.parameter(-1, 1), in.parameter(-1, 1), in.parameter(-1, 1)};
    s.steps_per_current = in.in_range(0, 4);
    s.steady_current = in.in_range(-2, 2);
    s.seed_count = in.in_range(0, 8);
    s.seed_quantile = in.parameter(0, 1);
    s.seeds_by_position = in.flag();
    s.seed_cell_spacings = in.parameter(1, 8);
    s.trigger_deviations = in.parameter(-1, 3);
    s.pit_trigger_deviations = in.parameter(-1, 3);
    s.crack_trigger_deviations = in.parameter(-1, 3);
    s.feedback_strength = in.parameter(0, 0.1);
    s.feedback_radius = in.flag() ? mesh.bounding_diagonal() * in.parameter(0, 0.5) : 0;
    s.blister_scale = in.flag() ? in.parameter(0, 0.01) : 0;
    s.T1 = in.in_range(-4, 0);
    s.T2 = in.in_range(-1, 6);
    s.T3 = in.in_range(-1, 10);
    s.m = in.in_range(-1, 3);
    s.L1 = in.in_range(0, 12);
    if (in.flag())
      for (auto& row : s.weights)
        for (double& w : row) w = in.parameter(-1, 1);
    Progress progress;
    check(mesh, s, simulate_seawater(mesh, {}, s, progress));
  });
}
