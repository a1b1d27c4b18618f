// A uniform grid of cells over a bounding box for radius queries among points on a surface, with
// points inserted one at a time (dart throwing accepts samples while it queries). Cells are at
// least `cell` wide and grow when the box would need more than `max_cells` of them, so memory
// stays bounded for long thin objects; queries stay exact either way. A surface passes through few
// of the cells, so their list heads are stored in blocks of 4^3 cells made only where a point
// falls: memory follows the points, not the box's volume.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/math/vec3.h"

namespace corrode {

class PointGrid {
 public:
  PointGrid(const Vec3& lo, const Vec3& hi, double cell, std::size_t max_cells = std::size_t{1} << 23)
      : lo_(lo), cell_(cell) {
    const Vec3 extent = hi - lo;
    for (;;) {
      for (int a = 0; a < 3; ++a)
        dims_[a] = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(extent[a] / cell_)));
      const double cells = static_cast<double>(dims_[0]) * static_cast<double>(dims_[1]) *
                           static_cast<double>(dims_[2]);
      if (cells <= static_cast<double>(max_cells)) break;
      cell_ *= 1.25;
    }
    for (int a = 0; a < 3; ++a) block_dims_[a] = (dims_[a] + kBlock - 1) / kBlock;
    block_.assign(static_cast<std::size_t>(block_dims_[0] * block_dims_[1] * block_dims_[2]), -1);
  }

  // Room for `points` insertions without growing.
  void reserve(std::size_t points) {
    ids_.reserve(points);
    next_.reserve(points);
  }

  // Adds point `id` at p (ids may repeat or come in any order).
  void insert(std::uint32_t id, const Vec3& p) {
    std::int32_t& head = head_for_insert(coord(p, 0), coord(p, 1), coord(p, 2));
    ids_.push_back(id);
    next_.push_back(head);
    head = static_cast<std::int32_t>(ids_.size() - 1);
  }

  // Calls f(id) for every inserted point in the cells overlapping the cube of half-side radius
  // around p (a superset of the ball; callers test the distance). Order is fixed by the insertions.
  template <class F>
  void for_each_near(const Vec3& p, double radius, F&& f) const {
    std::int64_t from[3], to[3];
    for (int a = 0; a < 3; ++a) {
      from[a] = clamp_cell(static_cast<std::int64_t>(std::floor((p[a] - radius - lo_[a]) / cell_)), a);
      to[a] = clamp_cell(static_cast<std::int64_t>(std::floor((p[a] + radius - lo_[a]) / cell_)), a);
    }
    for (std::int64_t z = from[2]; z <= to[2]; ++z)
      for (std::int64_t y = from[1]; y <= to[1]; ++y)
        for (std::int64_t x = from[0]; x <= to[0]; ++x)
          for (std::int32_t s = head_at(x, y, z); s >= 0; s = next_[static_cast<std::size_t>(s)])
            f(ids_[static_cast<std::size_t>(s)]);
  }

  double cell_size() const { return cell_; }

 private:
  std::int64_t clamp_cell(std::int64_t c, int a) const { return std::clamp<std::int64_t>(c, 0, dims_[a] - 1); }
  std::int64_t coord(const Vec3& p, int a) const {
    return clamp_cell(static_cast<std::int64_t>(std::floor((p[a] - lo_[a]) / cell_)), a);
  }
  static constexpr std::int64_t kBlock = 4;  // cells per block edge
  static constexpr std::size_t kBlockCells = kBlock * kBlock * kBlock;
  std::size_t block_index(std::int64_t x, std::int64_t y, std::int64_t z) const {
    return static_cast<std::size_t>(((z / kBlock) * block_dims_[1] + y / kBlock) * block_dims_[0] + x / kBlock);
  }
  static std::size_t in_block(std::int64_t x, std::int64_t y, std::int64_t z) {
    return static_cast<std::size_t>(((z % kBlock) * kBlock + y % kBlock) * kBlock + x % kBlock);
  }
  // The first point of cell (x, y, z) in its list, -1 for none.
  std::int32_t head_at(std::int64_t x, std::int64_t y, std::int64_t z) const {
    const std::int32_t b = block_[block_index(x, y, z)];
    return b < 0 ? -1 : heads_[static_cast<std::size_t>(b) * kBlockCells + in_block(x, y, z)];
  }
  std::int32_t& head_for_insert(std::int64_t x, std::int64_t y, std::int64_t z) {
    std::int32_t& b = block_[block_index(x, y, z)];
    if (b < 0) {
      b = static_cast<std::int32_t>(heads_.size() / kBlockCells);
      heads_.resize(heads_.size() + kBlockCells, -1);
    }
    return heads_[static_cast<std::size_t>(b) * kBlockCells + in_block(x, y, z)];
  }

  Vec3 lo_;
  double cell_;
  std::int64_t dims_[3] = {1, 1, 1};
  std::int64_t block_dims_[3] = {1, 1, 1};
  std::vector<std::int32_t> block_;  // per block: its number in heads_, -1 until a point falls in it
  std::vector<std::int32_t> heads_;  // kBlockCells list heads per block made
  std::vector<std::int32_t> next_;
  std::vector<std::uint32_t> ids_;
};

}  // namespace corrode
