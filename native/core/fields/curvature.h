// Discrete curvature of a triangle mesh (Meyer, Desbrun, Schröder, Barr 2003), with an optional
// scale-aware estimate that does not depend on how finely the surface is tessellated.
#pragma once

#include <cstddef>
#include <span>

#include "core/mesh/surface_mesh.h"
#include "core/mesh/vertex_row.h"
#include "core/util/large_buffer.h"
#include "core/util/progress.h"

namespace corrode {

// Per vertex, in one block of huge pages (LargeVector; on a virtual machine the 4 KiB page faults
// of four separate arrays took longer than the arithmetic), filled in parallel, never zero-filled.
struct Curvature {
  explicit Curvature(std::size_t vertices)
      : storage(4 * vertices),
        gaussian(storage.data(), vertices),
        mean(storage.data() + vertices, vertices),
        max_principal(storage.data() + 2 * vertices, vertices),
        mixed_area(storage.data() + 3 * vertices, vertices) {}
  // The views point into storage: moving keeps them valid, a copy would not.
  Curvature(Curvature&&) = default;
  Curvature(const Curvature&) = delete;
  Curvature& operator=(const Curvature&) = delete;

  LargeVector<double> storage;
  std::span<double> gaussian;       // K, 1/m^2
  std::span<double> mean;           // H, 1/m, > 0 where convex (outward normals)
  std::span<double> max_principal;  // kappa_1 = H + sqrt(max(H^2 - K, 0)), 1/m
  std::span<double> mixed_area;     // A_mixed per vertex, m^2
};

// radius == 0: the one-ring operators of Meyer et al. (mixed Voronoi area with the obtuse rule,
// angle defect, cotangent Laplacian); boundary vertices use pi in the angle defect.
// radius > 0: curvature per unit area over the surface inside the ball of `radius` metres about
// the vertex (reached by a walk along the mesh from the vertex): the edges' dihedral angles times
// their length inside the ball give H, the interior angle defects inside it give K (Cohen-Steiner
// & Morvan 2003), each over the exact area inside the ball. A feature's curvature is so read at a
// physical scale, not per edge length: a sharp 90 degree edge reads H = 1/(2 radius) however
// finely it is meshed. Use a radius of at least two edge lengths on faceted smooth surfaces;
// below that the facets' edges read as the sharp edges they are. mixed_area stays per one-ring.
Curvature compute_curvature(const SurfaceMesh& mesh, double radius, Progress::Span progress);

// The same three curvatures as the environment fields keep them: rounded to float, clamped to
// float's range (NaN reads 0). Written straight into the rows, so the fields' curvature stage
// writes 12 bytes a vertex instead of 32 and converts nothing afterwards.
struct CurvatureRows {
  VertexRow gaussian, mean, max_principal;
};
CurvatureRows compute_curvature_rows(const SurfaceMesh& mesh, double radius, Progress::Span progress);

}  // namespace corrode
