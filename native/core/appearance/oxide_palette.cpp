#include "core/appearance/oxide_palette.h"

namespace corrode {

LinearRgb constituent_color(Constituent c) {
  switch (c) {
    case Constituent::Magnetite:  // Fe3O4, black: N2
      return {0.0305, 0.0305, 0.0305};
    case Constituent::Hematite:  // alpha-Fe2O3, red: 10R 3/6 (aggregates; small crystals are brighter)
      return {0.1724, 0.0356, 0.0221};
    case Constituent::Goethite:  // alpha-FeOOH, yellow-brown: 10YR 5/6
      return {0.3288, 0.1683, 0.0380};
    case Constituent::Lepidocrocite:  // gamma-FeOOH, orange: 5YR 6/8
      return {0.5936, 0.2261, 0.0698};
    case Constituent::Maghemite:  // gamma-Fe2O3, brown to red-brown: 2.5YR 3/4
      return {0.1329, 0.0470, 0.0276};
  }
  return {};
}

LinearRgb ferrihydrite_color() { return {0.4246, 0.1400, 0.0312}; }
LinearRgb akaganeite_color() { return {0.2476, 0.0871, 0.0280}; }
LinearRgb deposit_color() { return {0.30, 0.29, 0.26}; }

}  // namespace corrode
