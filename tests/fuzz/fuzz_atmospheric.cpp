// The atmospheric model (native/core/atmospheric/simulation/atmospheric_simulation.h): a small
// mesh, its UVs, masks, maybe a galvanic partner and an occluder, and settings from bytes ->
// simulate_atmospheric at most 64 x 64 texels and 20 years -> maps and vertex values finite and
// in range, the report consistent.
//
// Input: the mesh (at most 16 vertices, 24 triangles), its per-corner UVs, then the settings.
#include <array>
#include <string_view>

#include "core/atmospheric/simulation/atmospheric_simulation.h"
#include "fuzz_input.h"

namespace {

using namespace corrode;
using corrode::fuzz::ByteReader;
using corrode::fuzz::require_finite;

constexpr std::array<std::string_view, 12> kNames = {"very low", "low", "medium", "high", "very high", "C1",
                                                     "c2",       "C3",  "C4",     "C5",   "CX",        "C9"};

CorrosionLaw read_law(ByteReader& in) {
  switch (in.u8() % 3) {
    case 0: return CorrosionLaw::named(kNames[in.u8() % kNames.size()]);
    case 1: return CorrosionLaw::power(in.parameter(0, 500), in.parameter(0, 1));
    default: return CorrosionLaw::iso9224(in.parameter(0, 200), in.parameter(0, 1));
  }
}

std::vector<float> read_mask(ByteReader& in, std::size_t n, double lo, double hi) {
  const std::uint8_t mode = in.u8() % 4;
  if (mode == 0) return {};
  std::vector<float> mask(mode == 3 ? n + 1 : n);  // now and then the wrong length
  for (float& k : mask) k = static_cast<float>(in.parameter(lo, hi));
  return mask;
}

void check(const SurfaceMesh& mesh, const AtmosphericSettings& s, const AtmosphericResult& r) {
  const std::size_t texels = static_cast<std::size_t>(s.resolution) * s.resolution;
  if (r.maps.width != s.resolution || r.maps.height != s.resolution) std::abort();
  if (r.maps.channels.size() != r.maps.channel_names.size()) std::abort();
  for (std::size_t c = 0; c < r.maps.channels.size(); ++c) {
    if (r.maps.channels[c].size() != texels) std::abort();
    for (float x : r.maps.channels[c]) require_finite(x, "map");
  }
  if (r.vertex_values.size() != r.vertex_names.size()) std::abort();
  for (std::size_t c = 0; c < r.vertex_values.size(); ++c) {
    if (r.vertex_values[c].size() != mesh.vertex_count()) std::abort();
    for (float x : r.vertex_values[c]) {
      require_finite(x, "vertex value");
      const std::string& name = r.vertex_names[c];
      const bool bad = name == "loss" ? (x < 0 || x > s.thickness * 1.0001)
                                      : (name != "age" && (x < -1e-5f || x > 1.00001f));
      if (bad) {
        std::fprintf(stderr, "corrode fuzz: vertex %s = %g out of range\n", name.c_str(), static_cast<double>(x));
        std::abort();
      }
    }
  }
  const AtmosphericReport& report = r.report;
  const double values[] = {report.target_mass_g, report.lost_mass_g,      report.area_m2,
                           report.corroded_area_m2, report.hole_area_m2, report.max_loss_m,
                           report.mean_loss_m};
  for (double x : values)
    if (!std::isfinite(x) || x < 0) std::abort();
  if (report.max_loss_m > s.thickness * 1.0001) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 4096) return 0;
  ByteReader in(data, size);
  return corrode::fuzz::run_one([&] {
    const SurfaceMesh mesh = corrode::fuzz::read_mesh(in, 16, 24);
    const std::vector<float> uvs = corrode::fuzz::read_uvs(in, mesh.triangle_count());
    std::vector<GalvanicPartner> partners;
    if (in.flag()) partners.push_back({corrode::fuzz::read_mesh(in, 8, 8), in.parameter(0, 12)});
    std::vector<SurfaceMesh> occluders;
    if (in.flag()) occluders.push_back(corrode::fuzz::read_mesh(in, 8, 8));
    AtmosphericSettings s;
    s.resolution = in.in_range(4, 64);
    s.years = in.parameter(0, 20);
    s.law = read_law(in);
    s.thickness = in.parameter(1e-5, 3e-3);
    s.start_points = in.in_range(-1, 10);
    s.add_start_points = in.flag();
    s.pitting = in.flag();
    s.pitting_factor = in.parameter(0.5, 20);
    s.pit_share = in.parameter(0, 1);
    // The walk takes years / time_step steps: keep it to a few hundred.
    s.time_step = std::max(in.parameter(0.05, 5), s.years / 200);
    s.delta_spread = in.parameter(0, 1);
    s.scratch = read_mask(in, mesh.vertex_count(), 0.5, 5);
    s.grease = read_mask(in, mesh.vertex_count(), 0, 1.5);
    s.k_ext = in.parameter(0, 100);
    s.galvanic.nobility = in.parameter(0, 12);
    s.galvanic.tolerance = in.flag() ? in.parameter(0, 0.1) : 0;
    s.galvanic.max_factor = in.parameter(0.5, 40);
    s.differential_aeration = in.flag();
    s.aeration.distance = in.flag() ? in.parameter(0, 0.2) : 0;
    s.aeration.jump = in.parameter(0, 1);
    s.aeration.rays = in.in_range(0, 4);
    s.seed = in.u64();
    Progress progress;
    check(mesh, s, simulate_atmospheric(mesh, uvs, partners, occluders, s, progress));
  });
}
