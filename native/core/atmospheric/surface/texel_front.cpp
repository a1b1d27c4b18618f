#include "core/atmospheric/surface/texel_front.h"

#include "core/appearance/front_distance.h"

namespace corrode {

Vec3 texel_centre(const SurfaceMesh& mesh, const TexelSurface& surface, std::size_t k) {
  const Triangle& tri = mesh.triangle(surface.triangle(k));
  const float* b = surface.barycentric(k);
  return mesh.position(tri[0]) * b[0] + mesh.position(tri[1]) * b[1] + mesh.position(tri[2]) * b[2];
}

std::vector<float> texel_front_distance(const SurfaceMesh& mesh, const TexelSurface& surface,
                                        std::span<const std::uint8_t> rusted) {
  return signed_front_distance(surface.count(), rusted, kFrontDistanceCap, [&](std::size_t i, auto&& f) {
    const Vec3 p = texel_centre(mesh, surface, i);
    surface.for_each_neighbour(i, [&](std::uint32_t j) { f(j, length(texel_centre(mesh, surface, j) - p)); });
  });
}

}  // namespace corrode
