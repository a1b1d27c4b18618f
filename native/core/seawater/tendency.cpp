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

namespace {

// What the normalisation divides by, from whole rows: the fields checked against each other.
struct FactorScales {
  double max_curvature = 0, gaussian = 0;
  float top_accessibility = 0, strongest_current = 0;
};

FactorScales factor_scales(const EnvironmentFields& fields, std::size_t current_row) {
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
  FactorScales scales;
  // The two selections are the serial part: they run side by side.
  tbb::parallel_invoke([&] { scales.max_curvature = abs_quantile(fields.curvature_max, 0.95); },
                       [&] { scales.gaussian = abs_quantile(fields.curvature_gaussian, 0.95); });
  // Maxima block by block (exact in any order): serial, the four rows of the 1M torus took a
  // third of the normalisation.
  scales.top_accessibility = n ? largest(fields.accessibility, [](float x) { return x; }) : 0.f;
  for (const auto& row : fields.current)
    scales.strongest_current = std::max(scales.strongest_current, largest(row, [](float x) { return std::fabs(x); }));
  return scales;
}

// The six factors of vertex v, in Table 2's column order.
void normalised(const EnvironmentFields& fields, const FactorScales& scales, std::size_t current_row,
                std::size_t v, float* f) {
  // M, G: signed curvatures, convex (and synclastic) above 0.5, concave (and saddle) below.
  f[0] = signed_robust(fields.curvature_max[v], scales.max_curvature);
  f[1] = signed_robust(fields.curvature_gaussian[v], scales.gaussian);
  // A: tangent-sphere radius over the largest radius on the mesh (the cap on open surfaces).
  f[2] = scales.top_accessibility > 0 ? fields.accessibility[v] / scales.top_accessibility : 0.f;
  // O: the dot of the normal with gravity (-up), to [0, 1]: undersides (1) corrode more than
  // topsides (0) (seed 000 sect. 4.1, after Chandler 1985).
  f[3] = 0.5f * (1.0f - fields.orientation[v]);
  // F: the current in force over the strongest |F| of all currents, to [0, 1] with still
  // water below 0.5; one scale for every current keeps their relative velocities (seed 000
  // Fig. 13). No currents, or none moving: a neutral 0.5.
  f[4] = scales.strongest_current > 0 ? 0.5f + 0.5f * fields.current[current_row][v] / scales.strongest_current : 0.5f;
  // S: the salt noise is already in [0, 1].
  f[5] = fields.salt[v];
}

void check_weights(const TendencyWeights& weights) {
  for (const auto& row : weights)
    for (double w : row)
      if (!std::isfinite(w)) throw InvalidInput("tendency weights must be finite");
}

// T[type][v] for v in [begin, end) from the factors x[factor][v - begin], summed factor by
// factor in Table 2's column order (the same bits whichever way the factors were stored).
void weigh(const TendencyWeights& weights, const float* const* x, std::size_t begin, std::size_t end,
           std::array<VertexRow, kRustTypeCount>& out) {
  for (std::size_t type = 0; type < kRustTypeCount; ++type) {
    float* t = out[type].data() + begin;
    std::fill(t, t + (end - begin), 0.f);
    for (std::size_t factor = 0; factor < kFactorCount; ++factor) {
      const float w = static_cast<float>(weights[type][factor]);
      if (w == 0.f) continue;
      const float* xf = x[factor];
      for (std::size_t i = 0; i < end - begin; ++i) t[i] += w * xf[i];
    }
  }
}

}  // namespace

NormalisedFactors normalise_factors(const EnvironmentFields& fields, std::size_t current_row) {
  const std::size_t n = fields.orientation.size();
  const FactorScales scales = factor_scales(fields, current_row);
  NormalisedFactors out;
  auto& f = out.factor;
  for (std::size_t k = 0; k < kFactorCount; ++k) f[k].resize(n);
  parallel_blocks(n, kGrain, [&](std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v < end; ++v) {
      float x[kFactorCount];
      normalised(fields, scales, current_row, v, x);
      for (std::size_t k = 0; k < kFactorCount; ++k) f[k][v] = x[k];
    }
  });
  return out;
}

std::array<VertexRow, kRustTypeCount> tendencies(const EnvironmentFields& fields, std::size_t current_row,
                                                 const TendencyWeights& weights) {
  check_weights(weights);
  const std::size_t n = fields.orientation.size();
  const FactorScales scales = factor_scales(fields, current_row);
  std::array<VertexRow, kRustTypeCount> out;
  for (auto& t : out) t.resize(n);
  // A block's factors a slice at a time in a buffer that stays in cache, never in rows of their
  // own: the rows were half the memory traffic of the 1M torus's tendencies.
  constexpr std::size_t kSlice = 1024;
  parallel_blocks(n, kGrain, [&](std::size_t begin, std::size_t end) {
    float buffer[kFactorCount][kSlice];
    const float* x[kFactorCount];
    for (std::size_t k = 0; k < kFactorCount; ++k) x[k] = buffer[k];
    for (std::size_t first = begin; first < end; first += kSlice) {
      const std::size_t last = std::min(end, first + kSlice);
      for (std::size_t v = first; v < last; ++v) {
        float f[kFactorCount];
        normalised(fields, scales, current_row, v, f);
        for (std::size_t k = 0; k < kFactorCount; ++k) buffer[k][v - first] = f[k];
      }
      weigh(weights, x, first, last, out);
    }
  });
  return out;
}

std::array<VertexRow, kRustTypeCount> compute_tendencies(const NormalisedFactors& factors,
                                                         const TendencyWeights& weights) {
  const std::size_t n = factors.factor[0].size();
  check_weights(weights);
  for (const auto& x : factors.factor)
    if (x.size() != n) throw InvalidInput("tendency factors differ in length");
  std::array<VertexRow, kRustTypeCount> out;
  for (auto& t : out) t.resize(n);
  parallel_blocks(n, kGrain, [&](std::size_t begin, std::size_t end) {
    const float* x[kFactorCount];
    for (std::size_t k = 0; k < kFactorCount; ++k) x[k] = factors.factor[k].data() + begin;
    weigh(weights, x, begin, end, out);
  });
  return out;
}

}  // namespace corrode
