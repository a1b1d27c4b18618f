// The share of the sheet eaten through, as the look reads it for holes and their rims
// (docs/look.md). The walk's texels each lose metal by their own visits, so single texels go
// through here and there, a texel in size at any resolution; steel does not part at a point, so a
// hole is where the walk's holes fill the surroundings (their share, smoothed over 0.6 mm, above
// one half), and its edge is that field's contour, the same at any resolution. Below that, the
// metal thinned round the holes: 0.45 x loss / thickness, which alone never opens a hole but marks
// the rim the look darkens. Metal cannot hang in a hole: a scrap of it smaller than kLooseScrap that
// holes and the sheet's own edges enclose falls out (one that reaches a UV seam may go on across
// it, so it stays). The walk's own holes (its mass balance, the
// report) are untouched.
#pragma once

#include <cstdint>
#include <vector>

namespace corrode {

inline constexpr double kHoleSmoothing = 0.6e-3;  // metres: the Gaussian's sigma
inline constexpr float kThinnedShare = 0.45f;     // loss / thickness's weight below the holes
inline constexpr double kLooseScrap = 30e-6;       // m^2: enclosed scraps below this fall out

// Maps of width x height texels, image order: `hole` is the walk's hole indicator (1 through, 0
// not) on the surface, `through` holds its loss / thickness on the way in, and coverage is 1 on
// the surface, 0 off it. Makes through max(smoothed indicator, kThinnedShare x loss / thickness),
// the taps off the surface left out (and 0 off the surface), with one map of scratch.
// sigma_texels: the smoothing in texels; texel_area: m^2 a texel stands for (the scraps' size);
// seam_texels: image indices, ascending, of the texels whose metal goes on across a UV seam
// (TexelSurface::seam_image_indices). Everywhere else a texel beside no surface is the sheet's edge.
void through_field(std::vector<float>& through, const std::vector<float>& hole, const std::vector<float>& coverage,
                   int width, int height, double sigma_texels, double texel_area,
                   const std::vector<std::uint32_t>& seam_texels);

}  // namespace corrode
