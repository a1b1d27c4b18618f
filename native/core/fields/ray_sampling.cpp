#include "core/fields/ray_sampling.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>

#include "core/util/cpu_features.h"
#include "core/util/random.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(CORRODE_AVX2_BUILDS)
#include <immintrin.h>
#endif

namespace corrode {

namespace {

// The k-th number (k >= 1) that Random(seed, stream, index) would return, reached directly
// from its starting state so that sample i needs no walk through samples 0..i-1.
constexpr std::uint64_t nth_bits(std::uint64_t start, std::uint64_t k) {
  return mix64(start + k * 0x9e3779b97f4a7c15ull);
}

// Largest integer r with r * r <= n, without trusting floating-point sqrt at squares.
int floor_sqrt(int n) {
  int r = static_cast<int>(std::sqrt(static_cast<double>(n)));
  while (r > 0 && r * r > n) --r;
  while ((r + 1) * (r + 1) <= n) ++r;
  return r;
}

// sin and cos of 2 pi t for 0 <= t < 2^31, to about 2e-9: a reduction to the nearest quarter
// turn and Taylor polynomials on [-pi/4, pi/4]. Several times cheaper than the library calls in
// the samplers' inner loop, and made of + and * only, so every platform gets the same
// directions. (The samplers' turns stay far below 2^31: under 1 + 0.382 * INT_MAX.)
constexpr double kTwoPi = 2.0 * 3.14159265358979323846;
constexpr double kSin3 = -1.0 / 6, kSin5 = 1.0 / 120, kSin7 = -1.0 / 5040, kSin9 = 1.0 / 362880;
constexpr double kCos2 = -0.5, kCos4 = 1.0 / 24, kCos6 = -1.0 / 720, kCos8 = 1.0 / 40320,
                 kCos10 = -1.0 / 3628800;

void sin_cos_turns(double t, double& s, double& c) {
  const double f = t - static_cast<double>(static_cast<std::int32_t>(t));  // fraction of a turn
  const int quarter = static_cast<int>(4.0 * f + 0.5);                    // nearest, 0..4
  const double x = kTwoPi * (f - 0.25 * quarter);
  const double x2 = x * x;
  const double sx = x * (1 + x2 * (kSin3 + x2 * (kSin5 + x2 * (kSin7 + x2 * kSin9))));
  const double cx = 1 + x2 * (kCos2 + x2 * (kCos4 + x2 * (kCos6 + x2 * (kCos8 + x2 * kCos10))));
  // Rotate by the quarter turns without branching: the quarter is random from sample to sample
  // and a jump on it would be mispredicted most of the time. Signs: sine + + - -, cosine + - - +.
  const int q = quarter & 3;
  const double odd = q & 1;  // odd quarters swap sine and cosine
  const double sin_sign = 1 - 2 * (q >> 1), cos_sign = 1 - 2 * ((q ^ (q >> 1)) & 1);
  s = sin_sign * (sx + odd * (cx - sx));
  c = cos_sign * (cx + odd * (sx - cx));
}

Vec3 from_frame(const Vec3& t, const Vec3& b, const Vec3& n, double cos_theta, double turns) {
  const double sin_theta = std::sqrt(std::max(0.0, 1.0 - cos_theta * cos_theta));
  double s, c;
  sin_cos_turns(turns, s, c);
  return t * (sin_theta * c) + b * (sin_theta * s) + n * cos_theta;
}

#if defined(CORRODE_AVX2_BUILDS)
// from_frame four at a time where the CPU has AVX2, as the SSE2 loop below does two at a time:
// the same operations in the same order (no FMA: the target adds none), so the same bits. The
// directions were a fifth of a shared-ray current's time on a 1M-triangle torus.
__attribute__((target("avx2"))) inline __m256d horner_avx2(__m256d x2, __m256d acc, double coefficient) {
  return _mm256_add_pd(_mm256_set1_pd(coefficient), _mm256_mul_pd(x2, acc));
}

__attribute__((target("avx2"))) inline __m256d axis_avx2(double tc, double bc, double nc, __m256d along_t,
                                                         __m256d along_b, __m256d ct) {
  return _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(tc), along_t), _mm256_mul_pd(_mm256_set1_pd(bc), along_b)),
                       _mm256_mul_pd(_mm256_set1_pd(nc), ct));
}

