#include "core/bake/texel_map_sampler.h"

#include <algorithm>
#include <cmath>

#include "core/util/errors.h"

namespace corrode {

Resampling resampling_for(std::string_view name) {
  return name == "hole" || name == "age" ? Resampling::nearest : Resampling::bilinear;
}

TexelMapSampler::TexelMapSampler(const TexelLayer& layer, const TexelLayer* coverage, int bake_width, int bake_height)
    : layer_(layer), coverage_(coverage), mode_(resampling_for(layer.name)), bake_width_(bake_width),
      bake_height_(bake_height), same_size_(layer.width == bake_width && layer.height == bake_height) {
  if (layer.width < 1 || layer.height < 1 ||
      layer.values.size() != static_cast<std::size_t>(layer.width) * static_cast<std::size_t>(layer.height))
    throw InvalidInput("texel layer '" + layer.name + "' must hold width x height values");
  if (coverage && (coverage->width != layer.width || coverage->height != layer.height))
    throw InvalidInput("the coverage map must have the size of texel layer '" + layer.name + "'");
}

float TexelMapSampler::at(int x, int y) const {
  const int w = layer_.width, h = layer_.height;
  if (same_size_) return layer_.values[static_cast<std::size_t>(y) * w + x];
  // The bake texel's centre in the map's texel units.
  const double sx = (x + 0.5) * w / bake_width_, sy = (y + 0.5) * h / bake_height_;
  const double fx = sx - 0.5, fy = sy - 0.5;
  const int x0 = static_cast<int>(std::floor(fx)), y0 = static_cast<int>(std::floor(fy));
  const double tx = fx - x0, ty = fy - y0;
  if (mode_ == Resampling::nearest) {
    const int ix = std::clamp(static_cast<int>(sx), 0, w - 1), iy = std::clamp(static_cast<int>(sy), 0, h - 1);
    const std::size_t nearest = static_cast<std::size_t>(iy) * w + ix;
    if (!coverage_ || coverage_->values[nearest] > 0) return layer_.values[nearest];
    // A bake texel on the surface whose nearest map texel is off it (at an island's border):
    // the nearest of the four around that is on the surface, not the 0 off it (an age of 0 is
    // rust from the start).
    double best = -1;
    std::size_t chosen = nearest;
    for (int k = 0; k < 4; ++k) {
      const int jx = std::clamp(x0 + (k & 1), 0, w - 1), jy = std::clamp(y0 + (k >> 1), 0, h - 1);
      const std::size_t i = static_cast<std::size_t>(jy) * w + jx;
      const double wk = ((k & 1) ? tx : 1 - tx) * ((k >> 1) ? ty : 1 - ty);
      if (coverage_->values[i] > 0 && wk > best) best = wk, chosen = i;
    }
    return layer_.values[chosen];
  }
  double sum = 0, weight = 0;
  for (int k = 0; k < 4; ++k) {
    const int ix = std::clamp(x0 + (k & 1), 0, w - 1), iy = std::clamp(y0 + (k >> 1), 0, h - 1);
    const std::size_t i = static_cast<std::size_t>(iy) * w + ix;
    double wk = ((k & 1) ? tx : 1 - tx) * ((k >> 1) ? ty : 1 - ty);
    if (coverage_) wk *= std::clamp(static_cast<double>(coverage_->values[i]), 0.0, 1.0);
    sum += wk * layer_.values[i];
    weight += wk;
  }
  if (weight > 1e-12) return static_cast<float>(sum / weight);
  // No tap on the surface: the nearest texel as it is.
  const int ix = std::clamp(static_cast<int>(sx), 0, w - 1), iy = std::clamp(static_cast<int>(sy), 0, h - 1);
  return layer_.values[static_cast<std::size_t>(iy) * w + ix];
}

}  // namespace corrode
