#include "array_input.h"

#include <algorithm>
#include <cstdint>
#include <span>
#include <string>

#include "core/mesh/mesh_arrays.h"
#include "core/util/errors.h"
#include "core/util/release_storage.h"

namespace corrode::python {

namespace {

void require_shape(const py::array& array, const std::string& name, const char* what) {
  if (array.ndim() != 2 || array.shape(1) != 3)
    throw InvalidInput(name + " must have shape (" + what + ", 3), got ndim " + std::to_string(array.ndim()));
  if (!(array.flags() & py::array::c_style))
    throw InvalidInput(name + " must be C-contiguous");
}

// The array's elements as one flat span (C-contiguous, checked by require_shape).
template <class T>
std::span<const T> flat(const py::array& array) {
  return {static_cast<const T*>(array.data()), static_cast<std::size_t>(array.size())};
}

bool holds(const py::array& array, const py::dtype& dtype) { return array.dtype().is(dtype); }

void require_coordinates(const py::array& array, const std::string& name) {
  require_shape(array, name, "N");
  if (!holds(array, py::dtype::of<float>()) && !holds(array, py::dtype::of<double>()))
    throw InvalidInput(name + " must be float32 or float64, got " + std::string(py::str(array.dtype())));
}

void require_indices(const py::array& array, const std::string& name) {
  require_shape(array, name, "M");
  if (!holds(array, py::dtype::of<std::int32_t>()) && !holds(array, py::dtype::of<std::int64_t>()))
    throw InvalidInput(name + " must be int32 or int64, got " + std::string(py::str(array.dtype())));
}

template <class C>
SurfaceMesh mesh_with_coordinates(std::span<const C> xyz, const py::array& triangles) {
  if (holds(triangles, py::dtype::of<std::int32_t>()))
    return mesh_from_flat_arrays(xyz, flat<std::int32_t>(triangles));
  return mesh_from_flat_arrays(xyz, flat<std::int64_t>(triangles));
}

}  // namespace

std::vector<Vec3> positions_from_array(const py::array& array, const std::string& name) {
  require_coordinates(array, name);
  if (holds(array, py::dtype::of<float>())) return positions_from_flat(flat<float>(array));
  return positions_from_flat(flat<double>(array));
}

std::vector<Triangle> triangles_from_array(const py::array& array, const std::string& name) {
  require_indices(array, name);
  try {
    if (holds(array, py::dtype::of<std::int32_t>())) return triangles_from_flat(flat<std::int32_t>(array));
    return triangles_from_flat(flat<std::int64_t>(array));
  } catch (const IndexOutOfRange& e) {
    throw InvalidInput(name + ": " + e.what());
  }
}

SurfaceMesh mesh_from_arrays(const py::array& vertices, const py::array& triangles, const std::string& name) {
  require_coordinates(vertices, name + " vertices");
  require_indices(triangles, name + " triangles");
  try {
    if (holds(vertices, py::dtype::of<float>()))
      return mesh_with_coordinates(flat<float>(vertices), triangles);
    return mesh_with_coordinates(flat<double>(vertices), triangles);
  } catch (const IndexOutOfRange& e) {
    throw InvalidInput(name + " triangles: " + e.what());
  } catch (const InvalidInput& e) {
    throw InvalidInput(name + ": " + e.what());
  }
}

std::vector<SurfaceMesh> meshes_from_pairs(const std::vector<MeshPair>& pairs, const std::string& what) {
  std::vector<SurfaceMesh> out;
  out.reserve(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i)
    out.push_back(mesh_from_arrays(std::get<0>(pairs[i]), std::get<1>(pairs[i]), what + " " + std::to_string(i)));
  return out;
}

py::array_t<float> to_numpy(std::span<const float> values) {
  py::array_t<float> out(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

FloatArray float_array(const py::object& values, const std::string& name) {
  FloatArray array = FloatArray::ensure(values);
  if (!array) throw InvalidInput(name + " must be an array of numbers");
  return array;
}

py::dict texel_maps_dict(TexelImage& image) {
  py::dict out;
  const auto h = static_cast<py::ssize_t>(image.height), w = static_cast<py::ssize_t>(image.width);
  for (std::size_t c = 0; c < image.channel_names.size(); ++c) {
    py::array_t<float> plane({h, w});
    std::vector<float>& values = image.channels[c];
    std::copy_n(values.begin(), std::min<std::size_t>(values.size(), static_cast<std::size_t>(h * w)),
                plane.mutable_data());
    release_storage(values);
    out[py::str(image.channel_names[c])] = plane;
  }
  return out;
}

py::array_t<float> color_array(std::span<const float> values) {
  py::array_t<float> out({static_cast<py::ssize_t>(values.size() / 3), py::ssize_t{3}});
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

}  // namespace corrode::python