__attribute__((target("avx2"))) int from_frame_avx2(const Vec3& t, const Vec3& b, const Vec3& n,
                                                    const double* cos_theta, const double* turns,
                                                    int count, Vec3* out) {
  int k = 0;
  for (; k + 4 <= count; k += 4) {
    const __m256d ct = _mm256_loadu_pd(cos_theta + k), tr = _mm256_loadu_pd(turns + k);
    const __m256d st = _mm256_sqrt_pd(
        _mm256_max_pd(_mm256_sub_pd(_mm256_set1_pd(1.0), _mm256_mul_pd(ct, ct)), _mm256_setzero_pd()));
    const __m256d f = _mm256_sub_pd(tr, _mm256_cvtepi32_pd(_mm256_cvttpd_epi32(tr)));
    const __m128i quarter =
        _mm256_cvttpd_epi32(_mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(4.0), f), _mm256_set1_pd(0.5)));
    const __m256d x = _mm256_mul_pd(_mm256_set1_pd(kTwoPi),
                                    _mm256_sub_pd(f, _mm256_mul_pd(_mm256_set1_pd(0.25), _mm256_cvtepi32_pd(quarter))));
    const __m256d x2 = _mm256_mul_pd(x, x);
    const __m256d sx = _mm256_mul_pd(
        x, horner_avx2(x2, horner_avx2(x2, horner_avx2(x2, horner_avx2(x2, _mm256_set1_pd(kSin9), kSin7), kSin5), kSin3), 1.0));
    const __m256d cx = horner_avx2(
        x2, horner_avx2(x2, horner_avx2(x2, horner_avx2(x2, horner_avx2(x2, _mm256_set1_pd(kCos10), kCos8), kCos6), kCos4), kCos2),
        1.0);
    const __m128i q = _mm_and_si128(quarter, _mm_set1_epi32(3));
    const __m256d odd = _mm256_cvtepi32_pd(_mm_and_si128(q, _mm_set1_epi32(1)));
    const __m128i one = _mm_set1_epi32(1);
    const __m256d sin_sign = _mm256_cvtepi32_pd(_mm_sub_epi32(one, _mm_slli_epi32(_mm_srli_epi32(q, 1), 1)));
    const __m256d cos_sign = _mm256_cvtepi32_pd(
        _mm_sub_epi32(one, _mm_slli_epi32(_mm_and_si128(_mm_xor_si128(q, _mm_srli_epi32(q, 1)), one), 1)));
    const __m256d s = _mm256_mul_pd(sin_sign, _mm256_add_pd(sx, _mm256_mul_pd(odd, _mm256_sub_pd(cx, sx))));
    const __m256d c = _mm256_mul_pd(cos_sign, _mm256_add_pd(cx, _mm256_mul_pd(odd, _mm256_sub_pd(sx, cx))));
    const __m256d along_t = _mm256_mul_pd(st, c), along_b = _mm256_mul_pd(st, s);
    alignas(32) double x_out[4], y_out[4], z_out[4];
    _mm256_store_pd(x_out, axis_avx2(t.x, b.x, n.x, along_t, along_b, ct));
    _mm256_store_pd(y_out, axis_avx2(t.y, b.y, n.y, along_t, along_b, ct));
    _mm256_store_pd(z_out, axis_avx2(t.z, b.z, n.z, along_t, along_b, ct));
    for (int j = 0; j < 4; ++j) out[k + j] = {x_out[j], y_out[j], z_out[j]};
  }
  return k;
}

#endif

