// corrode._native.simulate_seawater: the seawater model of seed 000 (see corrode.sim.simulate_seawater).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <tuple>
#include <vector>

#include "array_input.h"
#include "bindings.h"
#include "call_context.h"
#include "core/seawater/simulation/seawater_simulation.h"
#include "core/util/errors.h"

namespace corrode::python {

namespace {

using CurrentTuple = std::tuple<double, double, double, double, double>;  // dx, dy, dz, I, spread

py::dict simulate_seawater(const py::array& vertices, const py::array& triangles, const py::dict& options,
                           const std::vector<CurrentTuple>& currents,
                           const std::vector<MeshPair>& occluders,
                           const std::vector<std::vector<double>>& weights, int threads,
                           const py::object& progress_callback, const py::object& uvs) {
  SurfaceMesh mesh = mesh_from_arrays(vertices, triangles, "mesh");
  const std::vector<SurfaceMesh> occluder_meshes = meshes_from_pairs(occluders, "occluder");
  SeawaterSettings s;
  const auto get = [&](const char* key, auto& target) {
    if (options.contains(key)) target = options[key].cast<std::decay_t<decltype(target)>>();
  };
  get("iterations", s.iterations);
  get("years", s.years);
  get("map_resolution", s.map_resolution);
  FloatArray uv_values;
  if (!uvs.is_none()) {
    uv_values = float_array(uvs, "uvs");
    if (static_cast<std::size_t>(uv_values.size()) != mesh.triangle_count() * 6)
      throw InvalidInput("uvs must hold one (u, v) per triangle corner: " + std::to_string(mesh.triangle_count() * 6) +
                         " floats, got " + std::to_string(uv_values.size()));
    s.uvs = {uv_values.data(), static_cast<std::size_t>(uv_values.size())};
  }
  get("seed", s.seed);
  get("steps_per_current", s.steps_per_current);
  get("steady_current", s.steady_current);
  get("seed_count", s.seed_count);
  get("seed_quantile", s.seed_quantile);
  get("spacing", s.spacing);
  get("feedback_strength", s.feedback_strength);
  get("feedback_radius", s.feedback_radius);
  get("blister_scale", s.blister_scale);
  get("T1", s.T1);
  get("T2", s.T2);
  get("T3", s.T3);
  get("m", s.m);
  get("L1", s.L1);
  get("crack_lifespan", s.crack_lifespan);
  get("seeds_by_position", s.seeds_by_position);
  get("seed_cell_spacings", s.seed_cell_spacings);
  get("trigger_deviations", s.trigger_deviations);
  get("pit_trigger_deviations", s.pit_trigger_deviations);
  get("crack_trigger_deviations", s.crack_trigger_deviations);
  get("max_accessibility", s.fields.max_accessibility);
  get("salt_scale", s.fields.salt_scale);
  get("curvature_radius", s.fields.curvature_radius);
  get("accessibility_rays", s.fields.accessibility_rays);
  get("current_samples", s.fields.current_samples);
  get("share_rays", s.fields.share_rays);
  if (options.contains("up")) {
    const auto up = options["up"].cast<std::tuple<double, double, double>>();
    s.fields.up = {std::get<0>(up), std::get<1>(up), std::get<2>(up)};
  }
  for (const auto& [dx, dy, dz, intensity, spread] : currents) s.fields.currents.push_back(Current{{dx, dy, dz}, intensity, spread});
  if (!weights.empty()) {
    if (weights.size() != kRustTypeCount) throw InvalidInput("weights must have 6 rows");
    for (std::size_t t = 0; t < kRustTypeCount; ++t) {
      if (weights[t].size() != kFactorCount) throw InvalidInput("each weight row must have 6 factors");
      for (std::size_t k = 0; k < kFactorCount; ++k) s.weights[t][k] = weights[t][k];
    }
  }

  Progress progress = make_progress(progress_callback);
  SeawaterResult r = run_released(threads, [&] { return simulate_seawater(mesh, occluder_meshes, s, progress); });
  py::dict out;
  for (std::size_t t = 0; t < kRustTypeCount; ++t)
    out[py::str(std::string(kRustTypeNames[t]))] = to_numpy(r.layer[t]);
  out["blister_height"] = to_numpy(r.blister_height);
  out["age"] = to_numpy(r.age);
  out["loss"] = to_numpy(r.loss);
  out["color"] = color_array(r.look.color);
  out["thickness"] = to_numpy(r.look.thickness);
  out["front"] = to_numpy(r.look.front);
  if (!r.maps.channels.empty()) out["maps"] = texel_maps_dict(r.maps);
  const auto steps = static_cast<py::ssize_t>(r.history.size());
  py::array_t<std::int64_t> living(steps), torpid(steps), buds(steps), current(steps);
  py::array_t<std::int64_t> rusted({steps, static_cast<py::ssize_t>(kRustTypeCount)});
  for (py::ssize_t i = 0; i < steps; ++i) {
    const SeawaterStep& row = r.history[static_cast<std::size_t>(i)];
    living.mutable_at(i) = static_cast<std::int64_t>(row.living_apices);
    torpid.mutable_at(i) = static_cast<std::int64_t>(row.torpid_apices);
    buds.mutable_at(i) = static_cast<std::int64_t>(row.buds);
    current.mutable_at(i) = row.current;
    for (std::size_t t = 0; t < kRustTypeCount; ++t)
      rusted.mutable_at(i, static_cast<py::ssize_t>(t)) = static_cast<std::int64_t>(row.rusted[t]);
  }
  py::dict history;
  history["living_apices"] = living;
  history["torpid_apices"] = torpid;
  history["buds"] = buds;
  history["rusted_nodes"] = rusted;
  history["current"] = current;
  history["nodes"] = r.graph_nodes;  // the denominator of coverage
  out["history"] = history;
  out["graph_nodes"] = r.graph_nodes;
  out["spacing"] = r.spacing;
  return out;
}

}  // namespace

void bind_seawater(py::module_& m) {
  m.def("simulate_seawater", &simulate_seawater, py::arg("vertices"), py::arg("triangles"), py::arg("options"),
        py::arg("currents"), py::arg("occluders"), py::arg("weights"), py::arg("threads"), py::arg("progress"),
        py::arg("uvs") = py::none(),
        "The seawater model of seed 000 (see corrode.sim.simulate_seawater).");
}

}  // namespace corrode::python
