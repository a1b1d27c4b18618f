// Margin padding: texels outside the UV islands take the values of the island texels nearby, so
// mip-mapping and bilinear filtering near island borders read the island's own values.
//
// Pass p fills every empty texel next to a filled one (8-neighbourhood) with the mean of those
// neighbours; values of a pass come only from texels filled before it, so the order of the
// texels in a pass does not matter and planes can be padded in parallel. The plan (which texels
// each pass fills, from which neighbours) depends only on the coverage: it is built once and
// applied to every map of a bake.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/bake/texel_image.h"
#include "core/bake/uv_rasterizer.h"

namespace corrode {

struct PaddingPlan {
  int width = 0, height = 0;
  std::vector<std::uint32_t> texel;       // texels filled by the passes, pass after pass
  std::vector<std::uint8_t> neighbours;   // per such texel: bit k set when neighbour k was filled before
  std::vector<std::size_t> pass_start;    // texel[pass_start[p] .. pass_start[p + 1]) is pass p
};

// Throws InvalidInput for a margin outside [0, 4096].
PaddingPlan plan_padding(const TexelCoverage& coverage, int margin);

// Pads one plane of plan.width * plan.height values (row-major, row 0 at the bottom).
void apply_padding(const PaddingPlan& plan, std::span<float> plane);

// Every channel of `image`, `margin` passes (plan_padding + apply_padding).
void dilate(TexelImage& image, const TexelCoverage& coverage, int margin);

}  // namespace corrode
