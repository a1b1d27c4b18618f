// corrode._native.bake_layers_exr: per-vertex layers into a multi-channel OpenEXR;
// corrode._native.bake_pbr: the whole bake of docs/baking.md (see corrode.sim.bake_maps).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

#include "array_input.h"
#include "bindings.h"
#include "look_input.h"
#include "call_context.h"
#include "core/bake/exr_writer.h"
#include "core/bake/layer_bake.h"
#include "core/bake/pbr_bake.h"
#include "core/util/errors.h"

namespace corrode::python {

namespace {


py::dict bake_layers_exr(const py::array& vertices, const py::array& triangles, const FloatArray& uvs,
                         const std::vector<std::pair<std::string, FloatArray>>& layers, int width, int height,
                         int margin, const std::string& path, int threads, const py::object& progress_callback) {
  SurfaceMesh mesh = mesh_from_arrays(vertices, triangles, "mesh");
  if (uvs.ndim() != 3 || uvs.shape(0) != static_cast<py::ssize_t>(mesh.triangle_count()) || uvs.shape(1) != 3 ||
      uvs.shape(2) != 2)
    throw InvalidInput("uvs must have shape (M, 3, 2), one (u, v) per triangle corner");
  std::vector<NamedField> fields;
  for (const auto& [name, values] : layers) {
    if (values.ndim() != 1 || values.shape(0) != static_cast<py::ssize_t>(mesh.vertex_count()))
      throw InvalidInput("layer '" + name + "' must have one value per vertex");
    fields.push_back({name, {values.data(), static_cast<std::size_t>(values.shape(0))}});
  }
  LayerBakeSettings settings{width, height, margin};
  const std::span<const float> uv_span(uvs.data(), static_cast<std::size_t>(uvs.size()));
  Progress progress = make_progress(progress_callback);
  run_released(threads, [&] {
    const TexelImage image = bake_layers(mesh, uv_span, fields, settings, progress);
    write_exr(path, image);
    return 0;
  });
  py::dict out;
  out["path"] = path;
  out["width"] = width;
  out["height"] = height;
  return out;
}


using LayerList = std::vector<std::pair<std::string, FloatArray>>;

// Per-corner data of shape (M, 3, k), or an empty span for None.
std::span<const float> corner_array(const std::optional<FloatArray>& array, std::size_t triangles, py::ssize_t k,
                                    const std::string& name) {
  if (!array) return {};
  if (array->ndim() != 3 || array->shape(0) != static_cast<py::ssize_t>(triangles) || array->shape(1) != 3 ||
      array->shape(2) != k)
    throw InvalidInput(name + " must have shape (M, 3, " + std::to_string(k) + "), one entry per triangle corner");
  return {array->data(), static_cast<std::size_t>(array->size())};
}

py::dict bake_pbr(const py::array& vertices, const py::array& triangles, const FloatArray& uvs,
                  const LayerList& vertex_layers, const LayerList& texel_layers,
                  const std::optional<FloatArray>& corner_normals, const std::optional<FloatArray>& corner_tangents,
                  int width, int height, int margin, const py::dict& look, const std::string& directory,
                  const std::string& name, bool exr, bool png, const std::vector<std::string>& presets, int threads,
                  const py::object& progress_callback) {
  SurfaceMesh mesh = mesh_from_arrays(vertices, triangles, "mesh");
  const std::size_t m = mesh.triangle_count();
  if (uvs.ndim() != 3 || uvs.shape(0) != static_cast<py::ssize_t>(m) || uvs.shape(1) != 3 || uvs.shape(2) != 2)
    throw InvalidInput("uvs must have shape (M, 3, 2), one (u, v) per triangle corner");
  PbrBakeRequest request;
  for (const auto& [layer, values] : vertex_layers) {
    if (values.ndim() != 1 || values.shape(0) != static_cast<py::ssize_t>(mesh.vertex_count()))
      throw InvalidInput("layer '" + layer + "' must have one value per vertex");
    request.vertex_layers.push_back({layer, {values.data(), static_cast<std::size_t>(values.shape(0))}});
  }
  for (const auto& [layer, values] : texel_layers) {
    if (values.ndim() != 2) throw InvalidInput("texel layer '" + layer + "' must be a 2D (height, width) map");
    request.texel_layers.push_back({layer, static_cast<int>(values.shape(1)), static_cast<int>(values.shape(0)),
                                    {values.data(), static_cast<std::size_t>(values.size())}});
  }
  request.corner_normals = corner_array(corner_normals, m, 3, "corner_normals");
  request.corner_tangents = corner_array(corner_tangents, m, 4, "corner_tangents");
  request.width = width;
  request.height = height;
  request.margin = margin;
  request.look = look_from(look);
  request.directory = directory;
  request.name = name;
  request.exr = exr;
  request.png = png;
  for (const std::string& p : presets) request.presets.push_back(packing_preset_named(p));
  const std::span<const float> uv_span(uvs.data(), static_cast<std::size_t>(uvs.size()));
  Progress progress = make_progress(progress_callback);
  const PbrBakeResult result = run_released(threads, [&] { return bake_pbr(mesh, uv_span, request, progress); });
  py::list files;
  for (const BakedFile& f : result.files) files.append(py::make_tuple(f.kind, f.format, f.path, f.channels));
  py::dict seconds;
  for (const BakeStage& s : result.stages) seconds[py::str(s.name)] = s.seconds;
  py::dict out;
  out["files"] = files;
  out["height_range"] = py::make_tuple(result.height_min, result.height_max);
  out["covered_texels"] = result.covered_texels;
  out["rust_texels"] = result.rust_texels;
  out["look"] = look_dict(request.look);
  out["seconds"] = seconds;
  return out;
}

}  // namespace

void bind_bake(py::module_& m) {
  m.def("bake_layers_exr", &bake_layers_exr, py::arg("vertices"), py::arg("triangles"), py::arg("uvs"),
        py::arg("layers"), py::arg("width"), py::arg("height"), py::arg("margin"), py::arg("path"),
        py::arg("threads"), py::arg("progress"), "Bake per-vertex layers into one OpenEXR (see corrode.sim.bake_maps).");
  m.def("bake_pbr", &bake_pbr, py::arg("vertices"), py::arg("triangles"), py::arg("uvs"), py::arg("vertex_layers"),
        py::arg("texel_layers"), py::arg("corner_normals"), py::arg("corner_tangents"), py::arg("width"),
        py::arg("height"), py::arg("margin"), py::arg("look"), py::arg("directory"), py::arg("name"), py::arg("exr"),
        py::arg("png"), py::arg("presets"), py::arg("threads"), py::arg("progress"),
        "The whole bake of docs/baking.md: layers EXR, PBR maps, presets, report (see corrode.sim.bake_maps).");
  m.def("look_defaults", [] { return look_dict(LookSettings{}); }, "The look's default settings.");
}

}  // namespace corrode::python
