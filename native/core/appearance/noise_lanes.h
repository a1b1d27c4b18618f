// Blender's Noise Texture (blender_noise.h) for 16 points at once, in SIMD lanes: the same
// operations in the same order as NoiseTexture::fac, so every lane's value is the scalar one bit
// for bit (blender_noise_test.cpp checks each build the CPU runs against it).
//
// Built three times from noise_lanes_body.inc (baseline, AVX2, AVX-512F, no FMA contraction);
// select_noise_lanes picks the widest the CPU runs. This header holds plain data only, so
// nothing inline from it is compiled for a wider instruction set than its caller's.
#pragma once

#include <cstdint>

namespace corrode {

inline constexpr int kNoiseLanes = 16;

// The octaves of one Noise Texture node, worked out once in float as NoiseTexture::fac does.
struct NoiseLanesPlan {
  float scale = 1;
  int octaves = 0;                 // whole octaves 0..octaves
  float frequency[17] = {}, amplitude[17] = {};  // of octave i (and of the fractional one); 0: left out
  float max_amplitude = 0;         // sum of the whole octaves' amplitudes
  float remainder = 0;             // detail's fraction: 0 when there is no fractional octave
  float max_amplitude_fraction = 0;  // max_amplitude + the fractional octave's amplitude
  float coordinate_bound = 0;      // |position * scale| below this keeps every octave exact
};

// The lattice cell an octave last visited with all 16 lanes in it, and its corner gradients
// (corner c is (x + (c & 1), y + (c >> 1 & 1), z + (c >> 2))).
struct NoiseLanesCell {
  std::int32_t x = 0, y = 0, z = 0;
  bool valid = false;
  float gx[8] = {}, gy[8] = {}, gz[8] = {};
};

// Fac of 16 points (x[i], y[i], z[i]) into out[0..15]. Returns false, writing nothing, when a
// coordinate is outside the range where the lanes are exact (then the scalar path computes them).
using NoiseLanesKernel = bool (*)(const float* x, const float* y, const float* z, float* out,
                                  const NoiseLanesPlan& plan, NoiseLanesCell* cells);

namespace noise_lanes_baseline {
bool fac16(const float* x, const float* y, const float* z, float* out, const NoiseLanesPlan& plan, NoiseLanesCell* cells);
}
namespace noise_lanes_avx2 {
bool fac16(const float* x, const float* y, const float* z, float* out, const NoiseLanesPlan& plan, NoiseLanesCell* cells);
}
namespace noise_lanes_avx512 {
bool fac16(const float* x, const float* y, const float* z, float* out, const NoiseLanesPlan& plan, NoiseLanesCell* cells);
}

struct NoiseLanesBuild {
  const char* name;
  NoiseLanesKernel kernel;
};
// The builds this CPU runs, widest first (the first is what NoiseTexture uses).
int noise_lanes_builds(NoiseLanesBuild (&builds)[3]);
NoiseLanesKernel select_noise_lanes();

}  // namespace corrode
