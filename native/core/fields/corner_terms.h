// The per-corner terms of the one-ring operators of Meyer et al. 2003 (curvature.cpp, one_ring)
// for a batch of one vertex's corners: four corners at a time where the CPU has AVX2, with the
// same operations in the same order as one corner at a time (no FMA: the target adds none), so
// the same bits. The caller sums them in the fan's order. One corner at a time, their square
// roots and divisions were most of the curvature stage.
#pragma once

#include "core/math/vec3.h"

namespace corrode {

inline constexpr int kCornerBatch = 16;

struct CornerBatch {
  // In: the other two vertices q, r of each corner at p (in the triangle's order after p).
  alignas(32) double qx[kCornerBatch], qy[kCornerBatch], qz[kCornerBatch];
  alignas(32) double rx[kCornerBatch], ry[kCornerBatch], rz[kCornerBatch];
  // Out, with pq = q - p, pr = r - p, qr = r - q:
  alignas(32) double twice_area[kCornerBatch];  // |pq x pr|
  alignas(32) double dot_p[kCornerBatch];       // pq . pr (cos of the angle at p, times the edges)
  alignas(32) double dot_q[kCornerBatch];       // -pq . qr (at q)
  alignas(32) double dot_r[kCornerBatch];       // pr . qr (at r)
  // cot_r (p - q) + cot_q (p - r), cot = dot / twice_area: the corner's part of eq. 8's sum
  alignas(32) double lap_x[kCornerBatch], lap_y[kCornerBatch], lap_z[kCornerBatch];
  // (|pr|^2 cot_q + |pq|^2 cot_r) / 8: the corner's Voronoi area (eq. 7)
  alignas(32) double voronoi[kCornerBatch];
};

// Fills the outputs of corners [0, count) (count <= kCornerBatch), and may fill those up to the
// next multiple of four (their inputs overwritten). Corners without area give infinities or NaN
// in the terms divided by twice_area; the caller skips them.
void corner_terms(const Vec3& p, int count, CornerBatch& batch);

}  // namespace corrode
