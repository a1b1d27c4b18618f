// Blender's Noise Texture node (3D, distortion 0, lacunarity 2, normalized fBm), reproduced so
// that the look graph's interpreter (look_graph.h) draws the same detail as the Corrode Rust
// material, which uses that node (seed 000 sect. 6: "Perlin's noise function and fractal
// subdivisions with different thresholds ... the rust boundary appears to be irregular").
//
// Follows Blender Cycles kernel/svm/noise.h, fractal_noise.h and noise_texture.h (Apache-2.0);
// the float arithmetic that decides the lattice cell is reproduced exactly, so the value matches
// Cycles to float rounding (measured against EMIT bakes: <= 5e-7 in Blender 3.4 and 4.3).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "core/appearance/noise_lanes.h"
#include "core/math/vec3.h"

namespace corrode {

struct NoiseTextureSettings {
  double scale = 5.0;      // the node's Scale
  double detail = 2.0;     // the node's Detail (octaves - 1, fractional allowed), clamped to [0, 15]
  double roughness = 0.5;  // the node's Roughness, clamped to [0, 1]
  // Blender 4.x takes each octave's coordinates modulo 100000 (and shifts them by 0.5 from
  // 1000000 on) before the noise; Blender 3.4 does not. The two agree wherever
  // |position * scale| * 2^octave < 100000 for every octave, i.e. for all ordinary objects at
  // moderate detail; beyond that true follows 4.x (4.3 measured), false follows 3.4.
  bool wrap_coordinates = true;
  // Band limit: octaves whose lattice cell (1 / (scale * 2^octave), in the position's units) is
  // shorter than this are left out (their mean, 0; the sum keeps the full detail's
  // normalisation), fading in over the octave above. A map cannot hold detail finer than its
  // texels: drawn there, it aliases into per-texel noise. 0 draws every octave, as the node does.
  double finest_length = 0.0;
};

// The node's Fac output at `position` (the vector fed to it, e.g. Object coordinates), in [0, 1]
// with mean 0.5. Allocation-free and thread-safe; position is rounded to float first, as the
// node receives it.
double noise_texture_fac(const Vec3& position, const NoiseTextureSettings& settings);

// The same Fac for many positions in a row (a bake's texels): each octave keeps the hashes of the
// lattice cell it last visited, which the next nearby position mostly shares, so the result is
// identical to noise_texture_fac at a fraction of the cost. One per thread (it is not shared).
class NoiseTexture {
 public:
  explicit NoiseTexture(const NoiseTextureSettings& settings);
  double fac(const Vec3& position);
  // Fac at n positions given as planes (x[i], y[i], z[i]) into out: the values fac() gives, 16
  // at a time in SIMD lanes (noise_lanes.h), one by one where a lane would not be exact.
  void fac(const float* x, const float* y, const float* z, float* out, std::size_t n);
  const NoiseLanesPlan& lanes_plan() const { return plan_; }

  // The gradients at the 8 corners of the lattice cell an octave last visited (corner c is
  // (x + (c & 1), y + (c >> 1 & 1), z + (c >> 2))), by component so four corners load at once.
  struct LatticeCell {
    std::int32_t x = 0, y = 0, z = 0;
    bool valid = false;
    alignas(16) float gx[8], gy[8], gz[8];  // written before valid is set
  };

 private:
  NoiseTextureSettings settings_;
  std::array<LatticeCell, 17> cells_{};  // octaves 0..15 and the fractional one
  NoiseLanesPlan plan_;
  NoiseLanesKernel lanes_;
  std::array<NoiseLanesCell, 17> lane_cells_{};
};

}  // namespace corrode
