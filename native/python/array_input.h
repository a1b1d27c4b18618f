// Turning numpy arrays into core types. Only the shapes and dtypes corrode.sim documents are
// accepted (float32/float64 positions, int32/int64 indices, C-contiguous); anything else is a
// ValueError naming the argument, never a silent copy or a crash.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <span>
#include <string>
#include <tuple>
#include <vector>

#include "core/bake/texel_image.h"
#include "core/mesh/surface_mesh.h"

namespace corrode::python {

namespace py = pybind11;

// (N, 3) float32 or float64 -> positions.
std::vector<Vec3> positions_from_array(const py::array& array, const std::string& name);
// (M, 3) int32 or int64 -> triangles; negative or too large indices are refused here.
std::vector<Triangle> triangles_from_array(const py::array& array, const std::string& name);
// Both, then SurfaceMesh's own validation.
SurfaceMesh mesh_from_arrays(const py::array& vertices, const py::array& triangles, const std::string& name);
// Meshes given as (vertices, triangles) pairs (occluders, partners), named "<what> i" in errors.
using MeshPair = std::tuple<py::array, py::array>;
std::vector<SurfaceMesh> meshes_from_pairs(const std::vector<MeshPair>& pairs, const std::string& what);
// 1D float32 array of a copy of values.
py::array_t<float> to_numpy(std::span<const float> values);
using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;
// Any numeric array as C-contiguous float32; anything else is InvalidInput, not a TypeError.
FloatArray float_array(const py::object& values, const std::string& name);

// Each channel of a texel image as a (height, width) float32 array (row 0 = bottom, Blender's
// pixel order), by name; each plane is freed once copied.
py::dict texel_maps_dict(TexelImage& image);
// 3N interleaved values as an (N, 3) array (colours).
py::array_t<float> color_array(std::span<const float> values);

}  // namespace corrode::python
