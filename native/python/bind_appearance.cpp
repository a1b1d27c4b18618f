// corrode._native.noise_texture_fac: Blender's Noise Texture node at given points;
// corrode._native.evaluate_look: the look's node graph at given points (native/core/appearance).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "array_input.h"
#include "bindings.h"
#include "core/appearance/blender_noise.h"
#include "core/appearance/front_distance.h"
#include "core/appearance/look_graph.h"
#include "core/appearance/look_settings.h"
#include "core/appearance/rust_look.h"
#include "core/appearance/rust_state.h"
#include "core/util/errors.h"

namespace corrode::python {

namespace {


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

// The look graph (the embedded rust look, or `definition`) at `count` points. inputs: name ->
// a number or (3,) for every point, or (count,) / (count, 3) per point; unnamed inputs take their
// defaults. Returns output name -> float32 (count,) or (count, 3).
py::dict evaluate_look(const py::dict& inputs, std::size_t count, const std::optional<std::string>& definition) {
  std::optional<LookGraph> own;
  if (definition) own.emplace(*definition);
  const LookGraph& graph = own ? *own : rust_look_graph();
  LookEvaluator evaluator(graph);
  std::vector<std::vector<float>> planes;  // per point inputs, plane by plane
  for (const auto& [key, value] : inputs) {
    const std::string name = key.cast<std::string>();
    const std::size_t index = graph.input(name);
    const bool vector = graph.inputs()[index].kind == LookValueKind::Vector;
    FloatArray a = py::reinterpret_borrow<py::object>(value).cast<FloatArray>();
    const auto bad = [&] {
      return InvalidInput("input '" + name + "' must be a number" + (vector ? ", (3,)" : "") + " or (" +
                          std::to_string(count) + (vector ? ", 3)" : ",)") + " values");
    };
    for (py::ssize_t i = 0; i < a.size(); ++i)
      if (!std::isfinite(a.data()[i])) throw InvalidInput("input '" + name + "' has a non-finite value");
    if (a.ndim() == 0 || (vector && a.ndim() == 1 && a.shape(0) == 3 && count != 3)) {
      if (vector && a.size() != 3) throw bad();
      const float* v = a.data();
      evaluator.set_uniform(index, v[0], vector ? v[1] : 0.f, vector ? v[2] : 0.f);
      continue;
    }
    const int components = vector ? 3 : 1;
    if (static_cast<std::size_t>(a.shape(0)) != count || (vector ? a.ndim() != 2 || a.shape(1) != 3 : a.ndim() != 1))
      throw bad();
    const std::size_t first = planes.size();
    for (int c = 0; c < components; ++c) {
      planes.emplace_back(count);
      for (std::size_t i = 0; i < count; ++i) planes.back()[i] = a.data()[i * components + c];
    }
    evaluator.set_varying(index, planes[first].data(), vector ? planes[first + 1].data() : nullptr,
                          vector ? planes[first + 2].data() : nullptr);
  }
  std::vector<std::vector<float>> out(graph.outputs().size() * 3, std::vector<float>(count));
  for (std::size_t o = 0; o < graph.outputs().size(); ++o)
    evaluator.bind_output(o, out[3 * o].data(), out[3 * o + 1].data(), out[3 * o + 2].data());
  {
    py::gil_scoped_release release;
    evaluator.run(count);
  }
  py::dict result;
  for (std::size_t o = 0; o < graph.outputs().size(); ++o) {
    const bool vector = graph.outputs()[o].kind == LookValueKind::Vector;
    if (vector) {
      py::array_t<float> a({static_cast<py::ssize_t>(count), py::ssize_t{3}});
      float* d = a.mutable_data();
      for (std::size_t i = 0; i < count; ++i)
        for (int c = 0; c < 3; ++c) d[3 * i + c] = out[3 * o + c][i];
      result[py::str(graph.outputs()[o].name)] = a;
    } else {
      result[py::str(graph.outputs()[o].name)] = to_numpy(out[3 * o]);
    }
  }
  return result;
}

// The rust's own colour (core/appearance/rust_state.h) at each row: shares (N, 5) of the
// constituents, age_years, up (N,); as linear RGB (N, 3).
py::array_t<float> rust_colors(const FloatArray& shares, const FloatArray& age_years, const FloatArray& up,
                               double chloride) {
  if (shares.ndim() != 2 || shares.shape(1) != static_cast<py::ssize_t>(kConstituentCount))
    throw InvalidInput("shares must have shape (N, 5)");
  const auto n = shares.shape(0);
  if (age_years.ndim() != 1 || age_years.shape(0) != n || up.ndim() != 1 || up.shape(0) != n)
    throw InvalidInput("age_years and up must have one value per row of shares");
  py::array_t<float> out({n, py::ssize_t{3}});
  float* o = out.mutable_data();
  for (py::ssize_t i = 0; i < n; ++i) {
    PhaseShares s{};
    for (std::size_t c = 0; c < kConstituentCount; ++c) s[c] = shares.at(i, static_cast<py::ssize_t>(c));
    const LinearRgb c = rust_color(s, {age_years.at(i), up.at(i), chloride});
    o[3 * i] = static_cast<float>(c.r), o[3 * i + 1] = static_cast<float>(c.g), o[3 * i + 2] = static_cast<float>(c.b);
  }
  return out;
}

}  // namespace

void bind_appearance(py::module_& m) {
  m.attr("front_distance_cap") = kFrontDistanceCap;
  m.def("noise_texture_fac", &noise_texture_fac, py::arg("points"), py::arg("scale"), py::arg("detail"),
        py::arg("roughness"), py::arg("wrap_coordinates") = true,
        "Fac of Blender's Noise Texture node (3D, fBm, normalized, lacunarity 2, distortion 0) at each of "
        "points ((N, 3) float32/float64), as a float64 (N,) array. wrap_coordinates: repeat every 100000 "
        "like Blender 4.x (True) or not, like Blender 3.4 (False); the two agree while every octave's "
        "|point * scale * 2^octave| < 100000.");
  m.def(
      "steel_appearance",
      [](const std::string& name) {
        const SteelLook s = steel_look(steel_condition(name));
        return py::make_tuple(py::make_tuple(s.color.r, s.color.g, s.color.b), s.roughness, s.metallic);
      },
      py::arg("steel"), "Bare steel's ((r, g, b) linear base colour, roughness, metallic) by condition name.");
  m.def("rust_colors", &rust_colors, py::arg("shares"), py::arg("age_years"), py::arg("up"), py::arg("chloride") = 0.0,
        "The rust's own linear colour (N, 3) from constituent shares (N, 5), ages in years and normal . up.");
  m.def("evaluate_look", &evaluate_look, py::arg("inputs"), py::arg("count"), py::arg("definition") = py::none(),
        "The look's node graph (the embedded shaders/rust_look.json, or the JSON text `definition`) at "
        "`count` points: inputs name -> number, (3,), (count,) or (count, 3); returns name -> (count,) or "
        "(count, 3) float32.");
}

}  // namespace corrode::python