// from_frame for count samples, four at a time with AVX2 or two at a time with SSE2: the same
// operations in the same order as the scalar form, so the same bits (checked by ray_sampling_test).
void from_frame(const Vec3& t, const Vec3& b, const Vec3& n, const double* cos_theta,
                const double* turns, int count, Vec3* out) {
  int k = 0;
#if defined(CORRODE_AVX2_BUILDS)
  if (kHasAvx2) k = from_frame_avx2(t, b, n, cos_theta, turns, count, out);
#endif
#if defined(__SSE2__)
  const auto splat = [](double v) { return _mm_set1_pd(v); };
  for (; k + 2 <= count; k += 2) {
    const __m128d ct = _mm_loadu_pd(cos_theta + k), tr = _mm_loadu_pd(turns + k);
    // max(v, 0) gives 0 for v = +-0 and for v < 0, as std::max(0.0, v) does here (v is never -0).
    const __m128d st = _mm_sqrt_pd(_mm_max_pd(_mm_sub_pd(splat(1.0), _mm_mul_pd(ct, ct)), _mm_setzero_pd()));
    const __m128d f = _mm_sub_pd(tr, _mm_cvtepi32_pd(_mm_cvttpd_epi32(tr)));
    const __m128i quarter = _mm_cvttpd_epi32(_mm_add_pd(_mm_mul_pd(splat(4.0), f), splat(0.5)));
    const __m128d x = _mm_mul_pd(splat(kTwoPi), _mm_sub_pd(f, _mm_mul_pd(splat(0.25), _mm_cvtepi32_pd(quarter))));
    const __m128d x2 = _mm_mul_pd(x, x);
    const auto horner = [&](__m128d acc, double coefficient) {
      return _mm_add_pd(splat(coefficient), _mm_mul_pd(x2, acc));
    };
    const __m128d sx = _mm_mul_pd(x, horner(horner(horner(horner(splat(kSin9), kSin7), kSin5), kSin3), 1.0));
    const __m128d cx = horner(horner(horner(horner(horner(splat(kCos10), kCos8), kCos6), kCos4), kCos2), 1.0);
    const __m128i q = _mm_and_si128(quarter, _mm_set1_epi32(3));
    const __m128d odd = _mm_cvtepi32_pd(_mm_and_si128(q, _mm_set1_epi32(1)));
    const __m128i one = _mm_set1_epi32(1);
    const __m128d sin_sign = _mm_cvtepi32_pd(_mm_sub_epi32(one, _mm_slli_epi32(_mm_srli_epi32(q, 1), 1)));
    const __m128d cos_sign = _mm_cvtepi32_pd(_mm_sub_epi32(
        one, _mm_slli_epi32(_mm_and_si128(_mm_xor_si128(q, _mm_srli_epi32(q, 1)), one), 1)));
    const __m128d s = _mm_mul_pd(sin_sign, _mm_add_pd(sx, _mm_mul_pd(odd, _mm_sub_pd(cx, sx))));
    const __m128d c = _mm_mul_pd(cos_sign, _mm_add_pd(cx, _mm_mul_pd(odd, _mm_sub_pd(sx, cx))));
    const __m128d along_t = _mm_mul_pd(st, c), along_b = _mm_mul_pd(st, s);
    alignas(16) double x_out[2], y_out[2], z_out[2];
    const auto axis = [&](double tc, double bc, double nc) {
      return _mm_add_pd(_mm_add_pd(_mm_mul_pd(splat(tc), along_t), _mm_mul_pd(splat(bc), along_b)),
                        _mm_mul_pd(splat(nc), ct));
    };
    _mm_store_pd(x_out, axis(t.x, b.x, n.x));
    _mm_store_pd(y_out, axis(t.y, b.y, n.y));
    _mm_store_pd(z_out, axis(t.z, b.z, n.z));
    out[k] = {x_out[0], y_out[0], z_out[0]};
    out[k + 1] = {x_out[1], y_out[1], z_out[1]};
  }
#endif
  for (; k < count; ++k) out[k] = from_frame(t, b, n, cos_theta[k], turns[k]);
}

}  // namespace

double ray_epsilon(const SurfaceMesh& mesh) {
  const Vec3 lo = mesh.bounds_min(), hi = mesh.bounds_max();
  double magnitude = 0;
  for (int k = 0; k < 3; ++k) magnitude = std::max({magnitude, std::abs(lo[k]), std::abs(hi[k])});
  // Embree intersects in float: its error at the origin is a few ulps of the coordinates.
  const double eps = std::max(1e-4 * mesh.mean_edge_length(), 8.0 * FLT_EPSILON * magnitude);
  return eps > 0 ? eps : 1e-6;
}

HemisphereSampler::HemisphereSampler(const Vec3& n, int count, std::uint64_t seed,
                                     std::size_t vertex)
    : n_(n), count_(count), start_(hash_combine(seed, kAccessibilityStream, vertex)) {
  orthonormal_basis(n_, t_, b_);
  rotation_ = to_unit_double(nth_bits(start_, 1));
}

void HemisphereSampler::polar(int i, double& cos_theta, double& turns) const {
  // Golden-angle azimuths spread consecutive strata around the normal (spherical Fibonacci).
  constexpr double golden_turns = 0.38196601125010515;  // (3 - sqrt 5) / 2
  const double jitter = to_unit_double(nth_bits(start_, 2 + static_cast<std::uint64_t>(i)));
  cos_theta = 1.0 - (i + jitter) / count_;
  turns = rotation_ + golden_turns * i;
}

