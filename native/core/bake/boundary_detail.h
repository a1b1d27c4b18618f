// The procedural boundary detail of seed 000 sect. 6, shared by the baker and (through the same
// numbers, docs/baking.md) the Corrode Rust material: "Perlin's noise function and fractal
// subdivisions with different thresholds ... the rust boundary appears to be irregular", "a
// simple sinusoidal function is applied at the boundaries of the rust, as a bump function, to
// achieve the illusion of thickness", "scales ... appear rugged: the normal vectors of interior
// points of such rust are agitated by noise".
//
// At a point with corner weights w_i of its triangle and corners counted as rusted:
//   c = Σ w_i [rusted_i],  f = c + A·(noise(P) − 0.5) − 0.5,  rust iff f > 0;
//   where rust, a layer is the mean over the rusted corners (Σ_rusted w_i L_i / c);
//   edge bump  = H_e·sin(π f / W) for 0 < f < W, else 0 (a ridge just inside the edge);
//   scale bump = H_s·(noise₂(P) − 0.5) on rust;
//   height     = blister − loss − pit depth·max(pit, crack) + edge bump + scale bump.
// noise and noise₂ are Blender's Noise Texture (core/appearance/blender_noise.h) at the Object
// position P with scales `noise_scale` and `scale_bump_scale`, both with `noise_detail` and
// `noise_roughness`.
#pragma once

#include "core/appearance/blender_noise.h"

namespace corrode {

struct BoundaryDetailSettings {
  double edge_noise = 0.5;        // A in [0, 1]: 0 gives the plain interpolated boundary
  double noise_scale = 0;         // 1/m, the Noise Texture's Scale; 0: kNoiseScalePerDiagonal / diagonal
  double noise_detail = 3;        // the node's Detail, [0, 15]
  double noise_roughness = 0.55;  // the node's Roughness, [0, 1]
  double edge_band = 0.15;        // W in (0, 1]: width of the ridge in units of f
  double edge_bump = 20e-6;       // H_e, metres
  double scale_bump = 10e-6;      // H_s, metres
  double scale_bump_scale = 0;    // 1/m; 0: kScaleBumpScaleFactor x noise_scale
  double pit_depth = 0.2e-3;      // metres at pit (or crack) = 1
};

inline constexpr double kNoiseScalePerDiagonal = 25;  // noise cells across the object's bounding diagonal
inline constexpr double kScaleBumpScaleFactor = 4;    // scales are finer than the edge's wiggles

// `settings` with the scales left at 0 derived from the mesh's bounding diagonal (metres).
// Throws InvalidInput naming the first setting out of range.
BoundaryDetailSettings resolve_boundary_detail(BoundaryDetailSettings settings, double bounding_diagonal);

// f of the header comment (> 0: rust).
inline double boundary_value(double coverage, double noise, double edge_noise) {
  return coverage + edge_noise * (noise - 0.5) - 0.5;
}

double edge_bump_height(double f, const BoundaryDetailSettings& settings);

// Whether rust at full coverage (c = 1) can lie within the ridge or be clean: only then does an
// interior point need noise(P) at all (f >= 0.5 - A/2 there).
inline bool interior_needs_edge_noise(const BoundaryDetailSettings& s) {
  return 0.5 - 0.5 * s.edge_noise < s.edge_band || s.edge_noise >= 1;
}

inline NoiseTextureSettings edge_noise_texture(const BoundaryDetailSettings& s) {
  return {s.noise_scale, s.noise_detail, s.noise_roughness};
}
inline NoiseTextureSettings scale_noise_texture(const BoundaryDetailSettings& s) {
  return {s.scale_bump_scale, s.noise_detail, s.noise_roughness};
}

}  // namespace corrode
