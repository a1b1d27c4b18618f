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
__attribute__((target("avx2"))) int angles_avx2(const double* cosines, int count, double* angles) {
  const __m256d one = _mm256_set1_pd(1.0);
  const __m256d sign = _mm256_set1_pd(-0.0);
  int k = 0;
  for (; k + 4 <= count; k += 4) {
    const __m256d x = _mm256_loadu_pd(cosines + k);
    const __m256d magnitude = _mm256_andnot_pd(sign, x);
    // |x| where |x| < 1, else 1 (NaN compares false, so it reads as 1 too)
    const __m256d a = _mm256_blendv_pd(one, magnitude, _mm256_cmp_pd(magnitude, one, _CMP_LT_OQ));
    __m256d p = _mm256_set1_pd(kAcosCoefficients[0]);
    for (int c = 1; c < 8; ++c) p = step(p, a, kAcosCoefficients[c]);
    const __m256d angle = _mm256_mul_pd(_mm256_sqrt_pd(_mm256_sub_pd(one, a)), p);
    const __m256d negative = _mm256_cmp_pd(x, _mm256_setzero_pd(), _CMP_LT_OQ);
    _mm256_storeu_pd(angles + k,
                     _mm256_blendv_pd(angle, _mm256_sub_pd(_mm256_set1_pd(std::numbers::pi), angle), negative));
  }
  return k;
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

}  // namespace corrode
