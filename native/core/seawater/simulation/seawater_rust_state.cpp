#include "core/seawater/simulation/seawater_rust_state.h"

#include <algorithm>

namespace corrode {

SeawaterPointState seawater_point_state(double m, double outer, double age_iteration, const SeawaterSettings& settings) {
  SeawaterPointState p;
  p.rusted = age_iteration >= 0;
  if (!p.rusted) return p;
  p.shares[static_cast<std::size_t>(Constituent::Magnetite)] = m;
  p.shares[static_cast<std::size_t>(Constituent::Hematite)] = 0.5 * outer;
  p.shares[static_cast<std::size_t>(Constituent::Lepidocrocite)] = 0.3 * outer;
  p.shares[static_cast<std::size_t>(Constituent::Goethite)] = 0.2 * outer;
  // Half an iteration for the step it rusted in.
  const double iterations = std::max(1, settings.iterations);
  p.years = (iterations - age_iteration + 0.5) / iterations * settings.years;
  p.loss = kImmersionLossPerYear * p.years * (0.5 + 0.5 * std::min(1.0, m + outer));
  return p;
}

void add_seawater_rust_state(const SurfaceMesh& mesh, const SeawaterSettings& settings, SeawaterResult& result) {
  const std::size_t n = mesh.vertex_count();
  const std::vector<float>& magnetite = result.layer[static_cast<std::size_t>(RustType::Magnetite) - 1];
  const std::vector<float>& hematite = result.layer[static_cast<std::size_t>(RustType::Hematite) - 1];
  std::vector<std::uint8_t> rusted(n);
  std::vector<PhaseShares> shares(n);
  std::vector<float> age_years(n, 0.f);
  result.loss.assign(n, 0.f);
  for (std::size_t v = 0; v < n; ++v) {
    const SeawaterPointState p = seawater_point_state(magnetite[v], hematite[v], result.age[v], settings);
    rusted[v] = p.rusted;
    shares[v] = p.shares;
    age_years[v] = static_cast<float>(p.years);
    result.loss[v] = static_cast<float>(p.loss);
  }
  VertexRustInput input{rusted, shares, age_years, result.loss, 1.0, settings.fields.up};
  result.look = vertex_rust_state(mesh, input);
}

}  // namespace corrode
