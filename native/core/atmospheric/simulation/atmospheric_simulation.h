// The atmospheric model of seed 001 run end to end: a corrosivity law and a time in years
// (sect. 2.3), starting points from painted scratches and grease, galvanic contact and
// differential aeration (sect. 3.1), the random walk over the object's own surface, texels of
// its UV layout, until the metal has lost the mass the law says (sect. 3.2, ATMOSPHERIC-WALK.md),
// and the per-texel maps carried back to the vertices.
//
// Call path: corrode.sim.simulate_atmospheric (addon/corrode/sim/atmospheric.py)
//   -> corrode._native.simulate_atmospheric (native/python/bind_atmospheric.cpp)
//   -> corrode::simulate_atmospheric (this header).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/atmospheric/law/corrosion_law.h"
#include "core/atmospheric/starting/differential_aeration.h"
#include "core/atmospheric/starting/galvanic_contact.h"
#include "core/bake/texel_image.h"
#include "core/mesh/surface_mesh.h"
#include "core/util/progress.h"

namespace corrode {

struct AtmosphericSettings {
  double years = 10;                                        // T, years of exposure
  CorrosionLaw law = CorrosionLaw::named("medium");         // seed 001 Table 3 "medium"
  double thickness = 1.2e-3;                                // sheet thickness, metres (seed 001 Fig. 6)
  int start_points = 5;                                     // n0 (sect. 3.1)
  bool add_start_points = true;     // each time step adds a random number in [0, n0] (surface-state variation)
  bool pitting = false;             // pitting mode: pits deepen by pitting_factor (sect. 3.2)
  double pitting_factor = 10;       // ratio of deepest pit to mean loss (seed 001 uses 10)
  double pit_share = 0.05;          // pitting mode: share of newly corroded texels that become pits
  int resolution = 1024;            // texels per side of the UV square
  double time_step = 1;             // years per walk step, the Δt of "calculating δ" (the paper: 1)
  double delta_spread = 0.5;        // δ = h U, U uniform in [1 - s, 1 + s]
  std::vector<float> scratch;       // per vertex k_str >= 1 (empty: 1); a face takes its corners' mean
  std::vector<float> grease;        // per vertex k_gr in (0, 1] (empty: 1)
  std::vector<float> wetness;       // per vertex k_wet in [1, 16] (empty: 1): the local rate's factor where water stays
  double k_ext = 50;                // start-point factor on contact and unevenly aerated faces
  GalvanicSettings galvanic;        // this object's nobility, contact tolerance, factor clamp
  AerationSettings aeration;        // distance (0: auto), jump, rays
  bool differential_aeration = true;
  Vec3 up{0, 0, 1};                 // world up: undersides keep darker rust (the look)
  std::uint64_t seed = 0;
};

struct AtmosphericReport {
  double target_mass_g = 0;     // w(T) A g
  double lost_mass_g = 0;       // sum of d_i a_i rho
  double area_m2 = 0;           // A: the texels' true area
  double corroded_area_m2 = 0;
  double hole_area_m2 = 0;
  double galvanic_factor = 1;   // g
  bool is_protected = false;    // nobler than every partner it touches: nothing corrodes
  std::size_t start_points = 0;        // initial + added
  std::size_t initial_start_points = 0;
  std::size_t holes = 0;               // hole texels
  std::size_t steps = 0;               // walk iterations
  std::size_t texels = 0;              // texels on the surface
  std::size_t seam_links = 0;          // neighbour pairs across UV seams
  std::size_t overlapping_texels = 0;  // texel centres inside more than one triangle (a warning)
  std::size_t contact_faces = 0;
  std::size_t aeration_faces = 0;
  double max_loss_m = 0, mean_loss_m = 0;  // mean over corroded texels
  bool exhausted = false;       // every texel a hole before the target mass: lost < target
  std::string law;              // CorrosionLaw::describe()
};

struct AtmosphericResult {
  // Per texel, row 0 at v near 0 (TexelImage): channels "loss" (m), "hole" (0/1), the five
  // oxide fractions of seed 001 Table 1 ("magnetite", "hematite", "goethite", "lepidocrocite",
  // "maghemite"; sum 1 where corroded, 0 elsewhere), "age" (years since the texel corroded, -1
  // where clean), "front" (m along the surface to the rust's front, > 0 on rust), "through"
  // (loss / sheet thickness), "coverage" (1 on the surface, 0 off it).
  TexelImage maps;
  // Per vertex, the barycentric-weighted mean of the texels of its triangles (ARCHITECTURE.md
  // attribute names without "rust_"): "loss", "hole" (the hole share), the oxides and "age"; then
  // what the look reads (core/appearance/vertex_state.h): "color_r", "color_g", "color_b",
  // "thickness" (m) and "front" (m, along the mesh's edges).
  std::vector<std::string> vertex_names;
  std::vector<std::vector<float>> vertex_values;
  AtmosphericReport report;
};

// `uvs`: per triangle corner, M * 3 * 2 floats. Throws InvalidInput for bad settings, for UVs
// that give no texel, or when a per-vertex mask has the wrong size or values; Cancelled when
// progress says stop. Same seed, same result, on any thread count.
AtmosphericResult simulate_atmospheric(const SurfaceMesh& mesh, std::span<const float> uvs,
                                       const std::vector<GalvanicPartner>& partners,
                                       const std::vector<SurfaceMesh>& occluders,
                                       const AtmosphericSettings& settings, Progress& progress);

}  // namespace corrode
