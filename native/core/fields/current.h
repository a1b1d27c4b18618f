// Current field of seed 000 sect. 4.1: a current lights the surface like a distant area light,
// F = (1/n) sum_i I_f (D_i . N) S(D_i, P), with S = 0 in shadow and S = 1 when P faces away,
// so F < 0 marks still water behind the object.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/fields/environment_fields.h"
#include "core/fields/ray_sharing.h"
#include "core/fields/visit_frame.h"
#include "core/mesh/surface_mesh.h"
#include "core/mesh/vertex_row.h"
#include "core/rays/ray_scene.h"
#include "core/util/progress.h"

namespace corrode {

// D_i are `samples` stratified directions on the cone of half-angle current.spread_degrees
// around -current.direction (the water comes from upstream), jittered per vertex from `seed`.
// Vertices are visited in visit_order (spatial_order of the mesh when empty); the result does
// not depend on it. With a sharing plan (ray_sharing.h, made for this mesh), vertices of dense
// regions trace a class of the samples and take the rest's visibility from their ring; without
// one, or with more than kMaxSharedSamples samples, every vertex traces them all.
VertexRow compute_current(const SurfaceMesh& mesh, const RayScene& scene,
                          const Current& current, int samples, std::uint64_t seed,
                          Progress::Span progress,
                          std::span<const std::uint32_t> visit_order = {},
                          const RaySharing* sharing = nullptr);

// The same for several currents at once, current k jittered from seeds[k] (one seed per
// current, else InvalidInput): each row the same bits as compute_current of that current alone.
// With a plan, the currents that share rays do so in one sweep of the mesh, reading each
// vertex's data once for all of them, through `frame` as compute_accessibility does.
std::vector<VertexRow> compute_currents(const SurfaceMesh& mesh, const RayScene& scene,
                                        std::span<const Current> currents, int samples,
                                        std::span<const std::uint64_t> seeds, Progress::Span progress,
                                        std::span<const std::uint32_t> visit_order = {},
                                        const RaySharing* sharing = nullptr,
                                        const VisitFrame* frame = nullptr);

}  // namespace corrode
