#include "core/bake/boundary_detail.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "core/util/errors.h"

namespace corrode {

namespace {

void require(double x, double low, double high, const char* name, bool low_open = false) {
  if (!std::isfinite(x) || x < low || (low_open && x == low) || x > high) {
    char text[160];
    std::snprintf(text, sizeof text, "boundary detail: %s must be in %s%g, %g], got %g", name, low_open ? "(" : "[", low,
                  high, x);
    throw InvalidInput(text);
  }
}

}  // namespace

BoundaryDetailSettings resolve_boundary_detail(BoundaryDetailSettings s, double diagonal) {
  require(s.edge_noise, 0, 1, "edge_noise");
  require(s.noise_scale, 0, 1e15, "noise_scale");
  require(s.noise_detail, 0, 15, "noise_detail");
  require(s.noise_roughness, 0, 1, "noise_roughness");
  require(s.edge_band, 0, 1, "edge_band", true);
  require(s.edge_bump, -1, 1, "edge_bump");
  require(s.scale_bump, -1, 1, "scale_bump");
  require(s.scale_bump_scale, 0, 1e15, "scale_bump_scale");
  require(s.pit_depth, 0, 1, "pit_depth");
  const double d = std::isfinite(diagonal) && diagonal > 0 ? diagonal : 1.0;
  if (s.noise_scale == 0) s.noise_scale = std::min(1e15, kNoiseScalePerDiagonal / d);
  if (s.scale_bump_scale == 0) s.scale_bump_scale = std::min(1e15, kScaleBumpScaleFactor * s.noise_scale);
  return s;
}

double edge_bump_height(double f, const BoundaryDetailSettings& s) {
  if (!(f > 0 && f < s.edge_band)) return 0;
  return s.edge_bump * std::sin(std::numbers::pi * f / s.edge_band);
}

}  // namespace corrode
