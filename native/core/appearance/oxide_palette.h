// Colours of iron oxides and of seawater deposits, as diffuse albedo in linear Rec.709 RGB: the
// Munsell notations soil scientists measure for each phase (Scheinost & Schwertmann 1999; Cornell
// & Schwertmann, "The Iron Oxides"; shared reference rust-look.md), converted through the Munsell
// renotation (xyY under illuminant C, Bradford-adapted to D65).
#pragma once

#include <array>
#include <cstddef>
#include <string_view>

#include "core/appearance/linear_rgb.h"

namespace corrode {

// The constituents of seed 001 Table 1, in the order of the rust_* attributes of ARCHITECTURE.md.
enum class Constituent { Magnetite, Hematite, Goethite, Lepidocrocite, Maghemite };
inline constexpr std::size_t kConstituentCount = 5;
inline constexpr std::array<std::string_view, kConstituentCount> kConstituentNames = {
    "magnetite", "hematite", "goethite", "lepidocrocite", "maghemite"};

// The constituent's powder colour.
LinearRgb constituent_color(Constituent c);

// Phases no model tracks as a layer, which the look mixes in by circumstance.
LinearRgb ferrihydrite_color();  // 5YR 5/8: fresh rust of days to months
LinearRgb akaganeite_color();    // 5YR 4/6: forms with chloride, marine rust

// Calcareous and ferrous deposits of seawater (seed 000 sect. 2): whitish grey.
LinearRgb deposit_color();

}  // namespace corrode
