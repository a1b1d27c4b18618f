#include "core/bake/texel_geometry.h"

#include <cmath>

namespace corrode {

Vec3 TexelGeometry::position(std::int32_t t, const float* w) const {
  const Triangle& tri = mesh_.triangle(static_cast<std::size_t>(t));
  return mesh_.position(tri[0]) * w[0] + mesh_.position(tri[1]) * w[1] + mesh_.position(tri[2]) * w[2];
}

TexelFrame TexelGeometry::frame(std::int32_t t, const float* w, const SurfaceDerivatives& d) const {
  const std::size_t tt = static_cast<std::size_t>(t);
  Vec3 n, tangent;
  double sign = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    const float* cn = frames_.normals.data() + tt * 9 + 3 * k;
    const float* ct = frames_.tangents.data() + tt * 12 + 4 * k;
    n += Vec3{cn[0], cn[1], cn[2]} * w[k];
    tangent += Vec3{ct[0], ct[1], ct[2]} * w[k];
    sign += ct[3] * w[k];
  }
  TexelFrame f;
  f.normal = normalized(n);
  if (length_squared(f.normal) == 0) f.normal = mesh_.triangle_normal(tt);
  f.tangent = normalized(tangent - f.normal * dot(f.normal, tangent));
  f.bitangent = cross(f.normal, f.tangent) * (sign < 0 ? -1.0 : 1.0);
  f.dpdu = d.dpdu;
  f.dpdv = d.dpdv;
  return f;
}

SurfaceDerivatives TexelGeometry::derivatives(std::int32_t t) const {
  const std::size_t tt = static_cast<std::size_t>(t);
  const Triangle& tri = mesh_.triangle(tt);
  const Vec3 e1 = mesh_.position(tri[1]) - mesh_.position(tri[0]), e2 = mesh_.position(tri[2]) - mesh_.position(tri[0]);
  const float* uv = uvs_.data() + tt * 6;
  const double du1 = uv[2] - uv[0], dv1 = uv[3] - uv[1], du2 = uv[4] - uv[0], dv2 = uv[5] - uv[1];
  const double det = du1 * dv2 - du2 * dv1;
  SurfaceDerivatives d;
  if (std::fabs(det) > 1e-20) {
    d.dpdu = (e1 * dv2 - e2 * dv1) / det;
    d.dpdv = (e2 * du1 - e1 * du2) / det;
  }
  return d;
}

}  // namespace corrode
