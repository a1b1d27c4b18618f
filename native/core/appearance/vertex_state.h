// What the rust is like at each vertex (rust_state.h for every vertex, and the front along the
// mesh's edges): the rust_color, rust_thickness and rust_front attributes the runs write and the
// look's node graph reads (docs/look.md).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/appearance/rust_state.h"
#include "core/math/vec3.h"
#include "core/mesh/surface_mesh.h"

namespace corrode {

struct VertexRustState {
  std::vector<float> color;      // 3N, linear RGB: the rust's own colour (clean vertices near rust: the
                                 // nearby rust's, farther: fresh rust's)
  std::vector<float> thickness;  // N, metres of rust layer
  std::vector<float> front;      // N, metres to the front along the surface, > 0 on rust (kFrontDistanceCap)
};

struct VertexRustInput {
  std::span<const std::uint8_t> rusted;  // N
  std::span<const PhaseShares> shares;   // N
  std::span<const float> age_years;      // N, years since the rust formed (ignored where clean)
  std::span<const float> loss;           // N, metres of metal lost
  double chloride = 0;                   // [0, 1]: marine rust
  Vec3 up{0, 0, 1};                      // the mesh's up (world space: +Z)
};

// The mesh in metres (the runs' world space). Throws InvalidInput on a size mismatch.
VertexRustState vertex_rust_state(const SurfaceMesh& mesh, const VertexRustInput& input);

}  // namespace corrode
