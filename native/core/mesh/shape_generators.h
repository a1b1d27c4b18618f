// Meshes generated in code, for tests, benchmarks and the demo. All closed shapes have outward
// normals (counter-clockwise winding seen from outside). Sizes in metres.
#pragma once

#include <cstddef>

#include "core/mesh/surface_mesh.h"

namespace corrode::shapes {

// Torus around +Z: major radius R, minor radius r, `major` x `minor` quads split in two.
SurfaceMesh torus(double R, double r, std::size_t major, std::size_t minor);
// Ellipsoid with semi-axes a, b, c (x, y, z) as a UV sphere: `rings` x `segments`.
SurfaceMesh ellipsoid(double a, double b, double c, std::size_t rings, std::size_t segments);
// Icosphere of the given radius, `subdivisions` loop subdivisions of the icosahedron.
SurfaceMesh icosphere(double radius, int subdivisions);
// Axis-aligned closed box centred at the origin, each face a `cells` x `cells` grid.
SurfaceMesh box(double sx, double sy, double sz, std::size_t cells);
// Open square plane in z = 0, side `size`, `cells` x `cells` grid, normal +Z.
SurfaceMesh plane(double size, std::size_t cells);
// The top of a block with a straight slot cut into it, as an OPEN surface (no sides or bottom):
// slot floor in z = 0 for |x| <= width/2, vertical walls at x = +-width/2 up to z = depth, flat
// flanges at z = depth reaching 2*width beyond each wall; extruded along Y over |y| <= length/2,
// gridded at about `cell` metres. Normals point out of the solid (up, and into the slot).
SurfaceMesh slotted_block(double width, double depth, double length, double cell);
// The same mesh with its vertices renumbered in a fixed pseudo-random order (Fisher-Yates on
// mix64), as remeshed, decimated or imported meshes often arrive; triangles keep their order.
SurfaceMesh with_shuffled_vertices(const SurfaceMesh& mesh);
// The same mesh moved by `offset` (an occluder placed beside an object).
SurfaceMesh translated(const SurfaceMesh& mesh, const Vec3& offset);

}  // namespace corrode::shapes
