// The 16-lane Noise Texture built for AVX2 (native/CMakeLists.txt gives this file its flags).
// core/util/cpu_features.h is not included: its inline initialiser would be built for avx2 too.
#include "core/appearance/noise_lanes.h"
#include "core/math/perlin_gradient.h"
#if defined(__x86_64__) && defined(__GNUC__)
#define NOISE_LANES_NAMESPACE noise_lanes_avx2
#include "core/appearance/noise_lanes_body.inc"
#endif
