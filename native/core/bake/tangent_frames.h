// Per-corner normals and tangents for tangent-space normal maps.
//
// Blender's bake operator passes Blender's own split normals and MikkTSpace tangents
// (Mesh.calc_tangents), so with those the baked normal map decodes exactly in Blender's Normal
// Map node. Without them the baker derives its own: vertex normals per corner, and tangents in
// the way MikkTSpace builds them on smooth meshes — each triangle's dP/du and dP/dv, projected
// into the corner normal's plane, weighted by the corner angle and summed over the corners that
// share a vertex *and* a UV position and orientation (split at UV seams and mirrors), the
// tangent made orthogonal to the normal (Gram–Schmidt), the bitangent sign from dP/dv.
#pragma once

#include <span>
#include <vector>

#include "core/mesh/surface_mesh.h"

namespace corrode {

struct CornerFrames {
  std::vector<float> normals;   // M * 3 * 3: unit normal of each triangle corner
  std::vector<float> tangents;  // M * 3 * 4: unit tangent (x, y, z) and bitangent sign (+1 / -1)
};

// Corner normals: the mesh's vertex normals (smooth shading) when `corner_normals` is empty,
// else those given (M * 9 floats, normalized here). Throws InvalidInput for a wrong size or a
// non-finite value.
std::vector<float> corner_normals_or_smooth(const SurfaceMesh& mesh, std::span<const float> corner_normals);

// Tangents derived from the UV layout (uvs: M * 6 floats) and the corner normals (M * 9).
// Triangles without UV area give nothing; a corner no triangle gives a tangent gets any unit
// vector orthogonal to its normal.
std::vector<float> derive_corner_tangents(const SurfaceMesh& mesh, std::span<const float> uvs,
                                          std::span<const float> corner_normals);

// The frames of a bake: given normals and tangents where the caller has them (empty spans
// otherwise), derived ones elsewhere; a given tangent's fourth value counts by its sign only.
// Throws InvalidInput for a wrong size or a non-finite value.
CornerFrames corner_frames(const SurfaceMesh& mesh, std::span<const float> uvs, std::span<const float> corner_normals,
                           std::span<const float> corner_tangents);

}  // namespace corrode
