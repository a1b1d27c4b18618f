#include "core/appearance/vertex_state.h"

#include <string>

#include "core/appearance/front_distance.h"
#include "core/util/errors.h"

namespace corrode {

namespace {

// Clean vertices near the rust take its colour, ring by ring (the mean of their coloured
// neighbours): the front, its film and its satellite spots, drawn across the clean side of a
// triangle, are the rust's colour, not a blend towards fresh rust's.
void extend_colors_outwards(const SurfaceMesh& mesh, std::span<const std::uint8_t> rusted, std::vector<float>& color) {
  constexpr int kRings = 8;
  const std::size_t n = mesh.vertex_count();
  std::vector<std::uint8_t> known(rusted.begin(), rusted.end());
  std::vector<std::uint32_t> ring;
  for (int step = 0; step < kRings; ++step) {
    ring.clear();
    for (std::size_t v = 0; v < n; ++v) {
      if (known[v]) continue;
      for (const std::uint32_t j : mesh.vertex_neighbours(v))
        if (known[j] == 1) {
          ring.push_back(static_cast<std::uint32_t>(v));
          break;
        }
    }
    if (ring.empty()) return;
    for (const std::uint32_t v : ring) {
      double sum[3] = {0, 0, 0};
      int count = 0;
      for (const std::uint32_t j : mesh.vertex_neighbours(v))
        if (known[j] == 1) {
          for (int c = 0; c < 3; ++c) sum[c] += color[3 * j + c];
          ++count;
        }
      for (int c = 0; c < 3; ++c) color[3 * v + c] = static_cast<float>(sum[c] / count);
    }
    for (const std::uint32_t v : ring) known[v] = 1;  // read from the next ring on
  }
}

}  // namespace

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
  extend_colors_outwards(mesh, in.rusted, out.color);
  out.front = signed_front_distance(n, in.rusted, kFrontDistanceCap, [&](std::size_t i, auto&& f) {
    for (const std::uint32_t j : mesh.vertex_neighbours(i)) f(j, length(mesh.position(j) - mesh.position(i)));
  });
  return out;
}

}  // namespace corrode
