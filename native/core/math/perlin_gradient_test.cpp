#include "core/math/perlin_gradient.h"

#include <gtest/gtest.h>

namespace corrode {
namespace {

// Perlin's reference grad() (Improved Noise, 2002), with its selects.
template <class T>
T reference_grad(unsigned hash, T x, T y, T z) {
  const unsigned h = hash & 15u;
  const T u = h < 8 ? x : y;
  const T v = h < 4 ? y : (h == 12 || h == 14 ? x : z);
  return ((h & 1u) == 0 ? u : -u) + ((h & 2u) == 0 ? v : -v);
}

TEST(PerlinGradient, TheTablesGiveTheReferenceGradBitForBitInFloatAndDouble) {
  const double points[][3] = {{0.3, -0.7, 0.11}, {-1e-9, 2.5, -0.999}, {0.5, 0.5, 0.5}, {-0.0, 1.0, -1.0}};
  for (unsigned hash = 0; hash < 64; ++hash) {
    for (const auto& p : points) {
      EXPECT_EQ(perlin_gradient_dot(hash, p[0], p[1], p[2]), reference_grad(hash, p[0], p[1], p[2])) << hash;
      const float x = static_cast<float>(p[0]), y = static_cast<float>(p[1]), z = static_cast<float>(p[2]);
      EXPECT_EQ(perlin_gradient_dot(hash, x, y, z), reference_grad(hash, x, y, z)) << hash;
    }
  }
}

}  // namespace
}  // namespace corrode
