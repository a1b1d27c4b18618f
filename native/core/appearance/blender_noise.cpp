// Blender's Noise Texture node, Fac output, 3D, distortion 0, lacunarity 2, normalized fBm.
//
// Follows Blender Cycles kernel/svm/noise.h (Perlin noise 3D: lookup3 hash of the lattice
// corner, 12-direction gradients, quintic fade, noise_scale3 = 0.9820), kernel/svm/fractal_noise.h
// (fBm octaves with fractional detail) and kernel/svm/noise_texture.h (p = vector * scale), which
// are Apache-2.0. The arithmetic is done in float in the same order as Cycles, so that the
// lattice cell and the fraction inside it (the part that float rounding can move) come out
// bit-identical; the rest differs from Cycles only by float rounding (~1e-7).
#include "core/appearance/blender_noise.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "core/math/perlin_gradient.h"

namespace corrode {

namespace {

inline std::uint32_t rotl(std::uint32_t x, int k) { return (x << k) | (x >> (32 - k)); }

// Bob Jenkins' lookup3 "final" mix of three words, seeded for three keys (Cycles hash_uint3).
inline std::uint32_t hash_lattice(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  constexpr std::uint32_t seed = 0xdeadbeefu + (3u << 2) + 13u;
  std::uint32_t a = seed + x, b = seed + y, c = seed + z;
  c ^= b; c -= rotl(b, 14);
  a ^= c; a -= rotl(c, 11);
  b ^= a; b -= rotl(a, 25);
  c ^= b; c -= rotl(b, 16);
  a ^= c; a -= rotl(c, 4);
  b ^= a; b -= rotl(a, 14);
  c ^= b; c -= rotl(b, 24);
  return c;
}

inline float fade(float t) { return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f); }

// Lattice cell of x and the fraction inside it. Casting like the x86 kernels do: values beyond
// the int range give INT_MIN (their fraction is 0 then, as every float that large is whole).
inline float cell_and_fraction(float x, std::int32_t& cell) {
  const bool in_range = std::fabs(x) < 2147483648.0f;
  const std::int32_t truncated = in_range ? static_cast<std::int32_t>(x) : std::numeric_limits<std::int32_t>::min();
  cell = truncated - (in_range && x < static_cast<float>(truncated) ? 1 : 0);
  return in_range ? x - static_cast<float>(cell) : 0.0f;
}

// Blender 4.x repeats the noise every 100000 along each axis (fmod, exact in float); 3.4 does not.
inline float wrap(float x) {
  if (std::fabs(x) < 100000.0f) return x;
  return std::fmod(x, 100000.0f) + (std::fabs(x) >= 1000000.0f ? 0.5f : 0.0f);
}

// The corner gradients of the lattice cell (X, Y, Z) into `cell`, unless it holds them already.
void visit_cell(std::int32_t X, std::int32_t Y, std::int32_t Z, NoiseTexture::LatticeCell& cell) {
  if (cell.valid && X == cell.x && Y == cell.y && Z == cell.z) return;
  const std::uint32_t ux = static_cast<std::uint32_t>(X), uy = static_cast<std::uint32_t>(Y),
                      uz = static_cast<std::uint32_t>(Z);
  for (std::uint32_t c = 0; c < 8; ++c) {
    const PerlinGradient& d = kPerlinGradients[hash_lattice(ux + (c & 1u), uy + ((c >> 1) & 1u), uz + (c >> 2)) & 15u];
    cell.gx[c] = d.x;
    cell.gy[c] = d.y;
    cell.gz[c] = d.z;
  }
  cell.x = X;
  cell.y = Y;
  cell.z = Z;
  cell.valid = true;
}

// Signed Perlin noise in about [-1, 1] (perlin_3d scaled by noise_scale3).
// Inlined into the octave loop so the octaves, each a long chain of dependent steps, overlap.
[[gnu::always_inline]] inline float signed_noise(float x, float y, float z, bool wrap_coordinates,
                                                 NoiseTexture::LatticeCell& cell) {
  if (wrap_coordinates) {
    x = wrap(x);
    y = wrap(y);
    z = wrap(z);
  }
  std::int32_t X, Y, Z;
  const float fx = cell_and_fraction(x, X);
  const float fy = cell_and_fraction(y, Y);
  const float fz = cell_and_fraction(z, Z);
  visit_cell(X, Y, Z, cell);
  const float u = fade(fx), v = fade(fy), w = fade(fz);
  const float u1 = 1.0f - u, v1 = 1.0f - v, w1 = 1.0f - w;
#if defined(__SSE2__)
  // The same products and sums as the scalar lines below, in the same order, four corners at a
  // time: g = (gx dx + gy dy) + gz dz per corner, then the pairs along x, y and z.
  const __m128 dx = _mm_setr_ps(fx, fx - 1.0f, fx, fx - 1.0f), dy = _mm_setr_ps(fy, fy, fy - 1.0f, fy - 1.0f);
  const __m128 g_near = _mm_add_ps(_mm_add_ps(_mm_mul_ps(_mm_load_ps(cell.gx), dx), _mm_mul_ps(_mm_load_ps(cell.gy), dy)),
                                   _mm_mul_ps(_mm_load_ps(cell.gz), _mm_set1_ps(fz)));
  const __m128 g_far = _mm_add_ps(_mm_add_ps(_mm_mul_ps(_mm_load_ps(cell.gx + 4), dx), _mm_mul_ps(_mm_load_ps(cell.gy + 4), dy)),
                                  _mm_mul_ps(_mm_load_ps(cell.gz + 4), _mm_set1_ps(fz - 1.0f)));
  const __m128 along_u = _mm_setr_ps(u1, u, u1, u);
  const __m128 p_near = _mm_mul_ps(g_near, along_u), p_far = _mm_mul_ps(g_far, along_u);
  // (g0 u1 + g1 u, g2 u1 + g3 u, g4 u1 + g5 u, g6 u1 + g7 u)
  const __m128 x_lerp = _mm_add_ps(_mm_shuffle_ps(p_near, p_far, _MM_SHUFFLE(2, 0, 2, 0)),
                                   _mm_shuffle_ps(p_near, p_far, _MM_SHUFFLE(3, 1, 3, 1)));
  alignas(16) float b[4];
  _mm_store_ps(b, _mm_mul_ps(x_lerp, _mm_setr_ps(v1, v, v1, v)));
  const float r = w1 * (b[0] + b[1]) + w * (b[2] + b[3]);
#else
  float g[8];
  for (std::uint32_t c = 0; c < 8; ++c) {
    const float ox = c & 1u ? fx - 1.0f : fx, oy = c & 2u ? fy - 1.0f : fy, oz = c & 4u ? fz - 1.0f : fz;
    g[c] = cell.gx[c] * ox + cell.gy[c] * oy + cell.gz[c] * oz;
  }
  const float r = w1 * (v1 * (g[0] * u1 + g[1] * u) + v * (g[2] * u1 + g[3] * u)) +
                  w * (v1 * (g[4] * u1 + g[5] * u) + v * (g[6] * u1 + g[7] * u));
#endif
  return std::isfinite(r) ? 0.9820f * r : 0.0f;
}

}  // namespace

