#include "core/math/angle_from_cosine.h"

#include "core/util/cpu_features.h"

#if defined(CORRODE_AVX2_BUILDS)
#include <immintrin.h>
#endif

namespace corrode {
namespace {

#if defined(CORRODE_AVX2_BUILDS)
// One step of the polynomial, p * a + c, as two roundings.
__attribute__((target("avx2"))) inline __m256d step(__m256d p, __m256d a, double c) {
  return _mm256_add_pd(_mm256_mul_pd(p, a), _mm256_set1_pd(c));
}

// angle_from_cosine in four lanes, step for step.
__attribute__((target("avx2"))) inline __m256d angle_lanes(__m256d x) {
  const __m256d one = _mm256_set1_pd(1.0);
  const __m256d magnitude = _mm256_andnot_pd(_mm256_set1_pd(-0.0), x);
  // |x| where |x| < 1, else 1 (NaN compares false, so it reads as 1 too)
  const __m256d a = _mm256_blendv_pd(one, magnitude, _mm256_cmp_pd(magnitude, one, _CMP_LT_OQ));
  __m256d p = _mm256_set1_pd(kAcosCoefficients[0]);
  for (int c = 1; c < 8; ++c) p = step(p, a, kAcosCoefficients[c]);
  const __m256d angle = _mm256_mul_pd(_mm256_sqrt_pd(_mm256_sub_pd(one, a)), p);
  const __m256d negative = _mm256_cmp_pd(x, _mm256_setzero_pd(), _CMP_LT_OQ);
  return _mm256_blendv_pd(angle, _mm256_sub_pd(_mm256_set1_pd(std::numbers::pi), angle), negative);
}

__attribute__((target("avx2"))) int angles_avx2(const double* cosines, int count, double* angles) {
  int k = 0;
  for (; k + 4 <= count; k += 4) _mm256_storeu_pd(angles + k, angle_lanes(_mm256_loadu_pd(cosines + k)));
  return k;
}

// Vec3's dot in four lanes: (x0 x1 + y0 y1) + z0 z1.
__attribute__((target("avx2"))) inline __m256d dot(__m256d x0, __m256d y0, __m256d z0, __m256d x1, __m256d y1,
                                                   __m256d z1) {
  return _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(x0, x1), _mm256_mul_pd(y0, y1)), _mm256_mul_pd(z0, z1));
}

// cosine_between in four lanes, operation for operation. The last one to three pairs too, their
// lanes loaded and stored under a mask: a vertex of six corners has two past its four, and one
// at a time they took a quarter of the angles' time. The lanes left out read 0 and give NaN,
// unstored.
__attribute__((target("avx2"))) int angles_between_avx2(const VectorPairs& v, int count, double* angles) {
  for (int k = 0; k < count; k += 4) {
    const __m256i lanes = _mm256_cmpgt_epi64(_mm256_set1_epi64x(count - k), _mm256_setr_epi64x(0, 1, 2, 3));
    const __m256d ax = _mm256_maskload_pd(v.ax + k, lanes), ay = _mm256_maskload_pd(v.ay + k, lanes),
                  az = _mm256_maskload_pd(v.az + k, lanes);
    const __m256d bx = _mm256_maskload_pd(v.bx + k, lanes), by = _mm256_maskload_pd(v.by + k, lanes),
                  bz = _mm256_maskload_pd(v.bz + k, lanes);
    const __m256d lengths = _mm256_mul_pd(_mm256_sqrt_pd(dot(ax, ay, az, ax, ay, az)), _mm256_sqrt_pd(dot(bx, by, bz, bx, by, bz)));
    _mm256_maskstore_pd(angles + k, lanes, angle_lanes(_mm256_div_pd(dot(ax, ay, az, bx, by, bz), lengths)));
  }
  return count;
}
#endif

}  // namespace

void angles_from_cosines(const double* cosines, int count, double* angles) {
  int k = 0;
#if defined(CORRODE_AVX2_BUILDS)
  if (kHasAvx2) k = angles_avx2(cosines, count, angles);
#endif
  for (; k < count; ++k) angles[k] = angle_from_cosine(cosines[k]);
}

void angles_between(const VectorPairs& v, int count, double* angles) {
  int k = 0;
#if defined(CORRODE_AVX2_BUILDS)
  if (kHasAvx2) k = angles_between_avx2(v, count, angles);
#endif
  for (; k < count; ++k) angles[k] = angle_from_cosine(cosine_between(v.ax[k], v.ay[k], v.az[k], v.bx[k], v.by[k], v.bz[k]));
}

}  // namespace corrode
