#include "core/seawater/tendency.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_invoke.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/util/errors.h"
#include "core/util/parallel.h"

namespace corrode {

TendencyWeights table2_weights() {
  // Columns: max curvature, Gaussian curvature, accessibility, orientation, current, salts.
  return {{
      {0.17, 0.17, 0.17, 0.17, 0.17, 0.15},     // Fe3O4
      {0.2, 0.1, 0.3, -0.15, 0.15, 0.1},        // Fe2O3
      {0.1, 0.1, 0.25, 0.1, 0.2, 0.25},         // blister
      {-0.05, 0.05, -0.2, -0.25, -0.3, 0.05},   // deposit
      {0.2, 0.0, 0.15, -0.05, -0.3, 0.3},       // pit
      {0.15, 0.3, 0.2, 0.0, 0.25, 0.1},         // crack
  }};
}

namespace {

// The q-quantile of |values| (q in [0, 1]), by selection on a copy.
double abs_quantile(std::span<const float> values, double q) {
  if (values.empty()) return 0.0;
  VertexRow magnitudes(values.size());
  std::transform(values.begin(), values.end(), magnitudes.begin(), [](float x) { return std::fabs(x); });
  const auto k = static_cast<std::size_t>(q * static_cast<double>(magnitudes.size() - 1));
  std::nth_element(magnitudes.begin(), magnitudes.begin() + static_cast<std::ptrdiff_t>(k), magnitudes.end());
  return magnitudes[k];
}

// The largest of f(values[i]) over a non-empty row, block by block.
template <class F>
float largest(std::span<const float> values, F f) {
  return tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, values.size(), 16384), f(values[0]),
      [&](const tbb::blocked_range<std::size_t>& r, float best) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) best = std::max(best, f(values[i]));
        return best;
      },
      [](float a, float b) { return std::max(a, b); });
}

// Vertices per parallel task: every vertex is computed alone, so the split changes no bit.
constexpr std::size_t kGrain = 16384;

// Signed field -> [0, 1] with 0 at 0.5, scaled by `scale` (the 95th percentile of |x|) and
// clamped, so a few extreme vertices (a sharp corner, a sliver) cannot flatten the rest.
float signed_robust(float value, double scale) {
  return scale > 0 ? static_cast<float>(0.5 + 0.5 * std::clamp(value / scale, -1.0, 1.0)) : 0.5f;
}

}  // namespace

NormalisedFactors normalise_factors(const EnvironmentFields& fields, std::size_t current_row) {
  const std::size_t n = fields.orientation.size();
  const auto check = [n](std::span<const float> f, const char* name) {
    if (f.size() != n) throw InvalidInput(std::string("field '") + name + "' has the wrong length");
  };
  check(fields.curvature_max, "curvature_max");
  check(fields.curvature_gaussian, "curvature_gaussian");
  check(fields.accessibility, "accessibility");
  check(fields.salt, "salt");
  for (const auto& row : fields.current) check(row, "current");
  if (!fields.current.empty() && current_row >= fields.current.size())
    throw InvalidInput("current index out of range");

  NormalisedFactors out;
  auto& f = out.factor;
  // The two selections are the serial part: they run side by side.
  double scale_max = 0, scale_gaussian = 0;
  tbb::parallel_invoke([&] { scale_max = abs_quantile(fields.curvature_max, 0.95); },
                       [&] { scale_gaussian = abs_quantile(fields.curvature_gaussian, 0.95); });
  // Maxima block by block (exact in any order): serial, the four rows of the 1M torus took a
  // third of the normalisation.
  const float top_accessibility = n ? largest(fields.accessibility, [](float x) { return x; }) : 0.f;
  float strongest = 0;
  for (const auto& row : fields.current)
    strongest = std::max(strongest, largest(row, [](float x) { return std::fabs(x); }));
  for (std::size_t k = 0; k < kFactorCount; ++k) f[k].resize(n);
  parallel_blocks(n, kGrain, [&](std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v < end; ++v) {
      // M, G: signed curvatures, convex (and synclastic) above 0.5, concave (and saddle) below.
      f[0][v] = signed_robust(fields.curvature_max[v], scale_max);
      f[1][v] = signed_robust(fields.curvature_gaussian[v], scale_gaussian);
      // A: tangent-sphere radius over the largest radius on the mesh (the cap on open surfaces).
      f[2][v] = top_accessibility > 0 ? fields.accessibility[v] / top_accessibility : 0.f;
      // O: the dot of the normal with gravity (-up), to [0, 1]: undersides (1) corrode more than
      // topsides (0) (seed 000 sect. 4.1, after Chandler 1985).
      f[3][v] = 0.5f * (1.0f - fields.orientation[v]);
      // F: the current in force over the strongest |F| of all currents, to [0, 1] with still
      // water below 0.5; one scale for every current keeps their relative velocities (seed 000
      // Fig. 13). No currents, or none moving: a neutral 0.5.
      f[4][v] = strongest > 0 ? 0.5f + 0.5f * fields.current[current_row][v] / strongest : 0.5f;
      // S: the salt noise is already in [0, 1].
      f[5][v] = fields.salt[v];
    }
  });
  return out;
}

std::array<VertexRow, kRustTypeCount> compute_tendencies(const NormalisedFactors& factors,
                                                         const TendencyWeights& weights) {
  const std::size_t n = factors.factor[0].size();
  for (const auto& row : weights)
    for (double w : row)
      if (!std::isfinite(w)) throw InvalidInput("tendency weights must be finite");
  for (const auto& x : factors.factor)
    if (x.size() != n) throw InvalidInput("tendency factors differ in length");
  std::array<VertexRow, kRustTypeCount> out;
  for (auto& t : out) t.resize(n);
  parallel_blocks(n, kGrain, [&](std::size_t begin, std::size_t end) {
    for (std::size_t type = 0; type < kRustTypeCount; ++type) {
      float* t = out[type].data();
      std::fill(t + begin, t + end, 0.f);
      // Summed factor by factor in Table 2's column order, as one pass over all vertices would.
      for (std::size_t factor = 0; factor < kFactorCount; ++factor) {
        const float w = static_cast<float>(weights[type][factor]);
        if (w == 0.f) continue;
        const float* x = factors.factor[factor].data();
        for (std::size_t v = begin; v < end; ++v) t[v] += w * x[v];
      }
    }
  });
  return out;
}

}  // namespace corrode