NoiseTexture::NoiseTexture(const NoiseTextureSettings& settings) : settings_(settings), lanes_(select_noise_lanes()) {
  // Each octave's weight under the band limit (1: drawn in full).
  std::array<float, 17> band;
  band.fill(1.0f);
  if (settings.finest_length > 0 && std::isfinite(settings.finest_length) && settings.scale > 0) {
    for (int i = 0; i < 17; ++i) {
      const double cell = 1.0 / (settings.scale * std::ldexp(1.0, i));
      band[i] = static_cast<float>(std::clamp(std::log2(cell / settings.finest_length), 0.0, 1.0));
    }
  }
  // The octaves fac() walks, in float, clamped like the node (fmin/fmax also turn a NaN into the
  // lower bound); an octave's amplitude carries its weight under the band limit.
  plan_.scale = static_cast<float>(settings.scale);
  const float detail = std::fmin(std::fmax(static_cast<float>(settings.detail), 0.0f), 15.0f);
  const float roughness = std::fmin(std::fmax(static_cast<float>(settings.roughness), 0.0f), 1.0f);
  plan_.octaves = static_cast<int>(detail);
  float frequency = 1.0f, amplitude = 1.0f, max_amplitude = 0.0f;
  for (int i = 0; i <= plan_.octaves; ++i) {
    plan_.frequency[i] = frequency;
    plan_.amplitude[i] = amplitude * band[i];
    max_amplitude += amplitude;
    amplitude *= roughness;
    frequency *= 2.0f;
  }
  plan_.frequency[plan_.octaves + 1] = frequency;
  plan_.amplitude[plan_.octaves + 1] = amplitude * band[plan_.octaves + 1];
  plan_.max_amplitude = max_amplitude;
  plan_.remainder = detail - std::floor(detail);
  plan_.max_amplitude_fraction = max_amplitude + amplitude;
  // The finest octave's coordinates stay under 100000 (no wrap in Blender 4.x, exact in int):
  // the frequencies are powers of two, so the bound divides exactly.
  const float finest = plan_.frequency[plan_.remainder != 0.0f ? plan_.octaves + 1 : plan_.octaves];
  plan_.coordinate_bound = 100000.0f / finest;
}

