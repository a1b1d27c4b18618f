#include "core/seawater/tendency.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_invoke.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "core/math/magnitude_quantile.h"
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

// The q-quantile of |values| (q in [0, 1]): the k-th smallest magnitude, k = q (n - 1) rounded down.
double abs_quantile(std::span<const float> values, double q) {
  if (values.empty()) return 0.0;
  return kth_smallest_magnitude(values, static_cast<std::size_t>(q * static_cast<double>(values.size() - 1)));
}

// Vertices per parallel task: every vertex is computed alone, so the split changes no bit.
constexpr std::size_t kGrain = 16384;

// Signed field -> [0, 1] with 0 at 0.5, scaled by `scale` (the 95th percentile of |x|) and
// clamped, so a few extreme vertices (a sharp corner, a sliver) cannot flatten the rest.
float signed_robust(float value, double scale) {
  return scale > 0 ? static_cast<float>(0.5 + 0.5 * std::clamp(value / scale, -1.0, 1.0)) : 0.5f;
}

// signed_robust(values[i], scale) for scale > 0, two at a time where there is SSE2 (the compiler
// does not vectorise the clamp's comparisons itself): max(-1, q) and min(1, q) in that operand
// order are std::clamp's own comparisons, NaN included, so the same bits.
void signed_to_unit(const float* values, double scale, std::size_t count, float* to) {
  std::size_t i = 0;
#if defined(__SSE2__)
  const __m128d s = _mm_set1_pd(scale), low = _mm_set1_pd(-1.0), high = _mm_set1_pd(1.0), half = _mm_set1_pd(0.5);
  for (; i + 2 <= count; i += 2) {
    const __m128d x = _mm_cvtps_pd(_mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(values + i))));
    const __m128d q = _mm_min_pd(high, _mm_max_pd(low, _mm_div_pd(x, s)));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(to + i),
                     _mm_castps_si128(_mm_cvtpd_ps(_mm_add_pd(half, _mm_mul_pd(half, q)))));
  }
#endif
  for (; i < count; ++i) to[i] = signed_robust(values[i], scale);
}

// The largest f(x) of a non-empty row: |x| when `magnitudes`, else x. Four running maxima at a
// time where there is SSE2 (the compiler keeps one, each waiting on the last). max(x, m) in that
// operand order is std::max(m, x)'s comparison, and the maximum of a set is the same in any order.
float largest(std::span<const float> values, bool magnitudes) {
  const auto f = [magnitudes](float x) { return magnitudes ? std::fabs(x) : x; };
  float best = f(values[0]);
  std::size_t i = 0;
#if defined(__SSE2__)
  if (values.size() >= 4) {
    const __m128 sign = _mm_set1_ps(-0.f);
    const auto load = [&](std::size_t at) {
      const __m128 x = _mm_loadu_ps(values.data() + at);
      return magnitudes ? _mm_andnot_ps(sign, x) : x;
    };
    __m128 m = load(0);
    for (i = 4; i + 4 <= values.size(); i += 4) m = _mm_max_ps(load(i), m);
    float lanes[4];
    _mm_storeu_ps(lanes, m);
    for (float lane : lanes) best = std::max(best, lane);
  }
#endif
  for (; i < values.size(); ++i) best = std::max(best, f(values[i]));
  return best;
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
  // The two selections side by side (each counts in parallel on long rows).
  tbb::parallel_invoke([&] { scales.max_curvature = abs_quantile(fields.curvature_max, 0.95); },
                       [&] { scales.gaussian = abs_quantile(fields.curvature_gaussian, 0.95); });
  // The maxima in one pass over the rows, block by block (exact in any order).
  if (n) {
    const auto [accessibility, current] = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, n, 16384), std::pair{fields.accessibility[0], 0.f},
        [&](const tbb::blocked_range<std::size_t>& r, std::pair<float, float> best) {
          const auto block = [&r](const VertexRow& row) { return std::span<const float>(row.data() + r.begin(), r.size()); };
          best.first = std::max(best.first, largest(block(fields.accessibility), false));
          for (const auto& row : fields.current) best.second = std::max(best.second, largest(block(row), true));
          return best;
        },
        [](std::pair<float, float> a, std::pair<float, float> b) {
          return std::pair{std::max(a.first, b.first), std::max(a.second, b.second)};
        });
    scales.top_accessibility = accessibility;
    scales.strongest_current = current;
  }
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

// Vertices a slice of the fused tendencies normalises at a time (kSlice floats a factor).
constexpr std::size_t kSlice = 1024;

// normalised() for count vertices from `first`, factor by factor: loops that vectorise, where
// vertex by vertex they did not (the same operations, so the same bits).
// current is the row in force, nullptr when there are no currents.
void normalised_slice(const EnvironmentFields& fields, const FactorScales& scales, const float* current,
                      std::size_t first, std::size_t count, float (*f)[kSlice]) {
  const auto signed_column = [count](const float* values, double scale, float* to) {
    if (!(scale > 0)) return std::fill(to, to + count, 0.5f);
    signed_to_unit(values, scale, count, to);
  };
  signed_column(fields.curvature_max.data() + first, scales.max_curvature, f[0]);
  signed_column(fields.curvature_gaussian.data() + first, scales.gaussian, f[1]);
  const float* accessibility = fields.accessibility.data() + first;
  if (scales.top_accessibility > 0)
    for (std::size_t i = 0; i < count; ++i) f[2][i] = accessibility[i] / scales.top_accessibility;
  else
    std::fill(f[2], f[2] + count, 0.f);
  const float* orientation = fields.orientation.data() + first;
  for (std::size_t i = 0; i < count; ++i) f[3][i] = 0.5f * (1.0f - orientation[i]);
  if (scales.strongest_current > 0)
    for (std::size_t i = 0; i < count; ++i) f[4][i] = 0.5f + 0.5f * current[first + i] / scales.strongest_current;
  else
    std::fill(f[4], f[4] + count, 0.5f);
  std::copy_n(fields.salt.data() + first, count, f[5]);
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

void tendencies(const EnvironmentFields& fields, std::size_t current_row, const TendencyWeights& weights,
                std::array<VertexRow, kRustTypeCount>& out) {
  check_weights(weights);
  const std::size_t n = fields.orientation.size();
  const FactorScales scales = factor_scales(fields, current_row);
  for (auto& t : out) t.resize(n);
  const float* current = fields.current.empty() ? nullptr : fields.current[current_row].data();
  // A block's factors a slice at a time in a buffer that stays in cache, never in rows of their
  // own: the rows were half the memory traffic of the 1M torus's tendencies.
  parallel_blocks(n, kGrain, [&](std::size_t begin, std::size_t end) {
    float buffer[kFactorCount][kSlice];
    const float* x[kFactorCount];
    for (std::size_t k = 0; k < kFactorCount; ++k) x[k] = buffer[k];
    for (std::size_t first = begin; first < end; first += kSlice) {
      const std::size_t count = std::min(end, first + kSlice) - first;
      normalised_slice(fields, scales, current, first, count, buffer);
      weigh(weights, x, first, first + count, out);
    }
  });
}

std::array<VertexRow, kRustTypeCount> tendencies(const EnvironmentFields& fields, std::size_t current_row,
                                                 const TendencyWeights& weights) {
  std::array<VertexRow, kRustTypeCount> out;
  tendencies(fields, current_row, weights, out);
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
