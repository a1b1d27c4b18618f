// The few settings of the look an artist turns (docs/look.md): the bare steel's condition, how
// strong the relief is, how large the features are, and a shift of the rust's tone towards
// fresher or older; plus the growth law the run's layer follows. They become the uniform inputs
// of the look's node graph (rust_look.h), for the baker here and the material in Blender.
#pragma once

#include <string_view>

#include "core/appearance/linear_rgb.h"
#include "core/appearance/look_graph.h"

namespace corrode {

// Bare steel (rust-look.md): outdoors it is never a mirror.
enum class SteelCondition {
  Weathered,  // exposed, tarnished steel: grey, roughness 0.55
  Machined,   // bright machined or ground steel: iron's reflectance (Johnson & Christy), roughness 0.3
  MillScale,  // hot-rolled steel's blue-black oxide skin: roughness 0.6, half metallic
};

struct SteelLook {
  LinearRgb color;
  double roughness = 0.5, metallic = 1.0;
};
SteelLook steel_look(SteelCondition condition);
// "weathered", "machined", "mill_scale"; throws InvalidInput for another name.
SteelCondition steel_condition(std::string_view name);
std::string_view steel_condition_name(SteelCondition condition);

struct LookSettings {
  SteelCondition steel = SteelCondition::Weathered;
  double relief = 1.0;           // scales the rust's relief, [0, 4]
  double feature_scale = 1.0;    // scales every feature length, [0.05, 20]
  double tone = 0.0;             // -1 fresher (orange) .. +1 older (dark brown)
  double growth_exponent = 0.5;  // the layer grows as age^n (the corrosion law's n), [0, 2]
  double metres_per_unit = 1.0;  // object units to metres: where the detail is drawn
};

// Throws InvalidInput naming the first setting out of range.
void check_look_settings(const LookSettings& settings);

// The graph's uniform inputs for `settings` (Steel Color, Steel Roughness, Steel Metallic, Relief,
// Feature Scale, Tone, Growth Exponent) set on `evaluator`.
void apply_look_settings(LookEvaluator& evaluator, const LookGraph& graph, const LookSettings& settings);

}  // namespace corrode
