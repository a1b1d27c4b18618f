#include "core/appearance/look_settings.h"

#include <cmath>
#include <string>

#include "core/appearance/conductor_fresnel.h"
#include "core/util/errors.h"

namespace corrode {

SteelLook steel_look(SteelCondition condition) {
  switch (condition) {
    case SteelCondition::Weathered:  // tarnished grey 100-150 in photographs, roughness 0.35-0.6 (rust-look.md)
      return {{0.23, 0.215, 0.20}, 0.55, 1.0};
    case SteelCondition::Machined:
      return {iron_f0(), 0.3, 1.0};
    case SteelCondition::MillScale:  // blue-black 50-75, roughness 0.5-0.7 (rust-look.md)
      return {{0.055, 0.058, 0.066}, 0.6, 0.5};
  }
  return {};
}

SteelCondition steel_condition(std::string_view name) {
  if (name == "weathered") return SteelCondition::Weathered;
  if (name == "machined") return SteelCondition::Machined;
  if (name == "mill_scale") return SteelCondition::MillScale;
  throw InvalidInput("steel must be weathered, machined or mill_scale, got '" + std::string(name) + "'");
}

std::string_view steel_condition_name(SteelCondition condition) {
  switch (condition) {
    case SteelCondition::Weathered: return "weathered";
    case SteelCondition::Machined: return "machined";
    case SteelCondition::MillScale: return "mill_scale";
  }
  return "weathered";
}

void check_look_settings(const LookSettings& s) {
  const auto require = [](double x, double low, double high, const char* name) {
    if (!std::isfinite(x) || x < low || x > high)
      throw InvalidInput(std::string("look: ") + name + " must be in [" + std::to_string(low) + ", " +
                         std::to_string(high) + "], got " + std::to_string(x));
  };
  require(s.relief, 0, 4, "relief");
  require(s.feature_scale, 0.05, 20, "feature_scale");
  require(s.tone, -1, 1, "tone");
  require(s.growth_exponent, 0, 2, "growth_exponent");
  require(s.metres_per_unit, 1e-6, 1e6, "metres_per_unit");
}

void apply_look_settings(LookEvaluator& evaluator, const LookGraph& graph, const LookSettings& s) {
  const SteelLook steel = steel_look(s.steel);
  evaluator.set_uniform(graph.input("Steel Color"), static_cast<float>(steel.color.r), static_cast<float>(steel.color.g),
                        static_cast<float>(steel.color.b));
  evaluator.set_uniform(graph.input("Steel Roughness"), static_cast<float>(steel.roughness));
  evaluator.set_uniform(graph.input("Steel Metallic"), static_cast<float>(steel.metallic));
  evaluator.set_uniform(graph.input("Relief"), static_cast<float>(s.relief));
  evaluator.set_uniform(graph.input("Feature Scale"), static_cast<float>(s.feature_scale));
  evaluator.set_uniform(graph.input("Tone"), static_cast<float>(s.tone));
  evaluator.set_uniform(graph.input("Growth Exponent"), static_cast<float>(s.growth_exponent));
}

}  // namespace corrode
