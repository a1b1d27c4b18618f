// What the running CPU offers, for the few loops built a second time for AVX2 (salt, the cone's
// directions, the corner angles of vertex normals, the one-ring's corner terms) and AVX-512F
// (the Noise Texture's lanes). Each such build does the same operations in the same order as the
// baseline one (no FMA contraction), so which one runs changes no bit.
#pragma once

// Where the compiler can build functions for AVX2 beside the baseline (x86-64, GCC or Clang).
#if defined(__x86_64__) && defined(__GNUC__)
#define CORRODE_AVX2_BUILDS 1
#endif

namespace corrode {

#if defined(CORRODE_AVX2_BUILDS)
// __builtin_cpu_init() first: this runs during static initialisation, possibly before libgcc's.
inline const bool kHasAvx2 = (__builtin_cpu_init(), __builtin_cpu_supports("avx2"));
// The Noise Texture's lanes (core/appearance/noise_lanes.h) have an AVX-512F build too.
inline const bool kHasAvx512f = (__builtin_cpu_init(), __builtin_cpu_supports("avx512f"));
#endif

}  // namespace corrode
