// What a corroded texel's rust is made of, among the constituents of seed 001 Table 1
// (goethite, lepidocrocite, magnetite, hematite, maghemite), so its colour comes from the table.
//
// The paper picks "a colour from a table" per texel. Corrode makes the pick follow what is known
// of atmospheric rust on steel: lepidocrocite (gamma-FeOOH) forms first and turns into goethite
// (alpha-FeOOH) over the years; magnetite builds up in the inner layer of thick rust; hematite and
// maghemite stay minor. Each texel's mix is that expectation jittered by its own random number,
// so neighbouring texels vary like the noisy rust of the paper's Fig. 6.
#pragma once

#include <array>
#include <cstdint>

#include "core/appearance/oxide_palette.h"

namespace corrode {

// Fractions in the order of kConstituentNames (magnetite, hematite, goethite, lepidocrocite,
// maghemite), summing to 1. age_years: time since the texel corroded (>= 0); depth_share: lost
// thickness / sheet thickness in [0, 1].
std::array<float, kConstituentCount> rust_constituents(double age_years, double depth_share);

}  // namespace corrode
