// corrode._native.brdf_parameters: rust layers to BRDF parameters; corrode._native.noise_texture_fac:
// Blender's Noise Texture node at given points (native/core/appearance).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cmath>
#include <string>

#include "array_input.h"
#include "bindings.h"
#include "core/appearance/blender_noise.h"
#include "core/appearance/rust_brdf.h"
#include "core/util/errors.h"

namespace corrode::python {

namespace {

using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;

py::dict brdf_parameters(const py::dict& layers, std::size_t vertex_count, double metal_roughness,
                         double rust_roughness_factor, double rust_porosity, double optical_density) {
  // Keep the converted arrays alive while the spans point into them.
  std::vector<FloatArray> kept;
  const auto layer = [&](const std::string& name) -> std::span<const float> {
    if (!layers.contains(name)) return {};
    FloatArray a = layers[py::str(name)].cast<FloatArray>();
    if (a.ndim() != 1) throw InvalidInput("layer '" + name + "' must be one-dimensional");
    kept.push_back(a);
    return {a.data(), static_cast<std::size_t>(a.shape(0))};
  };
  RustLayers view;
  for (std::size_t c = 0; c < kConstituentCount; ++c) view.constituent[c] = layer(std::string(kConstituentNames[c]));
  view.deposit = layer("deposit");
  view.pit = layer("pit");
  view.crack = layer("crack");
  AppearanceSettings settings{metal_roughness, rust_roughness_factor, rust_porosity, optical_density};
  BrdfParameters p;
  {
    py::gil_scoped_release release;
    p = layers_to_brdf(view, vertex_count, settings);
  }
  py::dict out;
  py::array_t<float> color({static_cast<py::ssize_t>(vertex_count), py::ssize_t{3}});
  std::copy(p.color.begin(), p.color.end(), color.mutable_data());
  out["color"] = color;
  out["roughness"] = to_numpy(p.roughness);
  out["metallic"] = to_numpy(p.metallic);
  out["porosity"] = to_numpy(p.porosity);
  return out;
}

// The node's Fac at each row of points ((N, 3) float32/float64), as float64 (N,).
py::array_t<double> noise_texture_fac(const py::array& points, double scale, double detail, double roughness,
                                      bool wrap_coordinates) {
  const std::vector<Vec3> positions = positions_from_array(points, "points");
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const Vec3& p = positions[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw InvalidInput("points: row " + std::to_string(i) + " is not finite");
  }
  if (!std::isfinite(scale)) throw InvalidInput("scale must be finite, got " + std::to_string(scale));
  if (!(detail >= 0.0 && detail <= 15.0)) throw InvalidInput("detail must be in [0, 15], got " + std::to_string(detail));
  if (!(roughness >= 0.0 && roughness <= 1.0))
    throw InvalidInput("roughness must be in [0, 1], got " + std::to_string(roughness));
  const NoiseTextureSettings settings{scale, detail, roughness, wrap_coordinates};
  py::array_t<double> out(static_cast<py::ssize_t>(positions.size()));
  double* values = out.mutable_data();
  {
    py::gil_scoped_release release;
    for (std::size_t i = 0; i < positions.size(); ++i) values[i] = noise_texture_fac(positions[i], settings);
  }
  return out;
}

}  // namespace

void bind_appearance(py::module_& m) {
  m.def("brdf_parameters", &brdf_parameters, py::arg("layers"), py::arg("vertex_count"),
        py::arg("metal_roughness"), py::arg("rust_roughness_factor"), py::arg("rust_porosity"),
        py::arg("optical_density"), "Rust layers to BRDF parameters (see corrode.sim.brdf_parameters).");
  m.def("noise_texture_fac", &noise_texture_fac, py::arg("points"), py::arg("scale"), py::arg("detail"),
        py::arg("roughness"), py::arg("wrap_coordinates") = true,
        "Fac of Blender's Noise Texture node (3D, fBm, normalized, lacunarity 2, distortion 0) at each of "
        "points ((N, 3) float32/float64), as a float64 (N,) array. wrap_coordinates: repeat every 100000 "
        "like Blender 4.x (True) or not, like Blender 3.4 (False); the two agree while every octave's "
        "|point * scale * 2^octave| < 100000.");
}

}  // namespace corrode::python
