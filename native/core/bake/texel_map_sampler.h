// Per-texel layers (the atmospheric model's maps: "loss", "hole", the oxides, "age", ...) read at
// a bake's texels. The maps lie in the same UV layout at any resolution, row 0 at the bottom
// (TexelImage); a bake texel reads the map at its centre (u, v): bilinear for continuous layers,
// nearest for the step-like "hole" and "age" (a blend of -1 and an age is no age). A "coverage"
// map (1 on the surface, 0 off it), when given, weights the bilinear taps so that values off the
// islands do not darken their borders.
#pragma once

#include <span>
#include <string>
#include <string_view>

namespace corrode {

struct TexelLayer {
  std::string name;
  int width = 0, height = 0;
  std::span<const float> values;  // width * height, row 0 at v near 0
};

enum class Resampling { bilinear, nearest };
Resampling resampling_for(std::string_view layer_name);

class TexelMapSampler {
 public:
  // `coverage` may be null; when given it must have the layer's size. Keeps references.
  // Throws InvalidInput for an empty map or a size mismatch.
  // Keeps references to `layer` and `coverage`: both must outlive the sampler.
  TexelMapSampler(const TexelLayer& layer, const TexelLayer* coverage, int bake_width, int bake_height);

  // The layer at bake texel (x, y).
  float at(int x, int y) const;

 private:
  const TexelLayer& layer_;
  const TexelLayer* coverage_;
  Resampling mode_;
  int bake_width_, bake_height_;
  bool same_size_;
};

}  // namespace corrode
