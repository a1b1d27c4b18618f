// The environment fields of seed 000 sect. 4.1, per vertex, computed in one call.
//
// Call path: Blender operator corrode.compute_fields (addon/corrode/ui/operators.py)
//   -> corrode.sim.compute_fields (addon/corrode/sim/fields.py, validates arrays)
//   -> corrode._native.compute_fields (native/python/bind_fields.cpp, GIL released)
//   -> corrode::compute_environment_fields (this header).
#pragma once

#include <cstdint>
#include <vector>

#include "core/math/vec3.h"
#include "core/mesh/surface_mesh.h"
#include "core/mesh/vertex_row.h"
#include "core/util/progress.h"

namespace corrode {

// A sea current seen as a distant area light (seed 000 sect. 4.1, Fig. 5).
struct Current {
  Vec3 direction{1, 0, 0};  // where the water flows to (world space; normalised on use)
  double intensity = 1.0;   // velocity, the light's intensity I_f
  double spread_degrees = 15.0;  // half-angle of the distant disk the water comes from
};

struct FieldSettings {
  // --- orientation ---
  Vec3 up{0, 0, 1};  // world up; gravity is -up
  // --- currents ---
  std::vector<Current> currents;  // may be empty: then `current` has zero rows
  int current_samples = 16;       // stratified disk samples per vertex and current
  // --- salt ---
  double salt_scale = 0;  // feature size of the salt noise in metres; 0 = a quarter of the bbox diagonal
  std::uint64_t seed = 0;
  // --- curvature ---
  double curvature_radius = 0;  // metres; 0 = Meyer et al. one-ring estimate per vertex
  // --- accessibility ---
  double max_accessibility = 0;  // cap of the tangent-sphere radius, metres; 0 = 5% of bbox diagonal
  int accessibility_rays = 32;   // hemisphere directions per vertex
  // --- both ray fields ---
  // Where the mesh is dense against the accessibility cap, neighbouring vertices share their rays
  // (ray_sharing.h): half or a quarter of the rays, the same fields to within their seed noise.
  // Off: every vertex traces all of its samples (each vertex's own estimate, as on coarse meshes).
  bool share_rays = true;
};

struct EnvironmentFields {
  VertexRow curvature_max;       // max principal curvature, 1/m, convex > 0
  VertexRow curvature_gaussian;  // 1/m^2
  VertexRow curvature_mean;      // 1/m, convex > 0
  VertexRow accessibility;       // tangent-sphere radius, m, in [0, max_accessibility]
  VertexRow orientation;         // normal . up, in [-1, 1]
  std::vector<VertexRow> current;  // one row per current, F of sect. 4.1
  VertexRow salt;                // solid noise in [0, 1]
  double max_accessibility = 0;  // the cap in force (resolved default)
  double salt_scale = 0;         // the noise scale in force (resolved default)
};

// Computes every field. occluders are further meshes that shadow currents and bound accessibility.
// Throws InvalidInput for absurd settings, Cancelled when progress says stop.
EnvironmentFields compute_environment_fields(const SurfaceMesh& mesh,
                                             const std::vector<SurfaceMesh>& occluders,
                                             const FieldSettings& settings, Progress& progress);

}  // namespace corrode
