// corrode._native.compute_fields and .tendencies: the environment fields of seed 000 sect. 4.1.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <tuple>
#include <vector>

#include "array_input.h"
#include "bindings.h"
#include "call_context.h"
#include "core/fields/environment_fields.h"
#include "core/seawater/tendency.h"
#include "core/util/errors.h"

namespace corrode::python {

namespace {

using CurrentTuple = std::tuple<double, double, double, double, double>;  // dx, dy, dz, I, spread

py::dict fields_to_dict(const EnvironmentFields& fields) {
  py::dict out;
  out["curvature_max"] = to_numpy(fields.curvature_max);
  out["curvature_gaussian"] = to_numpy(fields.curvature_gaussian);
  out["curvature_mean"] = to_numpy(fields.curvature_mean);
  out["accessibility"] = to_numpy(fields.accessibility);
  out["orientation"] = to_numpy(fields.orientation);
  const auto n = static_cast<py::ssize_t>(fields.orientation.size());
  py::array_t<float> current({static_cast<py::ssize_t>(fields.current.size()), n});
  for (std::size_t k = 0; k < fields.current.size(); ++k)
    std::copy(fields.current[k].begin(), fields.current[k].end(),
              current.mutable_data() + static_cast<py::ssize_t>(k) * n);
  out["current"] = current;
  out["salt"] = to_numpy(fields.salt);
  return out;
}

py::dict compute_fields(const py::array& vertices, const py::array& triangles, std::tuple<double, double, double> up,
                        const std::vector<CurrentTuple>& currents, double salt_scale, std::uint64_t seed,
                        const std::vector<MeshPair>& occluders, double curvature_radius,
                        double max_accessibility, int accessibility_rays, int current_samples, int threads,
                        const py::object& progress_callback, bool share_rays) {
  SurfaceMesh mesh = mesh_from_arrays(vertices, triangles, "mesh");
  const std::vector<SurfaceMesh> occluder_meshes = meshes_from_pairs(occluders, "occluder");
  FieldSettings settings;
  settings.up = {std::get<0>(up), std::get<1>(up), std::get<2>(up)};
  for (const auto& [dx, dy, dz, intensity, spread] : currents)
    settings.currents.push_back(Current{{dx, dy, dz}, intensity, spread});
  settings.salt_scale = salt_scale;
  settings.seed = seed;
  settings.curvature_radius = curvature_radius;
  settings.max_accessibility = max_accessibility;
  settings.accessibility_rays = accessibility_rays;
  settings.current_samples = current_samples;
  settings.share_rays = share_rays;

  Progress progress = make_progress(progress_callback);
  EnvironmentFields fields = run_released(threads, [&] {
    return compute_environment_fields(mesh, occluder_meshes, settings, progress);
  });
  py::dict out = fields_to_dict(fields);
  out["_max_accessibility"] = fields.max_accessibility;
  out["_salt_scale"] = fields.salt_scale;
  return out;
}

VertexRow float_vector(const py::array_t<float, py::array::c_style | py::array::forcecast>& a,
                       const char* name, py::ssize_t n) {
  if (a.ndim() != 1 || a.shape(0) != n) throw InvalidInput(std::string("field '") + name + "' has the wrong shape");
  return {a.data(), a.data() + n};
}

py::dict tendencies(const py::dict& fields, const std::vector<std::vector<double>>& weights, std::size_t current_row) {
  EnvironmentFields f;
  const auto get = [&](const char* name) -> py::array_t<float, py::array::c_style | py::array::forcecast> {
    if (!fields.contains(name)) throw InvalidInput(std::string("fields has no '") + name + "'");
    return fields[name].cast<py::array_t<float, py::array::c_style | py::array::forcecast>>();
  };
  const auto orientation = get("orientation");
  if (orientation.ndim() != 1) throw InvalidInput("field 'orientation' must be one-dimensional");
  const py::ssize_t n = orientation.shape(0);
  f.orientation = float_vector(orientation, "orientation", n);
  f.curvature_max = float_vector(get("curvature_max"), "curvature_max", n);
  f.curvature_gaussian = float_vector(get("curvature_gaussian"), "curvature_gaussian", n);
  f.accessibility = float_vector(get("accessibility"), "accessibility", n);
  f.salt = float_vector(get("salt"), "salt", n);
  if (fields.contains("current")) {
    const auto current = get("current");
    if (current.ndim() != 2 || current.shape(1) != n) throw InvalidInput("field 'current' must have shape (k, N)");
    for (py::ssize_t k = 0; k < current.shape(0); ++k)
      f.current.emplace_back(current.data() + k * n, current.data() + (k + 1) * n);
  }
  TendencyWeights w = table2_weights();
  if (!weights.empty()) {
    if (weights.size() != kRustTypeCount) throw InvalidInput("weights must have 6 rows (one per rust type)");
    for (std::size_t t = 0; t < kRustTypeCount; ++t) {
      if (weights[t].size() != kFactorCount) throw InvalidInput("each weight row must have 6 factors");
      for (std::size_t k = 0; k < kFactorCount; ++k) w[t][k] = weights[t][k];
    }
  }
  const auto result = tendencies(f, current_row, w);
  py::dict out;
  for (std::size_t t = 0; t < kRustTypeCount; ++t)
    out[py::str(kRustTypeNames[t].data(), kRustTypeNames[t].size())] = to_numpy(result[t]);
  return out;
}

}  // namespace

void bind_fields(py::module_& m) {
  m.def("compute_fields", &compute_fields, py::arg("vertices"), py::arg("triangles"), py::arg("up"),
        py::arg("currents"), py::arg("salt_scale"), py::arg("seed"), py::arg("occluders"),
        py::arg("curvature_radius"), py::arg("max_accessibility"), py::arg("accessibility_rays"),
        py::arg("current_samples"), py::arg("threads"), py::arg("progress"), py::arg("share_rays") = true,
        "Environment fields of seed 000 sect. 4.1 (see corrode.sim.compute_fields).");
  m.def("tendencies", &tendencies, py::arg("fields"), py::arg("weights"), py::arg("current_row"),
        "Tendency distributions of seed 000 sect. 4.1 (see corrode.sim.tendencies).");
  py::list table;
  for (const auto& row : table2_weights()) table.append(py::cast(std::vector<double>(row.begin(), row.end())));
  m.attr("TABLE2_WEIGHTS") = table;
  py::list names;
  for (auto name : kRustTypeNames) names.append(py::str(name.data(), name.size()));
  m.attr("RUST_TYPES") = py::tuple(names);
}

}  // namespace corrode::python
