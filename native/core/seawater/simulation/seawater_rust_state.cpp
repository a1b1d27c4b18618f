#include "core/seawater/simulation/seawater_rust_state.h"

#include <algorithm>

namespace corrode {

void add_seawater_rust_state(const SurfaceMesh& mesh, const SeawaterSettings& settings, SeawaterResult& result) {
  const std::size_t n = mesh.vertex_count();
  const std::vector<float>& magnetite = result.layer[static_cast<std::size_t>(RustType::Magnetite) - 1];
  const std::vector<float>& hematite = result.layer[static_cast<std::size_t>(RustType::Hematite) - 1];
  const double iterations = std::max(1, settings.iterations);
  std::vector<std::uint8_t> rusted(n);
  std::vector<PhaseShares> shares(n);
  std::vector<float> age_years(n, 0.f);
  result.loss.assign(n, 0.f);
  for (std::size_t v = 0; v < n; ++v) {
    rusted[v] = result.age[v] >= 0;
    if (!rusted[v]) continue;
    const double m = magnetite[v], outer = hematite[v];
    PhaseShares& s = shares[v];
    s[static_cast<std::size_t>(Constituent::Magnetite)] = m;
    s[static_cast<std::size_t>(Constituent::Hematite)] = 0.5 * outer;
    s[static_cast<std::size_t>(Constituent::Lepidocrocite)] = 0.3 * outer;
    s[static_cast<std::size_t>(Constituent::Goethite)] = 0.2 * outer;
    // Half an iteration for the step it rusted in.
    const double years = (iterations - result.age[v] + 0.5) / iterations * settings.years;
    age_years[v] = static_cast<float>(years);
    const double density = std::min(1.0, m + outer);
    result.loss[v] = static_cast<float>(kImmersionLossPerYear * years * (0.5 + 0.5 * density));
  }
  VertexRustInput input{rusted, shares, age_years, result.loss, 1.0, settings.fields.up};
  result.look = vertex_rust_state(mesh, input);
}

}  // namespace corrode
