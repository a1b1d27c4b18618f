// What varies over the steel from place to place, at physical lengths, for the walk of seed 001
// sect. 3.2: how readily the metal corrodes (δ's random factor, drawn per texel it would be white
// noise at the texel's size, so holes would open one texel at a time wherever the map's grid
// put them) and where pits form (clustered sites, not scattered texels). Both are noise fields of
// the texel centres' positions in metres (Blender's Noise Texture, core/appearance/blender_noise.h),
// so the same run at another resolution has the same pattern at the same size.
#pragma once

#include <cmath>
#include <cstdint>
#include <span>

#include "core/atmospheric/surface/texel_surface.h"
#include "core/mesh/surface_mesh.h"
#include "core/util/large_buffer.h"

namespace corrode {

struct TexelFieldSettings {
  double susceptibility_spread = 0.5;  // s: the factor ranges over [1 - s, 1 + s]
  double susceptibility_length = 3e-3; // metres: patches of 1-10 mm corrode faster or slower
  double pit_share = 0.05;             // share of the surface where pits form
  double pit_length = 1.2e-3;          // metres: a pit site, 0.3-3 mm across
  double cluster_length = 15e-3;       // metres: pit sites gather in clusters of about this size
  std::uint64_t seed = 0;              // shifts the fields
  // Per vertex, k_wet in [1, 16] (empty: 1): how much longer the metal stays wet there (a lower
  // edge, a water trap), the local rate's factor (ISO 9223's time of wetness). A texel takes
  // its corners' barycentric mean.
  std::span<const float> wetness;
};

// Per texel: bits 0-6 the susceptibility level (0 -> 1 - s, 127 -> 1 + s), bit 7 a pit site;
// and the wetness factor, 2^(level / 16).
class TexelFields {
 public:
  TexelFields(const SurfaceMesh& mesh, const TexelSurface& surface, const TexelFieldSettings& settings);
  double susceptibility(std::size_t texel) const { return low_ + step_ * (cells_[texel] & 0x7f); }
  double wetness(std::size_t texel) const { return wet_.empty() ? 1.0 : std::exp2(wet_[texel] / 16.0); }
  // The factor on δ: how readily the metal corrodes here, and how long it stays wet.
  double rate(std::size_t texel) const { return susceptibility(texel) * wetness(texel); }
  bool pit(std::size_t texel) const { return (cells_[texel] & 0x80) != 0; }
  std::size_t size() const { return cells_.size(); }

 private:
  LargeVector<std::uint8_t> cells_, wet_;
  double low_ = 1, step_ = 0;
};

}  // namespace corrode