Vec3 HemisphereSampler::direction(int i, double& cos_theta) const {
  double turns;
  polar(i, cos_theta, turns);
  return from_frame(t_, b_, n_, cos_theta, turns);
}

void HemisphereSampler::directions(int first, int n, Vec3* out, double* cos_theta, int stride) const {
  double turns[kSampleBatch];
  for (int k = 0; k < n; ++k) polar(first + k * stride, cos_theta[k], turns[k]);
  from_frame(t_, b_, n_, cos_theta, turns, n, out);
}

ConeSampler::ConeSampler(const Vec3& axis, double cos_theta_max, int count, std::uint64_t seed)
    : axis_(axis), cos_max_(cos_theta_max), key_(stream_key(seed, kCurrentStream)), count_(count) {
  orthonormal_basis(axis_, t_, b_);
  // The first `extra` rows hold one cell more than the others.
  const int rows = floor_sqrt(count), base = count / rows, extra = count % rows;
  long_cells_ = extra * (base + 1);
  long_row_ = base + 1;
  short_row_ = base;
  extra_rows_ = extra;
  inv_rows_ = 1.0 / rows;
  inv_long_row_ = 1.0 / long_row_;
  inv_short_row_ = 1.0 / short_row_;
}

ConeSampler::Vertex ConeSampler::at(std::size_t vertex) const {
  return Vertex(*this, stream_hash(key_, vertex));
}

[[gnu::always_inline]] inline void ConeSampler::polar(std::uint64_t state, int i, double& cos_theta, double& turns,
                        double& weight) const {
  // Both jitters from one 64-bit draw: 32 bits each is ample inside a grid cell.
  const std::uint64_t bits = nth_bits(state, 1 + static_cast<std::uint64_t>(i));
  constexpr double k2pow32 = 1.0 / 4294967296.0;
  polar_at(i, static_cast<double>(bits >> 32) * k2pow32,
           static_cast<double>(bits & 0xffffffffull) * k2pow32, cos_theta, turns, weight);
}

[[gnu::always_inline]] inline void ConeSampler::polar_at(int i, double u, double v, double& cos_theta, double& turns,
                           double& weight) const {
  const bool long_row = i < long_cells_;
  const int cols = long_row ? long_row_ : short_row_;
  const int j = long_row ? i : i - long_cells_;
  const double inv_cols = long_row ? inv_long_row_ : inv_short_row_;
  // j / cols and j % cols without integer division (exact: j + 0.5 is never near a multiple).
  const int row_in = static_cast<int>((j + 0.5) * inv_cols);
  const int row = (long_row ? 0 : extra_rows_) + row_in, col = j - row_in * cols;
  weight = inv_rows_ * inv_cols;
  const double u1 = (row + u) * inv_rows_;
  turns = (col + v) * inv_cols;
  // Uniform in solid angle over the disk, cos(theta) = (1 - u1) + u1 cos(theta_max) (seed 000
  // sect. 4.1), written so that a disk of zero spread gives exactly the axis.
  cos_theta = 1.0 - u1 * (1.0 - cos_max_);
}

Vec3 ConeSampler::centre(int i, double& weight) const {
  double cos_theta, turns;
  polar_at(i, 0.5, 0.5, cos_theta, turns, weight);
  return from_frame(t_, b_, axis_, cos_theta, turns);
}

Vec3 ConeSampler::direction(std::uint64_t state, int i, double& weight) const {
  double cos_theta, turns;
  polar(state, i, cos_theta, turns, weight);
  return from_frame(t_, b_, axis_, cos_theta, turns);
}

void ConeSampler::directions(std::uint64_t state, int first, int n, Vec3* out, double* weight,
                             int stride) const {
  double cos_theta[kSampleBatch], turns[kSampleBatch];
  for (int k = 0; k < n; ++k) polar(state, first + k * stride, cos_theta[k], turns[k], weight[k]);
  from_frame(t_, b_, axis_, cos_theta, turns, n, out);
}

void ConeSampler::directions(const Draw* draws, int n, Vec3* out, double* weight) const {
  constexpr int kChunk = 64;
  double cos_theta[kChunk], turns[kChunk];
  for (int first = 0; first < n; first += kChunk) {
    const int m = std::min(kChunk, n - first);
    for (int k = 0; k < m; ++k)
      polar(draws[first + k].state, draws[first + k].sample, cos_theta[k], turns[k], weight[first + k]);
    from_frame(t_, b_, axis_, cos_theta, turns, m, out + first);
  }
}

}  // namespace corrode
