#include "core/fields/corner_terms.h"

#include <cmath>

#include "core/util/cpu_features.h"

#if defined(CORRODE_AVX2_BUILDS)
#include <immintrin.h>
#endif

namespace corrode {
namespace {

// One corner, as one_ring computed it with Vec3 arithmetic.
void corner_scalar(const Vec3& p, int k, CornerBatch& b) {
  const Vec3 q{b.qx[k], b.qy[k], b.qz[k]}, r{b.rx[k], b.ry[k], b.rz[k]};
  const Vec3 pq = q - p, pr = r - p, qr = r - q;
  const double twice_area = length(cross(pq, pr));
  const double dot_p = dot(pq, pr), dot_q = -dot(pq, qr), dot_r = dot(pr, qr);
  const double cot_q = dot_q / twice_area, cot_r = dot_r / twice_area;
  const Vec3 lap = cot_r * (p - q) + cot_q * (p - r);
  b.twice_area[k] = twice_area;
  b.dot_p[k] = dot_p;
  b.dot_q[k] = dot_q;
  b.dot_r[k] = dot_r;
  b.lap_x[k] = lap.x;
  b.lap_y[k] = lap.y;
  b.lap_z[k] = lap.z;
  b.voronoi[k] = (length_squared(pr) * cot_q + length_squared(pq) * cot_r) / 8;
}

#if defined(CORRODE_AVX2_BUILDS)
// a.x * b.x + a.y * b.y + a.z * b.z, summed left to right as dot() does.
__attribute__((target("avx2"))) inline __m256d dot4(__m256d ax, __m256d ay, __m256d az, __m256d bx, __m256d by,
                                                    __m256d bz) {
  return _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(ax, bx), _mm256_mul_pd(ay, by)), _mm256_mul_pd(az, bz));
}

// x * y - z * w, as one component of cross().
__attribute__((target("avx2"))) inline __m256d cross4(__m256d x, __m256d y, __m256d z, __m256d w) {
  return _mm256_sub_pd(_mm256_mul_pd(x, y), _mm256_mul_pd(z, w));
}

// (p - q) * cot_r + (p - r) * cot_q, one component.
__attribute__((target("avx2"))) inline __m256d lap4(__m256d pc, __m256d qc, __m256d rc, __m256d cot_r, __m256d cot_q) {
  return _mm256_add_pd(_mm256_mul_pd(_mm256_sub_pd(pc, qc), cot_r), _mm256_mul_pd(_mm256_sub_pd(pc, rc), cot_q));
}

__attribute__((target("avx2"))) int corners_avx2(const Vec3& p, int count, CornerBatch& b) {
  const __m256d px = _mm256_set1_pd(p.x), py = _mm256_set1_pd(p.y), pz = _mm256_set1_pd(p.z);
  int k = 0;
  for (; k + 4 <= count; k += 4) {
    const __m256d qx = _mm256_load_pd(b.qx + k), qy = _mm256_load_pd(b.qy + k), qz = _mm256_load_pd(b.qz + k);
    const __m256d rx = _mm256_load_pd(b.rx + k), ry = _mm256_load_pd(b.ry + k), rz = _mm256_load_pd(b.rz + k);
    const __m256d pqx = _mm256_sub_pd(qx, px), pqy = _mm256_sub_pd(qy, py), pqz = _mm256_sub_pd(qz, pz);
    const __m256d prx = _mm256_sub_pd(rx, px), pry = _mm256_sub_pd(ry, py), prz = _mm256_sub_pd(rz, pz);
    const __m256d qrx = _mm256_sub_pd(rx, qx), qry = _mm256_sub_pd(ry, qy), qrz = _mm256_sub_pd(rz, qz);
    const __m256d cx = cross4(pqy, prz, pqz, pry), cy = cross4(pqz, prx, pqx, prz), cz = cross4(pqx, pry, pqy, prx);
    const __m256d twice_area = _mm256_sqrt_pd(dot4(cx, cy, cz, cx, cy, cz));
    const __m256d dot_p = dot4(pqx, pqy, pqz, prx, pry, prz);
    const __m256d dot_q = _mm256_xor_pd(dot4(pqx, pqy, pqz, qrx, qry, qrz), _mm256_set1_pd(-0.0));
    const __m256d dot_r = dot4(prx, pry, prz, qrx, qry, qrz);
    const __m256d cot_q = _mm256_div_pd(dot_q, twice_area), cot_r = _mm256_div_pd(dot_r, twice_area);
    _mm256_store_pd(b.twice_area + k, twice_area);
    _mm256_store_pd(b.dot_p + k, dot_p);
    _mm256_store_pd(b.dot_q + k, dot_q);
    _mm256_store_pd(b.dot_r + k, dot_r);
    _mm256_store_pd(b.lap_x + k, lap4(px, qx, rx, cot_r, cot_q));
    _mm256_store_pd(b.lap_y + k, lap4(py, qy, ry, cot_r, cot_q));
    _mm256_store_pd(b.lap_z + k, lap4(pz, qz, rz, cot_r, cot_q));
    const __m256d pr2 = dot4(prx, pry, prz, prx, pry, prz), pq2 = dot4(pqx, pqy, pqz, pqx, pqy, pqz);
    // / 8 as * 1/8: both are the exact quotient rounded once
    _mm256_store_pd(b.voronoi + k,
                    _mm256_mul_pd(_mm256_add_pd(_mm256_mul_pd(pr2, cot_q), _mm256_mul_pd(pq2, cot_r)), _mm256_set1_pd(0.125)));
  }
  return k;
}
#endif

}  // namespace

void corner_terms(const Vec3& p, int count, CornerBatch& batch) {
  int k = 0;
#if defined(CORRODE_AVX2_BUILDS)
  if (kHasAvx2) {
    // The last four lanes filled out with corners of no area (their terms are never read): a
    // vertex has mostly six corners, and the two past the first four cost half as much again
    // one at a time.
    const int lanes = (count + 3) / 4 * 4;
    for (int pad = count; pad < lanes; ++pad) {
      batch.qx[pad] = batch.rx[pad] = p.x;
      batch.qy[pad] = batch.ry[pad] = p.y;
      batch.qz[pad] = batch.rz[pad] = p.z;
    }
    k = corners_avx2(p, lanes, batch);
  }
#endif
  for (; k < count; ++k) corner_scalar(p, k, batch);
}

}  // namespace corrode
