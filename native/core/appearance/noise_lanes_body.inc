// The body of the 16-lane Noise Texture (noise_lanes.h), included once per instruction set by
// noise_lanes_{baseline,avx2,avx512}.cpp with NOISE_LANES_NAMESPACE defined. Only builtins, GCC
// vector types and the gradient table (data) here: nothing with external linkage but fac16.
//
// Follows Cycles kernel/svm/noise.h (lookup3 hash of each lattice corner, the 12-direction
// gradients picked as grad3() does, quintic fade, noise_scale3) and fractal_noise.h, in float,
// in the order of blender_noise.cpp's scalar path.

namespace corrode::NOISE_LANES_NAMESPACE {
namespace {

using F = float __attribute__((vector_size(64)));
using I = std::int32_t __attribute__((vector_size(64)));
using U = std::uint32_t __attribute__((vector_size(64)));

[[gnu::always_inline]] inline U rotl(U x, int k) { return (x << k) | (x >> (32 - k)); }
[[gnu::always_inline]] inline std::uint32_t rotl1(std::uint32_t x, int k) { return (x << k) | (x >> (32 - k)); }

constexpr std::uint32_t kSeed = 0xdeadbeefu + (3u << 2) + 13u;

// Cycles hash_uint3 (lookup3's final mix), lane by lane.
[[gnu::always_inline]] inline U hash(U x, U y, U z) {
  U a = kSeed + x, b = kSeed + y, c = kSeed + z;
  c ^= b; c -= rotl(b, 14);
  a ^= c; a -= rotl(c, 11);
  b ^= a; b -= rotl(a, 25);
  c ^= b; c -= rotl(b, 16);
  a ^= c; a -= rotl(c, 4);
  b ^= a; b -= rotl(a, 14);
  c ^= b; c -= rotl(b, 24);
  return c;
}

inline std::uint32_t hash1(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  std::uint32_t a = kSeed + x, b = kSeed + y, c = kSeed + z;
  c ^= b; c -= rotl1(b, 14);
  a ^= c; a -= rotl1(c, 11);
  b ^= a; b -= rotl1(a, 25);
  c ^= b; c -= rotl1(b, 16);
  a ^= c; a -= rotl1(c, 4);
  b ^= a; b -= rotl1(a, 14);
  c ^= b; c -= rotl1(b, 24);
  return c;
}

// grad3(): u = h < 8 ? x : y, v = h < 4 ? y : (h == 12 || h == 14 ? x : z), bit 0 negates u,
// bit 1 v. Equal to the table's (gx x + gy y) + gz z but for the sign of a zero, which no later
// step can turn into a different value.
[[gnu::always_inline]] inline F gradient_dot(U h, F x, F y, F z) {
  h &= 15u;
  const I below8 = h < 8u, below4 = h < 4u, x_second = (h == 12u) | (h == 14u);
  const F u = below8 ? x : y;
  const F v = below4 ? y : (x_second ? x : z);
  const U sign_u = (h & 1u) << 31, sign_v = (h & 2u) << 30;
  return reinterpret_cast<F>(reinterpret_cast<U>(u) ^ sign_u) + reinterpret_cast<F>(reinterpret_cast<U>(v) ^ sign_v);
}

[[gnu::always_inline]] inline F fade(F t) { return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f); }

[[gnu::always_inline]] inline F abs(F x) { return reinterpret_cast<F>(reinterpret_cast<U>(x) & 0x7fffffffu); }

// Lattice cell and fraction of x (|x| well inside the int range): truncate, step down below 0.
[[gnu::always_inline]] inline F cell_and_fraction(F x, I& cell) {
  const I truncated = __builtin_convertvector(x, I);
  cell = truncated + (x < __builtin_convertvector(truncated, F));  // true is -1
  return x - __builtin_convertvector(cell, F);
}

// Whether every lane holds the cell of lane 0: the lanes' differences ORed in 64-bit words.
[[gnu::always_inline]] inline bool one_cell(I x, I y, I z) {
  const I differ = (x ^ x[0]) | (y ^ y[0]) | (z ^ z[0]);
  std::uint64_t words[kNoiseLanes / 2];
  __builtin_memcpy(words, &differ, sizeof words);
  std::uint64_t any = 0;
  for (const std::uint64_t w : words) any |= w;
  return any == 0;
}

// One octave of signed Perlin noise (perlin_3d * noise_scale3) at 16 points.
[[gnu::always_inline]] inline F signed_noise(F x, F y, F z, NoiseLanesCell& cache) {
  I X, Y, Z;
  const F fx = cell_and_fraction(x, X), fy = cell_and_fraction(y, Y), fz = cell_and_fraction(z, Z);
  const F fx1 = fx - 1.0f, fy1 = fy - 1.0f, fz1 = fz - 1.0f;
  F g[8];
  if (one_cell(X, Y, Z)) {
    // Coarse octaves: one cell for all lanes, its gradients kept from the last call.
    if (!cache.valid || cache.x != X[0] || cache.y != Y[0] || cache.z != Z[0]) {
      const std::uint32_t ux = static_cast<std::uint32_t>(X[0]), uy = static_cast<std::uint32_t>(Y[0]),
                          uz = static_cast<std::uint32_t>(Z[0]);
      for (std::uint32_t c = 0; c < 8; ++c) {
        const PerlinGradient& d = kPerlinGradients[hash1(ux + (c & 1u), uy + ((c >> 1) & 1u), uz + (c >> 2)) & 15u];
        cache.gx[c] = d.x, cache.gy[c] = d.y, cache.gz[c] = d.z;
      }
      cache.x = X[0], cache.y = Y[0], cache.z = Z[0];
      cache.valid = true;
    }
    for (int c = 0; c < 8; ++c)
      g[c] = (cache.gx[c] * ((c & 1) ? fx1 : fx) + cache.gy[c] * ((c & 2) ? fy1 : fy)) + cache.gz[c] * ((c & 4) ? fz1 : fz);
  } else {
    const U ux = reinterpret_cast<U>(X), uy = reinterpret_cast<U>(Y), uz = reinterpret_cast<U>(Z);
    const U ux1 = ux + 1u, uy1 = uy + 1u, uz1 = uz + 1u;
    g[0] = gradient_dot(hash(ux, uy, uz), fx, fy, fz);
    g[1] = gradient_dot(hash(ux1, uy, uz), fx1, fy, fz);
    g[2] = gradient_dot(hash(ux, uy1, uz), fx, fy1, fz);
    g[3] = gradient_dot(hash(ux1, uy1, uz), fx1, fy1, fz);
    g[4] = gradient_dot(hash(ux, uy, uz1), fx, fy, fz1);
    g[5] = gradient_dot(hash(ux1, uy, uz1), fx1, fy, fz1);
    g[6] = gradient_dot(hash(ux, uy1, uz1), fx, fy1, fz1);
    g[7] = gradient_dot(hash(ux1, uy1, uz1), fx1, fy1, fz1);
  }
  const F u = fade(fx), v = fade(fy), w = fade(fz);
  const F u1 = 1.0f - u, v1 = 1.0f - v, w1 = 1.0f - w;
  const F b0 = (g[0] * u1 + g[1] * u) * v1, b1 = (g[2] * u1 + g[3] * u) * v;
  const F b2 = (g[4] * u1 + g[5] * u) * v1, b3 = (g[6] * u1 + g[7] * u) * v;
  const F r = w1 * (b0 + b1) + w * (b2 + b3);
  const I finite = abs(r) <= 3.4028234663852886e38f;  // false for inf and NaN
  return finite ? 0.9820f * r : F{};
}

}  // namespace

