// The normal map: the height map's gradient in each texel's tangent frame (seed 000 sect. 6, the
// bump functions of the boundary detail, blisters, loss and pits seen as a displaced surface).
//
// h_u, h_v are central differences of the height (one-sided beside texels off the islands or on
// another part of the surface, farther in space than 2.5 texel steps; 0 with neither neighbour),
// per unit of u and v. The surface gradient is
// g = [dP/du dP/dv] G⁻¹ (h_u, h_v), G the metric of dP/du, dP/dv, so texel steps become metres
// on the surface whatever the UV stretch; the bumped normal N − g is written in the texel's frame
// (T, B, N): (−g·T, −g·B, 1) normalized, +Y along the bitangent (OpenGL / Blender / glTF).
#pragma once

#include <array>
#include <span>

#include "core/bake/float_plane.h"
#include "core/bake/texel_geometry.h"
#include "core/bake/uv_rasterizer.h"
#include "core/util/progress.h"

namespace corrode {

// The unit tangent-space normal for height slopes h_u, h_v (metres per unit of u, v).
Vec3 tangent_space_normal(double h_u, double h_v, const TexelFrame& frame);

// Encoded normals (x, y, z)·0.5 + 0.5 of every covered texel into rgb (three planes of the
// coverage's size, resized here; (0.5, 0.5, 1) off the islands). Parallel over rows.
void height_to_normal(std::span<const float> height, const TexelCoverage& coverage, const TexelGeometry& geometry,
                      std::array<FloatPlane, 3>& rgb, Progress::Span progress);

}  // namespace corrode
