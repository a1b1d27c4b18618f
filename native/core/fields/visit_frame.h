// The per-vertex data the ray fields read where they share rays (positions, normals, one-rings
// and the sharing plan), copied into the visiting order. The sweep then reads it in sequence, whatever
// order the mesh's vertices came in: on a 1M-triangle torus whose vertices were renumbered at
// random, the scattered reads of the mesh's own arrays made three currents 1.45x slower than on
// the same torus in ring order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "core/fields/ray_sharing.h"
#include "core/math/vec3.h"
#include "core/mesh/surface_mesh.h"
#include "core/util/large_buffer.h"

namespace corrode {

class VisitFrame {
 public:
  // order: a permutation of the mesh's vertices (else InvalidInput); plan: made for this mesh.
  VisitFrame(const SurfaceMesh& mesh, std::span<const std::uint32_t> order, const RaySharing& plan);
  // The positions, normals and rings alone, for plan_ray_sharing to colour its plan from (it
  // then sets the plan's entries here); every vertex reads factor 1, class 0 until then.
  VisitFrame(const SurfaceMesh& mesh, std::span<const std::uint32_t> order);

  std::size_t size() const { return normals_.size(); }
  // Of vertex order[i]: its position, normal, one-ring (as places in the order, in the mesh's
  // order of neighbours) and plan entry.
  Vec3 position(std::size_t i) const { return positions_[i].vec(); }
  Vec3 normal(std::size_t i) const { return normals_[i].vec(); }
  std::span<const std::uint32_t> ring(std::size_t i) const {
    return {ring_.data() + ring_start_[i], ring_.data() + ring_start_[i + 1]};
  }
  int factor(std::size_t i) const { return factor_[i]; }
  int own_class(std::size_t i) const { return own_class_[i]; }  // colour mod factor

 private:
  friend RaySharing plan_ray_sharing(const SurfaceMesh& mesh, std::span<const std::uint32_t> order,
                                     double scale, std::optional<VisitFrame>* frame);
  // The plan's entries: plan made for this mesh, order the one the frame was made in.
  void set_plan(const RaySharing& plan, std::span<const std::uint32_t> order);

  struct Triple {  // no initialiser, so that the rows are not zero-filled before they are written
    double x, y, z;
    Vec3 vec() const { return {x, y, z}; }
  };
  LargeVector<Triple> positions_, normals_;
  LargeVector<std::size_t> ring_start_;
  LargeVector<std::uint32_t> ring_;
  LargeVector<std::uint8_t> factor_, own_class_;
};

// `given` when not null (it must have one entry per vertex, else InvalidInput), otherwise a
// frame of (mesh, order, plan) made in `storage`.
const VisitFrame& visit_frame(const SurfaceMesh& mesh, std::span<const std::uint32_t> order,
                              const RaySharing& plan, const VisitFrame* given,
                              std::optional<VisitFrame>& storage);

}  // namespace corrode