void NoiseTexture::fac(const float* x, const float* y, const float* z, float* out, std::size_t n) {
  std::size_t i = 0;
  for (; i + kNoiseLanes <= n; i += kNoiseLanes)
    if (!lanes_(x + i, y + i, z + i, out + i, plan_, lane_cells_.data()))
      for (std::size_t k = i; k < i + kNoiseLanes; ++k) out[k] = static_cast<float>(fac(Vec3{x[k], y[k], z[k]}));
  if (i == n) return;
  // The last few: padded with the last point (its cell, so coarse octaves still share one).
  float px[kNoiseLanes], py[kNoiseLanes], pz[kNoiseLanes], value[kNoiseLanes];
  for (std::size_t k = 0; k < kNoiseLanes; ++k) {
    const std::size_t from = std::min(i + k, n - 1);
    px[k] = x[from], py[k] = y[from], pz[k] = z[from];
  }
  if (lanes_(px, py, pz, value, plan_, lane_cells_.data())) {
    for (std::size_t k = i; k < n; ++k) out[k] = value[k - i];
  } else {
    for (std::size_t k = i; k < n; ++k) out[k] = static_cast<float>(fac(Vec3{x[k], y[k], z[k]}));
  }
}

double NoiseTexture::fac(const Vec3& position) {
  // The octaves of plan_ (made in the constructor, shared with the lanes); the node scales the
  // incoming vector in float before anything else.
  const NoiseLanesPlan& plan = plan_;
  const bool wrap = settings_.wrap_coordinates;
  const float px = static_cast<float>(position.x) * plan.scale;
  const float py = static_cast<float>(position.y) * plan.scale;
  const float pz = static_cast<float>(position.z) * plan.scale;
  float sum = 0.0f;
  for (int i = 0; i <= plan.octaves; ++i) {
    const float f = plan.frequency[i];
    if (plan.amplitude[i] != 0.0f)  // 0: left out by the band limit (its mean) or roughness 0
      sum += plan.amplitude[i] * signed_noise(f * px, f * py, f * pz, wrap, cells_[i]);
  }
  const float fac = 0.5f * sum / plan.max_amplitude + 0.5f;
  if (plan.remainder == 0.0f) return fac;
  // Fractional detail: blend towards the normalized sum with one more octave.
  const int i = plan.octaves + 1;
  const float f = plan.frequency[i];
  const float sum2 = plan.amplitude[i] == 0.0f ? sum : sum + plan.amplitude[i] * signed_noise(f * px, f * py, f * pz, wrap, cells_[i]);
  const float fac2 = 0.5f * sum2 / plan.max_amplitude_fraction + 0.5f;
  return fac + plan.remainder * (fac2 - fac);
}

double noise_texture_fac(const Vec3& position, const NoiseTextureSettings& settings) {
  return NoiseTexture(settings).fac(position);
}

}  // namespace corrode
