// The mesh arrays a host hands over (numpy's, in the Python binding), flat and C-ordered: x, y, z
// per vertex and three vertex indices per triangle. The binding and the benchmark's mesh ingest
// both come through here, so the benchmark times what a run does.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/mesh/surface_mesh.h"
#include "core/util/errors.h"

namespace corrode {

// A triangle index below zero or beyond 32 bits ("triangle i has index x out of range"): the
// host's array is refused before it is even a mesh.
struct IndexOutOfRange : InvalidInput {
  using InvalidInput::InvalidInput;
};

// The positions widened to double.
std::vector<Vec3> positions_from_flat(std::span<const float> xyz);
std::vector<Vec3> positions_from_flat(std::span<const double> xyz);
// The indices range-checked and narrowed; IndexOutOfRange names the first bad one.
std::vector<Triangle> triangles_from_flat(std::span<const std::int32_t> indices);
std::vector<Triangle> triangles_from_flat(std::span<const std::int64_t> indices);

// Both conversions side by side, each checking as it goes what SurfaceMesh would check after
// (and the positions' pass finding the bounds), then the mesh built from them. Throws
// IndexOutOfRange first, then SurfaceMesh's InvalidInput for the first thing it refuses.
SurfaceMesh mesh_from_flat_arrays(std::span<const float> xyz, std::span<const std::int32_t> indices);
SurfaceMesh mesh_from_flat_arrays(std::span<const float> xyz, std::span<const std::int64_t> indices);
SurfaceMesh mesh_from_flat_arrays(std::span<const double> xyz, std::span<const std::int32_t> indices);
SurfaceMesh mesh_from_flat_arrays(std::span<const double> xyz, std::span<const std::int64_t> indices);

}  // namespace corrode
