// The gradients of Perlin's improved noise (Perlin 2002, sect. 4): the 12 cube-edge directions,
// picked by the low four bits of a lattice corner's hash (four of them twice, so the choice is a
// bit mask). Entry h is (u, v) of the reference grad() written out: u = h < 8 ? x : y,
// v = h < 4 ? y : (h == 12 || h == 14 ? x : z), bit 0 negates u, bit 1 v.
//
// A table instead of those selects keeps the hot loops of the noises free of branches the hash
// makes unpredictable; the dot product is exact all the same (two terms are +-1 times a
// coordinate, the third is zero), so it equals grad() bit for bit.
#pragma once

namespace corrode {

struct PerlinGradient {
  float x, y, z;
};

inline constexpr PerlinGradient kPerlinGradients[16] = {
    {1, 1, 0},  {-1, 1, 0},  {1, -1, 0},  {-1, -1, 0},  // u = x, v = y
    {1, 0, 1},  {-1, 0, 1},  {1, 0, -1},  {-1, 0, -1},  // u = x, v = z
    {0, 1, 1},  {0, -1, 1},  {0, 1, -1},  {0, -1, -1},  // u = y, v = z
    {1, 1, 0},  {0, -1, 1},  {-1, 1, 0},  {0, -1, -1},  // 12, 14: u = y, v = x; 13, 15: u = y, v = z
};

// The same table in T, so the hot loops convert nothing (three conversions per corner were a
// fifth of the salt field's time).
template <class T>
struct PerlinGradientsIn {
  struct Entry {
    T x, y, z;
  };
  static constexpr Entry make(int h) {
    return {static_cast<T>(kPerlinGradients[h].x), static_cast<T>(kPerlinGradients[h].y),
            static_cast<T>(kPerlinGradients[h].z)};
  }
  static constexpr Entry table[16] = {make(0), make(1), make(2),  make(3),  make(4),  make(5),  make(6),  make(7),
                                      make(8), make(9), make(10), make(11), make(12), make(13), make(14), make(15)};
};

// Dot of (x, y, z) with the gradient of a corner whose hash is `hash`, in T (float or double).
template <class T>
T perlin_gradient_dot(unsigned hash, T x, T y, T z) {
  const auto& d = PerlinGradientsIn<T>::table[hash & 15u];
  return d.x * x + d.y * y + d.z * z;
}

}  // namespace corrode
