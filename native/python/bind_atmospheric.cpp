// corrode._native.simulate_atmospheric and the corrosivity laws: the atmospheric model of seed 001
// (see corrode.sim.simulate_atmospheric and corrode.sim.expected_loss).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <vector>

#include "array_input.h"
#include "bindings.h"
#include "call_context.h"
#include "core/atmospheric/law/corrosion_law.h"
#include "core/atmospheric/simulation/atmospheric_simulation.h"
#include "core/atmospheric/starting/galvanic_series.h"
#include "core/util/errors.h"
#include "core/util/release_storage.h"

namespace corrode::python {

namespace {

using PartnerTuple = std::tuple<py::array, py::array, double>;  // vertices, triangles, nobility

// ("named", name) | ("power", k, n) | ("iso9224", first_year_um, b): the three sources of w(t)
// (seed 001 Table 3, a user's own power law, ISO 9224 with an ISO 9223 rate).
CorrosionLaw law_from_tuple(const py::tuple& law) {
  const auto fail = [] {
    return InvalidInput("law must be (\"named\", name), (\"power\", k, n) or (\"iso9224\", first_year_um, b)");
  };
  if (law.size() < 2 || !py::isinstance<py::str>(law[0])) throw fail();
  const auto form = law[0].cast<std::string>();
  const auto real = [&](std::size_t i) {
    if (!py::isinstance<py::float_>(law[i]) && !py::isinstance<py::int_>(law[i])) throw fail();
    return law[i].cast<double>();
  };
  if (form == "named" && law.size() == 2 && py::isinstance<py::str>(law[1]))
    return CorrosionLaw::named(law[1].cast<std::string>());
  if (form == "power" && law.size() == 3) return CorrosionLaw::power(real(1), real(2));
  if (form == "iso9224" && law.size() == 3) return CorrosionLaw::iso9224(real(1), real(2));
  throw fail();
}

// A per-vertex mask (k_str or k_gr of seed 001 sect. 3.1); None means "1 everywhere".
std::vector<float> vertex_mask(const py::object& values, std::size_t vertex_count, const char* name) {
  if (values.is_none()) return {};
  const FloatArray array = float_array(values, name);
  if (array.ndim() != 1 || static_cast<std::size_t>(array.shape(0)) != vertex_count)
    throw InvalidInput(std::string(name) + " must have one value per vertex (" + std::to_string(vertex_count) + ")");
  return {array.data(), array.data() + array.shape(0)};
}

AtmosphericSettings settings_from(const py::dict& options, const py::tuple& law) {
  AtmosphericSettings s;
  const auto get = [&](const char* key, auto& target) {
    if (!options.contains(key)) return;
    try {
      target = options[key].cast<std::decay_t<decltype(target)>>();
    } catch (const py::cast_error&) {
      throw InvalidInput(std::string("option '") + key + "' has the wrong type");
    }
  };
  s.law = law_from_tuple(law);
  get("years", s.years);
  get("thickness", s.thickness);
  get("start_points", s.start_points);
  get("add_start_points", s.add_start_points);
  get("pitting", s.pitting);
  get("pitting_factor", s.pitting_factor);
  get("pit_share", s.pit_share);
  get("resolution", s.resolution);
  get("time_step", s.time_step);
  get("delta_spread", s.delta_spread);
  get("k_ext", s.k_ext);
  get("nobility", s.galvanic.nobility);
  get("contact_tolerance", s.galvanic.tolerance);
  get("max_galvanic_factor", s.galvanic.max_factor);
  get("aeration", s.differential_aeration);
  get("aeration_distance", s.aeration.distance);
  get("aeration_jump", s.aeration.jump);
  get("aeration_rays", s.aeration.rays);
  get("seed", s.seed);
  return s;
}

py::dict report_dict(const AtmosphericReport& r) {
  py::dict out;
  out["target_mass_g"] = r.target_mass_g;
  out["lost_mass_g"] = r.lost_mass_g;
  out["area_m2"] = r.area_m2;
  out["corroded_area_m2"] = r.corroded_area_m2;
  out["hole_area_m2"] = r.hole_area_m2;
  out["galvanic_factor"] = r.galvanic_factor;
  out["is_protected"] = r.is_protected;
  out["start_points"] = r.start_points;
  out["initial_start_points"] = r.initial_start_points;
  out["holes"] = r.holes;
  out["steps"] = r.steps;
  out["texels"] = r.texels;
  out["seam_links"] = r.seam_links;
  out["overlapping_texels"] = r.overlapping_texels;
  out["contact_faces"] = r.contact_faces;
  out["aeration_faces"] = r.aeration_faces;
  out["max_loss_m"] = r.max_loss_m;
  out["mean_loss_m"] = r.mean_loss_m;
  out["exhausted"] = r.exhausted;
  out["law"] = r.law;
  return out;
}

py::dict simulate(const py::array& vertices, const py::array& triangles, const py::object& uv_values,
                  const py::dict& options, const py::tuple& law, const py::object& scratch,
                  const py::object& grease, const std::vector<PartnerTuple>& partners,
                  const std::vector<MeshPair>& occluders, int threads, const py::object& progress_callback,
                  const py::object& wetness) {
  SurfaceMesh mesh = mesh_from_arrays(vertices, triangles, "mesh");
  const FloatArray uvs = float_array(uv_values, "uvs");
  if (static_cast<std::size_t>(uvs.size()) != mesh.triangle_count() * 6)
    throw InvalidInput("uvs must hold one (u, v) per triangle corner: " + std::to_string(mesh.triangle_count() * 6) +
                       " floats, got " + std::to_string(uvs.size()));
  AtmosphericSettings s = settings_from(options, law);
  s.scratch = vertex_mask(scratch, mesh.vertex_count(), "scratch");
  s.grease = vertex_mask(grease, mesh.vertex_count(), "grease");
  s.wetness = vertex_mask(wetness, mesh.vertex_count(), "wetness");
  std::vector<GalvanicPartner> partner_list;
  partner_list.reserve(partners.size());
  for (std::size_t i = 0; i < partners.size(); ++i) {
    const auto& [pv, pt, nobility] = partners[i];
    partner_list.push_back({mesh_from_arrays(pv, pt, "partner " + std::to_string(i)), nobility});
  }
  const std::vector<SurfaceMesh> occluder_meshes = meshes_from_pairs(occluders, "occluder");
  const std::span<const float> uv_span(uvs.data(), static_cast<std::size_t>(uvs.size()));

  Progress progress = make_progress(progress_callback);
  AtmosphericResult r = run_released(
      threads, [&] { return simulate_atmospheric(mesh, uv_span, partner_list, occluder_meshes, s, progress); });
  py::dict vertex;
  for (std::size_t i = 0; i < r.vertex_names.size() && i < r.vertex_values.size(); ++i)
    vertex[py::str(r.vertex_names[i])] = to_numpy(r.vertex_values[i]);
  py::dict out;
  out["maps"] = texel_maps_dict(r.maps);
  out["vertex"] = vertex;
  out["report"] = report_dict(r.report);
  return out;
}

py::list series_names() {
  py::list out;
  for (const std::string_view name : galvanic_series()) out.append(py::str(name.data(), name.size()));
  return out;
}

}  // namespace

void bind_atmospheric(py::module_& m) {
  m.def("simulate_atmospheric", &simulate, py::arg("vertices"), py::arg("triangles"), py::arg("uvs"),
        py::arg("options"), py::arg("law"), py::arg("scratch"), py::arg("grease"), py::arg("partners"),
        py::arg("occluders"), py::arg("threads"), py::arg("progress"), py::arg("wetness") = py::none(),
        "The atmospheric model of seed 001 (see corrode.sim.simulate_atmospheric).");
  m.def(
      "corrosion_law_mass", [](const py::tuple& law, double years) { return law_from_tuple(law).mass_per_area(years); },
      py::arg("law"), py::arg("years"), "Mass lost per area after `years`, g/m^2.");
  m.def(
      "corrosion_law_years",
      [](const py::tuple& law, double grams) { return law_from_tuple(law).years_for_mass(grams); }, py::arg("law"),
      py::arg("grams_per_m2"), "Years at which the law has removed `grams_per_m2`.");
  m.def(
      "corrosion_law_describe", [](const py::tuple& law) { return law_from_tuple(law).describe(); }, py::arg("law"),
      "The law in words, e.g. 'w = 274.6 t^0.516 g/m^2'.");
  m.def("dose_response_um_per_year", &CorrosionLaw::dose_response_um_per_year, py::arg("temperature"),
        py::arg("humidity"), py::arg("so2"), py::arg("chloride"),
        "ISO 9223 dose-response: first-year rate of carbon steel, micrometres per year.");
  m.def("galvanic_series", &series_names, "Metal names, least noble first (nobility = index).");
  m.def(
      "metal_nobility", [](const std::string& name) { return metal_nobility(name); }, py::arg("name"),
      "Position of a metal in the galvanic series.");
}

}  // namespace corrode::python
