// Environment fields (native/core/fields/environment_fields.h): a small mesh, maybe an occluder,
// and settings from bytes -> compute_environment_fields with a few rays -> every field finite, of
// one value per vertex, in its documented range.
//
// Input: the mesh (fuzz_input.h read_mesh_arrays, at most 24 vertices and 32 triangles), a flag
// and an occluder mesh, then the settings (see below).
#include "core/fields/environment_fields.h"
#include "fuzz_input.h"

namespace {

using namespace corrode;
using corrode::fuzz::ByteReader;
using corrode::fuzz::require_finite;

void check(const SurfaceMesh& mesh, const FieldSettings& settings, const EnvironmentFields& f) {
  const std::size_t n = mesh.vertex_count();
  const VertexRow* rows[] = {&f.curvature_max, &f.curvature_gaussian, &f.curvature_mean,
                             &f.accessibility, &f.orientation,        &f.salt};
  const char* names[] = {"curvature_max", "curvature_gaussian", "curvature_mean", "accessibility", "orientation", "salt"};
  for (std::size_t r = 0; r < std::size(rows); ++r) {
    if (rows[r]->size() != n) std::abort();
    for (float x : *rows[r]) require_finite(x, names[r]);
  }
  if (f.current.size() != settings.currents.size()) std::abort();
  for (const auto& row : f.current) {
    if (row.size() != n) std::abort();
    for (float x : row) require_finite(x, "current");
  }
  for (std::size_t v = 0; v < n; ++v) {
    if (f.accessibility[v] < 0 || f.accessibility[v] > static_cast<float>(f.max_accessibility) * 1.0001f) std::abort();
    if (std::abs(f.orientation[v]) > 1.0001f) std::abort();
    if (f.salt[v] < 0 || f.salt[v] > 1) std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 4096) return 0;
  ByteReader in(data, size);
  return corrode::fuzz::run_one([&] {
    const SurfaceMesh mesh = corrode::fuzz::read_mesh(in, 24, 32);
    std::vector<SurfaceMesh> occluders;
    if (in.flag()) occluders.push_back(corrode::fuzz::read_mesh(in, 8, 8));
    FieldSettings s;
    s.up = {in.parameter(-1, 1), in.parameter(-1, 1), in.parameter(-1, 1)};
    const int currents = in.u8() % 4;
    for (int k = 0; k < currents; ++k)
      s.currents.push_back(Current{{in.parameter(-1, 1), in.parameter(-1, 1), in.parameter(-1, 1)},
                                   in.parameter(0, 2), in.parameter(0, 89)});
    s.current_samples = in.in_range(-1, 4);
    s.accessibility_rays = in.in_range(-1, 4);
    s.salt_scale = in.flag() ? in.parameter(0, 4) : 0;
    s.curvature_radius = in.flag() ? in.parameter(0, 2) : 0;
    s.max_accessibility = in.flag() ? in.parameter(0, 2) : 0;
    s.seed = in.u64();
    s.share_rays = !in.flag();  // read last: older inputs keep their meaning (and share)
    Progress progress;
    check(mesh, s, compute_environment_fields(mesh, occluders, s, progress));
  });
}
