#include "core/fields/salt_noise.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>
#include <utility>

#include "core/fields/progress_chunks.h"
#include "core/math/perlin_gradient.h"
#include "core/util/cpu_features.h"
#include "core/util/errors.h"
#include "core/util/parallel.h"
#include "core/util/random.h"

namespace corrode {
namespace {

// Random streams of this file: the seeded permutation and the (seed-independent) octave offsets.
constexpr std::uint64_t kPermutationStream = 0x73616c7470ull;  // "saltp"
constexpr std::uint64_t kOffsetStream = 0x73616c746full;       // "salto"

// fractal() with the default octaves has standard deviation 0.16 over space (measured over 10^6
// random points, three seeds). Salt maps f / (2.5 sd) onto [-1, 1]: about 0.4% of values clip at
// either end and the 5th / 95th percentiles land near 0.17 / 0.83.
constexpr double kSaltSpread = 0.40;

// Quintic fade 6t^5 - 15t^4 + 10t^3 (Perlin 2002, sect. 3): C2, so no creases at cell faces.
[[gnu::always_inline]] inline double fade(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }
[[gnu::always_inline]] inline double lerp(double t, double a, double b) { return a + t * (b - a); }

// Integer lattice cell and fraction of a coordinate; the cell wraps at 256, the period of the table.
[[gnu::always_inline]] inline int lattice(double x, double& fraction) {
  // Beyond 4e15 cells (a scale absurdly small for the mesh) the noise stays at the clamp, and the
  // fraction is taken from the clamped value so it stays in [0, 1).
  const double clamped = std::clamp(x, -4.0e15, 4.0e15);
  const double cell = std::floor(clamped);
  fraction = clamped - cell;
  return static_cast<int>(static_cast<std::int64_t>(cell) & 255);
}

}  // namespace

SolidNoise::SolidNoise(std::uint64_t seed, int octaves, double lacunarity, double gain)
    : perm_(512), octaves_(octaves), lacunarity_(lacunarity), gain_(gain) {
  if (octaves < 1 || octaves > 16 || !(lacunarity > 1) || !std::isfinite(lacunarity) ||
      !(gain > 0) || !(gain < 1))
    throw InvalidInput("solid noise needs 1..16 octaves, lacunarity > 1 and gain in (0, 1)");
  // Fisher-Yates shuffle of 0..255 from the seed, repeated so lookups need no wrap.
  std::iota(perm_.begin(), perm_.begin() + 256, 0);
  Random random(seed, kPermutationStream);
  for (std::uint64_t i = 255; i > 0; --i) std::swap(perm_[i], perm_[random.below(i + 1)]);
  std::copy(perm_.begin(), perm_.begin() + 256, perm_.begin() + 256);
  // One of 12 cube-edge directions per entry, chosen by the low four bits of its hash
  // (core/math/perlin_gradient.h).
  for (int h : perm_) {
    const auto& d = PerlinGradientsIn<double>::table[static_cast<unsigned>(h) & 15u];
    gradient_of_.push_back({d.x, d.y, d.z});
  }
  // Each octave is shifted by a fixed pseudo-random offset (see fractal()), drawn once here.
  for (int o = 0; o < octaves_; ++o) {
    Random draw(0, kOffsetStream, static_cast<std::uint64_t>(o));
    offsets_.push_back({draw.uniform() * 256, draw.uniform() * 256, draw.uniform() * 256});
  }
}

[[gnu::always_inline]] inline double SolidNoise::gradient_body(const Vec3& p) const {
  double x, y, z;
  const int X = lattice(p.x, x), Y = lattice(p.y, y), Z = lattice(p.z, z);
  const double u = fade(x), v = fade(y), w = fade(z);
  const int* P = perm_.data();
  const int A = P[X] + Y, AA = P[A] + Z, AB = P[A + 1] + Z;
  const int B = P[X + 1] + Y, BA = P[B] + Z, BB = P[B + 1] + Z;
  // Dot of the offset from a corner with the gradient of the corner's hash P[i].
  const auto grad = [G = gradient_of_.data()](int i, double gx, double gy, double gz) {
    return G[i].x * gx + G[i].y * gy + G[i].z * gz;
  };
  const double value =
      lerp(w,
           lerp(v, lerp(u, grad(AA, x, y, z), grad(BA, x - 1, y, z)),
                lerp(u, grad(AB, x, y - 1, z), grad(BB, x - 1, y - 1, z))),
           lerp(v, lerp(u, grad(AA + 1, x, y, z - 1), grad(BA + 1, x - 1, y, z - 1)),
                lerp(u, grad(AB + 1, x, y - 1, z - 1), grad(BB + 1, x - 1, y - 1, z - 1))));
  return std::clamp(value, -1.0, 1.0);
}

[[gnu::always_inline]] inline double SolidNoise::fractal_body(const Vec3& p) const {
  // fBm: octave o at frequency lacunarity^o and amplitude gain^o, normalised by the amplitude
  // sum. Each octave is shifted by a fixed pseudo-random offset so the lattice zeros of the
  // octaves (gradient noise is 0 at integer points) do not line up at the origin.
  double sum = 0, amplitude = 1, frequency = 1, total = 0;
  for (int o = 0; o < octaves_; ++o) {
    sum += amplitude * gradient_body(p * frequency + offsets_[static_cast<std::size_t>(o)]);
    total += amplitude;
    amplitude *= gain_;
    frequency *= lacunarity_;
  }
  return sum / total;
}

#if defined(CORRODE_AVX2_BUILDS)
__attribute__((target("avx2"))) double SolidNoise::fractal_avx2(const Vec3& p) const { return fractal_body(p); }
#endif

double SolidNoise::gradient(const Vec3& p) const { return gradient_body(p); }

double SolidNoise::fractal(const Vec3& p) const {
#if defined(CORRODE_AVX2_BUILDS)
  if (kHasAvx2) return fractal_avx2(p);
#endif
  return fractal_body(p);
}

VertexRow compute_salt(const SurfaceMesh& mesh, double scale, std::uint64_t seed,
                       Progress::Span progress) {
  if (!(scale > 0) || !std::isfinite(scale))
    throw InvalidInput("salt scale must be a positive number of metres, got " + std::to_string(scale));
  const SolidNoise noise(seed);
  VertexRow salt(mesh.vertex_count());
  parallel_for_reporting(
      mesh.vertex_count(), progress,
      [&](std::size_t v) {
        const double f = noise.fractal(mesh.position(v) / scale);
        salt[v] = static_cast<float>(std::clamp(0.5 + 0.5 * f / kSaltSpread, 0.0, 1.0));
      },
      progress_chunks(mesh.vertex_count(), kCheapVerticesPerChunk));
  return salt;
}

}  // namespace corrode
