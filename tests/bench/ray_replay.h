// Bare replays of the ray stages: the identical rays that compute_accessibility and
// compute_current trace (same samplers, origins, segments, per-vertex packets), generated ahead
// of time and handed straight to the scene's batched queries, in the stage's visiting order
// (`order`, spatial_order of the mesh), so only tracing is timed. The
// ratio of a stage's throughput to its replay's is the share of time the stage spends tracing.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/fields/environment_fields.h"
#include "core/fields/ray_sharing.h"
#include "core/mesh/surface_mesh.h"
#include "core/rays/ray_scene.h"
#include "stopwatch.h"

namespace corrode::bench {

struct Replay {
  std::size_t rays = 0;           // segments traced
  Seconds closest;                // closest-hit queries (what accessibility needs)
  Seconds occluded;               // occlusion queries over the same segments
  std::vector<float> field;       // the field rebuilt from the replay, to check it is identical
};

// Accessibility's rays block by block: each block's segments end at 2 r cos(theta) for the
// best r found by the vertex's earlier blocks, exactly as the stage shrinks them.
Replay replay_accessibility(const SurfaceMesh& mesh, const RayScene& scene, double max_radius,
                            int rays, std::uint64_t seed, std::span<const std::uint32_t> order);

// One current's shadow rays (samples facing the disk, to infinity); `closest` stays 0.
Replay replay_current(const SurfaceMesh& mesh, const RayScene& scene, const Current& current,
                      int samples, std::uint64_t seed, std::span<const std::uint32_t> order);

// The same with a ray sharing plan (core/fields/ray_sharing.h): each vertex's own class of
// samples, then the samples its ring left untraced, in the stage's blocks and groups.
Replay replay_accessibility_shared(const SurfaceMesh& mesh, const RayScene& scene, double max_radius,
                                   int rays, std::uint64_t seed, std::span<const std::uint32_t> order,
                                   const RaySharing& plan);
Replay replay_current_shared(const SurfaceMesh& mesh, const RayScene& scene, const Current& current,
                             int samples, std::uint64_t seed, std::span<const std::uint32_t> order,
                             const RaySharing& plan);

}  // namespace corrode::bench
