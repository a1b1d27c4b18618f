// Surface accessibility (Miller 1994): the radius of the largest sphere that touches the surface
// at a vertex, along its normal, and intersects no geometry of the object or its occluders.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/fields/ray_sharing.h"
#include "core/fields/visit_frame.h"
#include "core/mesh/surface_mesh.h"
#include "core/mesh/vertex_row.h"
#include "core/rays/ray_scene.h"
#include "core/util/progress.h"

namespace corrode {

// Rays in stratified hemisphere directions omega around the vertex normal N; a hit x bounds the
// tangent sphere by r = |x-p|^2 / (2 (x-p).N) (the sphere through p and x; d / (2 omega.N) for
// a ray leaving p itself), so accessibility = min(max_radius, min over rays of r). The rays
// leave from p lifted a tenth of an edge along N, so facet creases of a smooth concave surface
// do not read as real ones. rays per vertex = `rays`. Vertices are visited in visit_order
// (spatial_order of the mesh when empty; a caller with several ray stages computes it once);
// the result does not depend on it. With a sharing plan (ray_sharing.h, made for this mesh),
// vertices of dense regions trace a class of their samples and take their ring's hits for the
// rest; without one, or with more than kMaxSharedSamples rays, every vertex traces them all.
// Shared rays read the mesh through `frame`, the VisitFrame of this mesh, order and plan, when
// given (a caller with several ray stages makes it once; a frame of another size is refused),
// else through one made here.
VertexRow compute_accessibility(const SurfaceMesh& mesh, const RayScene& scene,
                                double max_radius, int rays, std::uint64_t seed,
                                Progress::Span progress,
                                std::span<const std::uint32_t> visit_order = {},
                                const RaySharing* sharing = nullptr,
                                const VisitFrame* frame = nullptr);

// --- the pieces of one vertex's query (shared with the benchmark's replay of the same rays) ---

// How far the rays' origin is lifted off vertex v along its normal: a tenth of its mean edge
// length (at least epsilon). On a faceted concave surface every vertex is a slight crease, and
// rays grazing under the neighbouring facets would hit them at once and read a sphere of radius
// ~0, speckling smooth concave regions; lifted, such hits read about the facets' own curvature
// radius, while a real crease (a right-angled inside corner) still reads a tenth of an edge.
double accessibility_lift(const SurfaceMesh& mesh, std::size_t v, double epsilon);
// Radius of the sphere tangent at p (normal N) through the hit x = p + lift*N + distance*omega,
// cos_theta = omega.N: |x-p|^2 / (2 (x-p).N) (Miller 1994).
double tangent_sphere_bound(double distance, double cos_theta, double lift);
// The same radius for any surface point x: the sphere tangent at p (unit normal n) through x,
// +inf when x lies on or below the tangent plane (it bounds nothing).
double sphere_bound_through(const Vec3& p, const Vec3& n, const Vec3& x);
// Ray length beyond which no hit can bound the sphere below `radius` (the ray's tfar).
double accessibility_reach(double radius, double cos_theta, double lift);

}  // namespace corrode
