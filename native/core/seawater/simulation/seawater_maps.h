// The seawater run per texel of the mesh's UV layout: the graph's layers read at each texel
// centre from the nodes within 0.8 graph spacings (about one or two: a pit node is a pit of its
// own size at its full density, where the vertices' smoother transfer averages it over seven
// nodes), and the look's state there (seawater_rust_state.h; the front along the texels).
//
// Channels (TexelImage, row 0 at v near 0): "magnetite", "hematite", "blister" (m), "deposit",
// "pit", "crack" (densities, upper layers only over oxide), "age" (the iteration it rusted at,
// -1 clean), "loss", "thickness" (m), "color_r", "color_g", "color_b" (linear), "front" (m),
// "coverage" (1 on the surface).
#pragma once

#include <array>
#include <span>
#include <vector>

#include "core/bake/texel_image.h"
#include "core/mesh/surface_mesh.h"
#include "core/seawater/environment/surface_graph.h"
#include "core/seawater/simulation/seawater_simulation.h"
#include "core/util/progress.h"

namespace corrode {

struct SeawaterNodeValues {
  std::array<std::span<const float>, kRustTypeCount> layer;  // densities per node, [type - 1]
  std::span<const float> blister_height;                     // metres per node
  std::span<const float> age;                                // iteration per node, -1 clean
};

// uvs: M * 3 * 2 floats; resolution texels a side. Throws InvalidInput for UVs that hold no texel.
TexelImage seawater_maps(const SurfaceMesh& mesh, std::span<const float> uvs, int resolution, const SurfaceGraph& graph,
                         const SeawaterNodeValues& nodes, const SeawaterSettings& settings, Progress::Span progress);

}  // namespace corrode
