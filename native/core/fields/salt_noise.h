// Salt distribution of seed 000 sect. 4.1: a seeded 3D fractal solid noise in world space.
#pragma once

#include <cstdint>
#include <vector>

#include "core/math/vec3.h"
#include "core/mesh/surface_mesh.h"
#include "core/mesh/vertex_row.h"
#include "core/util/progress.h"

namespace corrode {

// Seeded gradient (Perlin 2002) noise, summed over octaves (fBm). The permutation table comes
// from the seed through corrode::Random, so a seed gives the same field on every platform.
class SolidNoise {
 public:
  explicit SolidNoise(std::uint64_t seed, int octaves = 5, double lacunarity = 2.0, double gain = 0.5);
  // fBm at p (p in units of the base feature size), roughly in [-1, 1].
  double fractal(const Vec3& p) const;
  // One octave of gradient noise at p, in [-1, 1].
  double gradient(const Vec3& p) const;
  // The shift of octave o in [0, octaves) (see fractal()).
  const Vec3& octave_offset(int o) const { return offsets_.at(static_cast<std::size_t>(o)); }

 private:
  std::vector<int> perm_;  // 512 entries: a permutation of 0..255, twice
  // The gradient each entry of perm_ picks (Perlin 2002, sect. 4), looked up in one step where
  // a corner's hash would index the gradient table in a second.
  struct Gradient {
    double x, y, z;
  };
  std::vector<Gradient> gradient_of_;
  // The bodies of gradient() and fractal(), built twice: for the baseline CPU and, where it
  // has one, for AVX2, whose rounding instructions floor the lattice coordinates in one step
  // (a quarter of the salt field's time on the 1M torus; the same bits either way).
  inline double gradient_body(const Vec3& p) const;
  inline double fractal_body(const Vec3& p) const;
  double fractal_avx2(const Vec3& p) const;
  std::vector<Vec3> offsets_;  // per octave
  int octaves_;
  double lacunarity_, gain_;
};

// Salt per vertex in [0, 1]: fractal noise at position / scale, mapped from [-1, 1].
VertexRow compute_salt(const SurfaceMesh& mesh, double scale, std::uint64_t seed,
                       Progress::Span progress);

}  // namespace corrode
