// The 16-lane Noise Texture built for the baseline instruction set, and the choice of build.
#include "core/appearance/noise_lanes.h"
#include "core/math/perlin_gradient.h"

#include "core/util/cpu_features.h"

#define NOISE_LANES_NAMESPACE noise_lanes_baseline
#include "core/appearance/noise_lanes_body.inc"

namespace corrode {

int noise_lanes_builds(NoiseLanesBuild (&builds)[3]) {
  int n = 0;
#if defined(CORRODE_AVX2_BUILDS)
  if (kHasAvx512f) builds[n++] = {"avx512f", noise_lanes_avx512::fac16};
  if (kHasAvx2) builds[n++] = {"avx2", noise_lanes_avx2::fac16};
#endif
  builds[n++] = {"baseline", noise_lanes_baseline::fac16};
  return n;
}

NoiseLanesKernel select_noise_lanes() {
  static const NoiseLanesKernel widest = [] {  // once: every NoiseTexture asks
    NoiseLanesBuild builds[3];
    noise_lanes_builds(builds);
    return builds[0].kernel;
  }();
  return widest;
}

}  // namespace corrode
