// The signed distance along the texels to the rust's front (core/appearance/front_distance.h)
// over a TexelSurface's neighbours, across seams: the per-texel "front" the look reads, for the
// atmospheric model's maps and the seawater model's.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/atmospheric/surface/texel_surface.h"
#include "core/mesh/surface_mesh.h"

namespace corrode {

// Texel centres in the mesh's units (metres); texels numbered as the surface numbers them.
Vec3 texel_centre(const SurfaceMesh& mesh, const TexelSurface& surface, std::size_t texel);

// rusted: one flag per texel. Needs the surface's walk structures (its neighbours).
std::vector<float> texel_front_distance(const SurfaceMesh& mesh, const TexelSurface& surface,
                                        std::span<const std::uint8_t> rusted);

}  // namespace corrode
