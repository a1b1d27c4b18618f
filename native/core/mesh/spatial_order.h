// spatial_order: the mesh's vertices cell by cell along a Morton (Z-order) curve through a
// grid over its bounding box (32^3 cells, fewer on meshes of fewer vertices), so that vertices
// visited one after the other lie close.
//
// Per-vertex ray stages visit vertices in this order: the rays of neighbouring vertices go
// through the same BVH nodes, which then stay in cache. The order a mesh arrives in is whatever
// its history left (remeshed, decimated or imported meshes often come shuffled): on a shuffled
// 1M-triangle torus, index order made Embree trace accessibility's rays 1.6x and a current's
// 1.7x slower. Coarse cells, each keeping its vertices in index order, because a mesh whose
// order is already good keeps reading its per-vertex arrays nearly in sequence: a full 1024^3
// Morton order cost the ring-ordered 1M torus 5-8% in those scattered reads.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/mesh/surface_mesh.h"
#include "core/util/large_buffer.h"

namespace corrode {

// A permutation of [0, vertex_count): vertex indices sorted by the Morton code of their cell in
// a grid of 2^(3b) cells over the bounds (b = 5, or the largest b with 2^(3b) <= vertex count),
// ties in index order. Depends only on the positions.
LargeVector<std::uint32_t> spatial_order(const SurfaceMesh& mesh);

// The order a stage visits the vertices in: `given` when not empty (it must have one entry per
// vertex, else InvalidInput), otherwise spatial_order(mesh), kept in `storage`.
std::span<const std::uint32_t> visit_order(const SurfaceMesh& mesh,
                                           std::span<const std::uint32_t> given,
                                           LargeVector<std::uint32_t>& storage);

}  // namespace corrode
