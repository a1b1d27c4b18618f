// What SurfaceMesh accepts, in one place for its constructor and for the host-array ingest
// (mesh_arrays.cpp), which checks while it converts: the same rules and the same messages.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "core/math/vec3.h"
#include "core/mesh/surface_mesh.h"

namespace corrode::mesh_validation {

// Finite, and no coordinate beyond SurfaceMesh::kMaxCoordinate.
inline bool position_accepted(const Vec3& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) &&
         !(std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}) > SurfaceMesh::kMaxCoordinate);
}

// Every corner index below the vertex count.
inline bool triangle_accepted(const Triangle& triangle, std::size_t vertices) {
  return triangle[0] < vertices && triangle[1] < vertices && triangle[2] < vertices;
}

// Throws InvalidInput when there are no vertices, no triangles, or more vertices than 32-bit
// indices address.
void check_counts(std::size_t vertices, std::size_t triangles);
// Throws InvalidInput naming vertex v and what is wrong with p (which position_accepted refused).
[[noreturn]] void refuse_position(std::size_t v, const Vec3& p);
// Throws InvalidInput naming triangle t (which triangle_accepted refused) and its first bad index.
[[noreturn]] void refuse_triangle(std::size_t t, const Triangle& triangle, std::size_t vertices);

}  // namespace corrode::mesh_validation
