#include "core/mesh/mesh_validation.h"

#include <limits>
#include <sstream>

#include "core/util/errors.h"

namespace corrode::mesh_validation {

void check_counts(std::size_t vertices, std::size_t triangles) {
  if (vertices == 0) throw InvalidInput("mesh has no vertices");
  if (triangles == 0) throw InvalidInput("mesh has no triangles");
  if (vertices > std::numeric_limits<std::uint32_t>::max())
    throw InvalidInput("mesh has more vertices than 32-bit indices can address");
}

void refuse_position(std::size_t v, const Vec3& p) {
  std::ostringstream message;
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
    message << "vertex " << v << " has a non-finite coordinate";
  else
    message << "vertex " << v << " has a coordinate beyond " << SurfaceMesh::kMaxCoordinate << " m";
  throw InvalidInput(message.str());
}

void refuse_triangle(std::size_t t, const Triangle& triangle, std::size_t vertices) {
  const std::uint32_t index =
      triangle[0] >= vertices ? triangle[0] : (triangle[1] >= vertices ? triangle[1] : triangle[2]);
  std::ostringstream message;
  message << "triangle " << t << " refers to vertex " << index << " but the mesh has " << vertices
          << " vertices";
  throw InvalidInput(message.str());
}

}  // namespace corrode::mesh_validation
