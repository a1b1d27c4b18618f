// The angle whose cosine is x, to within 2.2e-8 rad: Abramowitz & Stegun 4.4.46, acos(x) =
// sqrt(1 - x) (a0 + a1 x + ... + a7 x^7) for x in [0, 1] and pi - acos(-x) below. For weights
// (the angle-weighted vertex normal) it is as good as std::acos and takes a third of its time.
#pragma once

#include <cmath>
#include <numbers>

namespace corrode {

// a7 .. a0, in the order Horner's scheme takes them (angles_from_cosines takes them too).
inline constexpr double kAcosCoefficients[8] = {-0.0012624911, 0.0066700901, -0.0170881256, 0.0308918810,
                                                -0.0501743046, 0.0889789874, -0.2145988016, 1.5707963050};

inline double angle_from_cosine(double x) {
  const double a = std::abs(x) < 1 ? std::abs(x) : 1.0;  // NaN reads as 1, too
  double p = kAcosCoefficients[0];
  for (int k = 1; k < 8; ++k) p = p * a + kAcosCoefficients[k];
  const double angle = std::sqrt(1 - a) * p;
  return x < 0 ? std::numbers::pi - angle : angle;
}

// angle_from_cosine of count values, four at a time where the CPU has AVX2: the same operations
// in the same order (no FMA: the target adds none), so the same bits. The form for cosines
// already at hand (a mesh's normals take angles_between); its test feeds the polynomial's lanes
// the edge inputs (NaN, +-1 and beyond) that angles_between shares.
void angles_from_cosines(const double* cosines, int count, double* angles);

// count pairs of vectors (a, b), coordinate by coordinate.
struct VectorPairs {
  const double *ax, *ay, *az, *bx, *by, *bz;
};

// The cosine of a pair as a mesh's corner takes it, in Vec3's order of operations.
inline double cosine_between(double ax, double ay, double az, double bx, double by, double bz) {
  return (ax * bx + ay * by + az * bz) / (std::sqrt(ax * ax + ay * ay + az * az) * std::sqrt(bx * bx + by * by + bz * bz));
}

// angle_from_cosine(cosine_between(a, b)) of each pair, four at a time where the CPU has AVX2
// (the same bits, as above). In a mesh's normals it took the cosines' square roots and division
// off the corner-by-corner loop: ingest of the 1M torus some 2 % faster.
void angles_between(const VectorPairs& pairs, int count, double* angles);

}  // namespace corrode
