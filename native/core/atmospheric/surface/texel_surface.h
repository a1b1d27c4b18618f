// The corrosion map of seed 001 sect. 3.2, laid on the object itself: the texels of its UV layout
// at a chosen resolution, each knowing the triangle it lies on, its true area in m^2 and its
// neighbours on the metal -- across UV seams too, so rust crosses a seam as it crosses the metal
// (ATMOSPHERIC-WALK.md "Texels on the surface, across seams").
//
// Neighbours of a texel: the 8 texels around it in UV whose triangles are the same or share a
// vertex with its own (so overlapping or abutting islands of distant parts never connect), and,
// along every mesh edge whose two triangles sit apart in UV, the texels facing each other across
// that edge (the edge's point mapped from one triangle's UVs to the other's).
//
// Memory, per texel of the map (the 2048^2 budget of docs/performance.md is 64 B a texel for the
// whole run): the raster (16 B), the image index of each texel and the texel at each image
// position (4 B each), and 2 B of links: the UV neighbours are implicit in the grid, one bit
// for each of the 8 around; only the few texels along seams keep an explicit list. Areas are
// not stored: a texel's area is its triangle's share (see area()).
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "core/atmospheric/surface/neighbour_list.h"
#include "core/bake/uv_rasterizer.h"
#include "core/mesh/surface_mesh.h"
#include "core/util/large_buffer.h"
#include "core/util/progress.h"

namespace corrode {

class TexelSurface {
 public:
  // uvs: per triangle corner, M * 3 * 2 floats; a square map of resolution^2 texels.
  // Throws InvalidInput when no texel centre falls on the mesh (no usable UV layout).
  TexelSurface(const SurfaceMesh& mesh, std::span<const float> uvs, int resolution, Progress::Span progress);

  int width() const { return coverage_.width; }
  int height() const { return coverage_.height; }
  const TexelCoverage& coverage() const { return coverage_; }

  // Texels on the surface, numbered 0..count()-1 in image order (row by row from v = 0). At most
  // 16384^2 image texels (the resolution's limit): 32-bit indices hold them all.
  std::size_t count() const { return image_index_.size(); }
  std::size_t image_index(std::size_t texel) const { return image_index_[texel]; }
  std::uint32_t triangle(std::size_t texel) const {
    return static_cast<std::uint32_t>(coverage_.triangle[image_index_[texel]]);
  }
  const float* barycentric(std::size_t texel) const { return &coverage_.barycentric[3 * image_index_[texel]]; }
  // True area of the metal the texel stands for: its triangle's area shared evenly among the
  // texels whose centres fall in it, plus the area of any triangle too small to hold a texel
  // centre that it adopted (so the texel areas add up to the whole mesh's area).
  double area(std::size_t texel) const {
    const std::uint32_t t = triangle(texel);
    return holds_adopter_[t] ? adopter_area(texel, t) : texel_share_[t];
  }
  double total_area() const { return total_area_; }
  // Texel index at an image position, or -1 where no triangle covers it.
  std::int64_t texel_at(std::size_t image_index) const { return texel_of_image_[image_index]; }

  // The neighbours of a texel, in a fixed order (the UV 8-neighbourhood row by row, then the
  // links across seams by texel index): f(std::uint32_t neighbour) for each.
  template <class F>
  void for_each_neighbour(std::size_t texel, F&& f) const {
    const std::uint16_t bits = links_[texel];
    if (bits & kGridBits) {
      const std::int64_t i = image_index_[texel];
      for (unsigned grid = bits & kGridBits; grid != 0; grid &= grid - 1)
        f(static_cast<std::uint32_t>(texel_of_image_[static_cast<std::size_t>(i + grid_offset_[std::countr_zero(grid)])]));
    }
    if (bits & kSeamBit)
      for (const std::uint32_t j : seam_neighbours(texel)) f(j);
  }
  NeighbourList neighbours(std::size_t texel) const {
    NeighbourList list;
    for_each_neighbour(texel, [&](std::uint32_t j) { list.push_back(j); });
    return list;
  }
  std::size_t neighbour_count(std::size_t texel) const {
    const std::uint16_t bits = links_[texel];
    return static_cast<std::size_t>(std::popcount(static_cast<unsigned>(bits & kGridBits))) +
           (bits & kSeamBit ? seam_neighbours(texel).size() : 0);
  }
  // Texels on triangle t (0 for triangles smaller than a texel).
  std::size_t texel_count(std::size_t t) const { return texel_count_[t]; }
  // The texel on triangle t nearest to the point with barycentrics (b0, b1, b2) in UV; for a
  // triangle too small to hold a texel centre, the texel that adopted it (-1 if none did).
  std::int64_t texel_near(std::size_t t, double b0, double b1, double b2) const;
  // For a triangle without texels, the texel that carries its area (-1: none, or it has texels).
  std::int64_t adopted(std::size_t t) const { return adopted_[t]; }

  std::size_t seam_links() const { return seam_links_; }
  // Image indices of the texels with links across a seam, ascending (gone with the links).
  std::vector<std::uint32_t> seam_image_indices() const;
  // Texel centres that fell in more than one triangle's UVs (overlapping islands: each texel
  // keeps the lowest triangle; the area of the others is lost to the map, so warn the user).
  std::size_t overlapping_texels() const { return overlapping_texels_; }
  // Area of the triangles no texel holds or adopted (UVs far from every island), m^2.
  double uncovered_area() const { return uncovered_area_; }

  // Frees what only the walk needs (the links and the image -> texel map) once it is over, so the
  // maps of the run fit where they were: afterwards neighbours, texel_at and texel_near are gone;
  // texels, triangles, barycentrics and areas stay.
  void release_walk_structures();

 private:
  static constexpr std::uint16_t kGridBits = 0xff;  // one bit per UV neighbour (grid_offset_)
  static constexpr std::uint16_t kSeamBit = 0x100;  // the texel has links across a seam

  void build_texels(const SurfaceMesh& mesh);
  void build_neighbours(const SurfaceMesh& mesh, std::span<const float> uvs);
  std::int64_t nearest_texel_on(std::uint32_t t, double px, double py) const;
  double adopter_area(std::size_t texel, std::uint32_t t) const;
  std::span<const std::uint32_t> seam_neighbours(std::size_t texel) const;

  TexelCoverage coverage_;
  LargeVector<std::uint32_t> image_index_;
  LargeVector<std::int32_t> texel_of_image_;
  std::vector<double> texel_share_;           // per triangle: its area / its texels
  std::vector<std::uint32_t> texel_count_;    // per triangle
  std::vector<std::uint8_t> holds_adopter_;   // per triangle: one of its texels adopted a triangle
  std::vector<std::pair<std::uint32_t, double>> adopter_areas_;  // (texel, whole area), by texel
  double total_area_ = 0;
  LargeVector<std::uint16_t> links_;          // per texel: kGridBits, kSeamBit
  std::array<std::int64_t, 8> grid_offset_{};  // image offsets of the 8 around, row by row
  // Links across seams of the texels with kSeamBit: seam_texels_ sorted, their rows in CSR.
  std::vector<std::uint32_t> seam_texels_;
  std::vector<std::uint32_t> seam_start_;
  std::vector<std::uint32_t> seam_index_;
  std::vector<std::int64_t> adopted_;  // per triangle without texels: the texel carrying its area
  std::vector<float> uvs_;  // texel units, per triangle corner
  std::size_t seam_links_ = 0;
  std::size_t overlapping_texels_ = 0;
  double uncovered_area_ = 0;
};

}  // namespace corrode
