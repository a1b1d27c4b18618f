#include "core/seawater/simulation/seawater_maps.h"

#include <algorithm>
#include <string>

#include "core/appearance/rust_state.h"
#include "core/atmospheric/surface/texel_front.h"
#include "core/atmospheric/surface/texel_surface.h"
#include "core/seawater/environment/graph_transfer.h"
#include "core/seawater/simulation/seawater_rust_state.h"

namespace corrode {

namespace {

constexpr double kMapRadius = 0.8;  // graph spacings: a node's own value where it lies

}  // namespace

TexelImage seawater_maps(const SurfaceMesh& mesh, std::span<const float> uvs, int resolution, const SurfaceGraph& graph,
                         const SeawaterNodeValues& nodes, const SeawaterSettings& settings, Progress::Span progress) {
  TexelSurface surface(mesh, uvs, resolution, progress.part(0.0, 0.3));
  const std::size_t count = surface.count();
  std::vector<Vec3> centres(count), normals(count);
  for (std::size_t k = 0; k < count; ++k) {
    centres[k] = texel_centre(mesh, surface, k);
    normals[k] = mesh.triangle_normal(surface.triangle(k));
  }
  const NodeToVertexTransfer transfer(mesh, graph, centres, normals, kMapRadius);
  progress.report(0.6);
  std::array<std::vector<float>, kRustTypeCount> layer;
  for (std::size_t t = 0; t < kRustTypeCount; ++t) layer[t] = transfer.smooth(nodes.layer[t]);
  const std::vector<float> blister = transfer.smooth(nodes.blister_height);
  const std::vector<float> age = transfer.nearest<float>(nodes.age);
  // The rust's mean age over the rusted nodes around (the state's age: a nearest node's would
  // cut the layer into the nodes' cells).
  std::vector<float> rusted_node(nodes.age.size()), weighted_age(nodes.age.size());
  for (std::size_t i = 0; i < nodes.age.size(); ++i) {
    rusted_node[i] = nodes.age[i] >= 0 ? 1.f : 0.f;
    weighted_age[i] = nodes.age[i] >= 0 ? nodes.age[i] : 0.f;
  }
  const std::vector<float> rusted_share = transfer.smooth(rusted_node), age_sum = transfer.smooth(weighted_age);

  TexelImage maps;
  maps.width = surface.width();
  maps.height = surface.height();
  maps.channel_names = {"magnetite", "hematite", "blister", "deposit", "pit", "crack", "age", "loss",
                        "thickness", "color_r", "color_g", "color_b", "front", "coverage"};
  const std::size_t image_size = static_cast<std::size_t>(maps.width) * static_cast<std::size_t>(maps.height);
  maps.channels.assign(maps.channel_names.size(), std::vector<float>(image_size, 0.f));
  enum { kMag, kHem, kBlister, kDeposit, kPit, kCrack, kAge, kLoss, kThickness, kColor, kFront = kColor + 3, kCoverage };
  std::vector<std::uint8_t> rusted(count);
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t i = surface.image_index(k);
    auto& c = maps.channels;
    const float mean_age = rusted_share[k] > 0 ? age_sum[k] / rusted_share[k] : age[k];
    const SeawaterPointState p = seawater_point_state(layer[0][k], layer[1][k], age[k] >= 0 ? mean_age : -1.f, settings);
    rusted[k] = p.rusted;
    c[kCoverage][i] = 1.f;
    c[kAge][i] = p.rusted ? age[k] : -1.f;
    const bool oxide = p.rusted && (layer[0][k] > 0 || layer[1][k] > 0);
    c[kMag][i] = p.rusted ? layer[0][k] : 0.f;
    c[kHem][i] = p.rusted ? layer[1][k] : 0.f;
    // The layer order (seed 000 sect. 2): nothing above where no oxide lies below.
    c[kBlister][i] = oxide ? blister[k] : 0.f;
    c[kDeposit][i] = oxide ? layer[3][k] : 0.f;
    c[kPit][i] = oxide ? layer[4][k] : 0.f;
    c[kCrack][i] = oxide ? layer[5][k] : 0.f;
    c[kLoss][i] = static_cast<float>(p.loss);
    c[kThickness][i] = p.rusted ? static_cast<float>(p.loss * rust_expansion(p.shares)) : 0.f;
    const LinearRgb color = p.rusted ? rust_color(p.shares, {p.years, dot(normals[k], settings.fields.up), 1.0})
                                     : rust_color({}, {});
    c[kColor][i] = static_cast<float>(color.r);
    c[kColor + 1][i] = static_cast<float>(color.g);
    c[kColor + 2][i] = static_cast<float>(color.b);
  }
  progress.report(0.8);
  const std::vector<float> front = texel_front_distance(mesh, surface, rusted);
  for (std::size_t k = 0; k < count; ++k) maps.channels[kFront][surface.image_index(k)] = front[k];
  progress.report(1.0);
  return maps;
}

}  // namespace corrode