bool fac16(const float* x, const float* y, const float* z, float* out, const NoiseLanesPlan& plan, NoiseLanesCell* cells) {
  F px, py, pz;
  __builtin_memcpy(&px, x, sizeof px);
  __builtin_memcpy(&py, y, sizeof py);
  __builtin_memcpy(&pz, z, sizeof pz);
  px *= plan.scale;
  py *= plan.scale;
  pz *= plan.scale;
  // Inside the bound no octave wraps (Blender 4.x) or leaves the int range; NaN fails it too.
  const I inside = (abs(px) < plan.coordinate_bound) & (abs(py) < plan.coordinate_bound) & (abs(pz) < plan.coordinate_bound);
  for (int i = 0; i < kNoiseLanes; ++i)
    if (!inside[i]) return false;
  F sum = {};
  for (int i = 0; i <= plan.octaves; ++i) {
    if (plan.amplitude[i] == 0.0f) continue;  // left out by the band limit (or roughness 0): adds 0
    const float f = plan.frequency[i];
    sum += plan.amplitude[i] * signed_noise(f * px, f * py, f * pz, cells[i]);
  }
  F fac = 0.5f * sum / plan.max_amplitude + 0.5f;
  if (plan.remainder != 0.0f) {
    const int i = plan.octaves + 1;
    const float f = plan.frequency[i];
    const F sum2 = plan.amplitude[i] == 0.0f ? sum : sum + plan.amplitude[i] * signed_noise(f * px, f * py, f * pz, cells[i]);
    const F fac2 = 0.5f * sum2 / plan.max_amplitude_fraction + 0.5f;
    fac = fac + plan.remainder * (fac2 - fac);
  }
  __builtin_memcpy(out, &fac, sizeof fac);
  return true;
}

}  // namespace corrode::NOISE_LANES_NAMESPACE
