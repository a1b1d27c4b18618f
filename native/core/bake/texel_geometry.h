// What the surface is at a texel: the point of its triangle the texel centre maps to (Object
// coordinates, where the boundary noise is drawn, seed 000 sect. 6) and the tangent frame there
// (interpolated corner normal and tangent, Gram–Schmidt, bitangent = sign · N × T, as Blender's
// Normal Map node rebuilds it), plus dP/du and dP/dv of the triangle, which turn texel steps into
// distances on the surface.
#pragma once

#include <cstdint>
#include <span>

#include "core/bake/tangent_frames.h"
#include "core/mesh/surface_mesh.h"

namespace corrode {

struct TexelFrame {
  Vec3 normal, tangent, bitangent;  // orthonormal (tangent and bitangent may be zero on a degenerate triangle)
  Vec3 dpdu, dpdv;                  // metres per unit of u and v (zero where the UVs have no area)
};

// dP/du and dP/dv of one triangle, the same at each of its texels.
struct SurfaceDerivatives {
  Vec3 dpdu, dpdv;
};

class TexelGeometry {
 public:
  // Keeps references: mesh, uvs (M * 6) and frames must outlive this object.
  TexelGeometry(const SurfaceMesh& mesh, std::span<const float> uvs, const CornerFrames& frames)
      : mesh_(mesh), uvs_(uvs), frames_(frames) {}

  // Barycentric point of triangle t (weights w[0..2] of its corners).
  Vec3 position(std::int32_t t, const float* w) const;
  TexelFrame frame(std::int32_t t, const float* w) const { return frame(t, w, derivatives(t)); }
  // The same with the triangle's derivatives already at hand (a row of texels mostly stays on one
  // triangle: computing them once per run of texels saves six divisions a texel).
  TexelFrame frame(std::int32_t t, const float* w, const SurfaceDerivatives& d) const;
  SurfaceDerivatives derivatives(std::int32_t t) const;
  const SurfaceMesh& mesh() const { return mesh_; }

 private:
  const SurfaceMesh& mesh_;
  std::span<const float> uvs_;
  const CornerFrames& frames_;
};

}  // namespace corrode
