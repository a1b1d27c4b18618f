// What a patch of rust is like, from what it is made of and how it came to be: its own colour
// and the thickness of its layer (the first stage of docs/look.md; the second, the detail drawn
// over it, is the node graph of rust_look.h). The runs call these for every vertex and texel.
#pragma once

#include <array>

#include "core/appearance/linear_rgb.h"
#include "core/appearance/oxide_palette.h"

namespace corrode {

// Shares of the constituents (kConstituentNames order); they need not add up to 1.
using PhaseShares = std::array<double, kConstituentCount>;

struct RustCircumstances {
  double age_years = 0;  // since the rust formed here
  double up = 0;         // surface normal . up, in [-1, 1]: undersides stay damp and darker
  double chloride = 0;   // in [0, 1]: marine rust, akaganeite (rust-look.md)
};

// The rust's colour: its phases' powder colours mixed by share; fresh rust is ferrihydrite-orange
// in its first months; it darkens, reddens and loses a little chroma as it ages and cements
// (Munsell value about 5 when fresh, 3 after a few years, 2 after ten: rust-look.md), undersides
// darker still.
LinearRgb rust_color(const PhaseShares& shares, const RustCircumstances& circumstances);

// Thickness of the rust layer per thickness of metal lost: the phases' Pilling-Bedworth ratios
// (Fe3O4 2.1, Fe2O3 2.15, FeOOH 3.0, gamma-Fe2O3 2.2) over the solid share of a porous layer.
double rust_expansion(const PhaseShares& shares);

inline constexpr double kRustBulkPorosity = 0.3;  // pores in a rust layer (the layer is 1 / 0.7 of its solid)

}  // namespace corrode
