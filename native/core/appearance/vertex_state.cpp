#include "core/appearance/vertex_state.h"

#include <string>

#include "core/appearance/front_distance.h"
#include "core/util/errors.h"

namespace corrode {

VertexRustState vertex_rust_state(const SurfaceMesh& mesh, const VertexRustInput& in) {
  const std::size_t n = mesh.vertex_count();
  if (in.rusted.size() != n || in.shares.size() != n || in.age_years.size() != n || in.loss.size() != n)
    throw InvalidInput("rust state: every per-vertex input needs " + std::to_string(n) + " values");
  VertexRustState out;
  out.color.resize(3 * n);
  out.thickness.resize(n);
  const LinearRgb fresh = rust_color({}, {});
  for (std::size_t v = 0; v < n; ++v) {
    LinearRgb c = fresh;
    if (in.rusted[v]) {
      const RustCircumstances circumstances{in.age_years[v], dot(mesh.vertex_normal(v), in.up), in.chloride};
      c = rust_color(in.shares[v], circumstances);
      out.thickness[v] = static_cast<float>(in.loss[v] * rust_expansion(in.shares[v]));
    }
    out.color[3 * v] = static_cast<float>(c.r);
    out.color[3 * v + 1] = static_cast<float>(c.g);
    out.color[3 * v + 2] = static_cast<float>(c.b);
  }
  out.front = signed_front_distance(n, in.rusted, kFrontDistanceCap, [&](std::size_t i, auto&& f) {
    for (const std::uint32_t j : mesh.vertex_neighbours(i)) f(j, length(mesh.position(j) - mesh.position(i)));
  });
  return out;
}

}  // namespace corrode
