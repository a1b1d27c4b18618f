#include "core/appearance/rust_brdf.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "core/appearance/conductor_fresnel.h"
#include "core/util/errors.h"

namespace corrode {

namespace {

// layer_opacity for one optical density, its normalising denominator worked out once.
class OpacityCurve {
 public:
  explicit OpacityCurve(double optical_density)
      : optical_density_(optical_density), full_(-std::expm1(-optical_density)) {}
  double operator()(double density) const {
    const double d = std::clamp(density, 0.0, 1.0);
    if (d == 0) return 0;  // bare metal, most texels of a bake: no expm1 to pay
    return -std::expm1(-optical_density_ * d) / full_;
  }

 private:
  double optical_density_, full_;
};

}  // namespace

double layer_opacity(double density, double optical_density) { return OpacityCurve(optical_density)(density); }

namespace {

void check_layer(std::span<const float> values, std::size_t n, const std::string& name) {
  if (values.empty()) return;
  if (values.size() != n)
    throw InvalidInput("layer '" + name + "' has " + std::to_string(values.size()) + " values for " +
                       std::to_string(n) + " vertices");
  for (std::size_t v = 0; v < n; ++v)
    if (!std::isfinite(values[v])) throw InvalidInput("layer '" + name + "' has a non-finite value at vertex " + std::to_string(v));
}

void check_settings(const AppearanceSettings& s) {
  const auto in = [](double x, double lo, double hi) { return std::isfinite(x) && x >= lo && x <= hi; };
  if (!in(s.metal_roughness, 0, 1)) throw InvalidInput("metal_roughness must be in [0, 1]");
  if (!in(s.rust_roughness_factor, 0, 100)) throw InvalidInput("rust_roughness_factor must be in [0, 100]");
  if (!in(s.rust_porosity, 0, 1)) throw InvalidInput("rust_porosity must be in [0, 1]");
  if (!in(s.optical_density, 1e-3, 100)) throw InvalidInput("optical_density must be in [0.001, 100]");
}

double at(std::span<const float> values, std::size_t v) {
  return values.empty() ? 0.0 : std::clamp(static_cast<double>(values[v]), 0.0, 1.0);
}

}  // namespace

BrdfParameters layers_to_brdf(const RustLayers& layers, std::size_t n, const AppearanceSettings& s) {
  check_settings(s);
  for (std::size_t c = 0; c < kConstituentCount; ++c)
    check_layer(layers.constituent[c], n, std::string(kConstituentNames[c]));
  check_layer(layers.deposit, n, "deposit");
  check_layer(layers.pit, n, "pit");
  check_layer(layers.crack, n, "crack");

  const LinearRgb metal = iron_f0();
  const double rust_roughness = std::min(1.0, s.metal_roughness * s.rust_roughness_factor);
  const LinearRgb bottom = constituent_color(Constituent::Magnetite);
  const LinearRgb deposit = deposit_color();
  const OpacityCurve opacity(s.optical_density);
  std::array<LinearRgb, kConstituentCount> colors;
  for (std::size_t c = 0; c < kConstituentCount; ++c) colors[c] = constituent_color(static_cast<Constituent>(c));
  BrdfParameters out;
  out.color.resize(3 * n);
  out.roughness.resize(n);
  out.metallic.resize(n);
  out.porosity.resize(n);
  for (std::size_t v = 0; v < n; ++v) {
    // Oxide: colour by constituent fractions, density their sum.
    double density = 0;
    LinearRgb oxide{};
    for (std::size_t c = 0; c < kConstituentCount; ++c) {
      const double f = at(layers.constituent[c], v);
      density += f;
      oxide = oxide + colors[c] * f;
    }
    if (density > 0) oxide = oxide * (1.0 / density);
    const double a_oxide = opacity(density);
    LinearRgb color = mix(metal, oxide, a_oxide);
    double metallic = 1.0 - a_oxide;
    double roughness = s.metal_roughness + (rust_roughness - s.metal_roughness) * a_oxide;
    double porosity = s.rust_porosity * a_oxide;
    // Deposit over the oxide: a rough, porous, whitish scale.
    const double a_deposit = opacity(at(layers.deposit, v));
    color = mix(color, deposit, a_deposit);
    metallic *= 1.0 - a_deposit;
    roughness += (rust_roughness - roughness) * a_deposit;
    porosity += (s.rust_porosity - porosity) * a_deposit;
    // Pit and crack bottoms hold black magnetite (their hematite rims are drawn by the
    // material's procedural boundary detail, seed 000 sect. 6).
    const double a_bottom = opacity(std::max(at(layers.pit, v), at(layers.crack, v)));
    color = mix(color, bottom, a_bottom);
    metallic *= 1.0 - a_bottom;
    roughness += (rust_roughness - roughness) * a_bottom;
    porosity += (s.rust_porosity - porosity) * a_bottom;

    out.color[3 * v] = static_cast<float>(color.r);
    out.color[3 * v + 1] = static_cast<float>(color.g);
    out.color[3 * v + 2] = static_cast<float>(color.b);
    out.metallic[v] = static_cast<float>(metallic);
    out.roughness[v] = static_cast<float>(roughness);
    out.porosity[v] = static_cast<float>(porosity);
  }
  return out;
}

}  // namespace corrode
