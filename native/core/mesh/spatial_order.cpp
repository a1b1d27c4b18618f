#include "core/mesh/spatial_order.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <string>

#include "core/util/errors.h"

namespace corrode {

namespace {

constexpr int kMaxBitsPerAxis = 5;  // 32^3 cells, codes of 15 bits

// Cells per axis as a power of two: 32, or fewer when there are fewer vertices than cells, so
// that a small mesh's count table stays small (32^3 counts are 128 KB, more than a 10k mesh's
// whole memory budget allows to spare).
int bits_per_axis(std::size_t vertices) {
  int bits = 1;
  while (bits < kMaxBitsPerAxis && (std::size_t{1} << (3 * (bits + 1))) <= vertices) ++bits;
  return bits;
}

// The 5 bits of x spread to every third bit (x4 .. x0 -> bits 12, 9, 6, 3, 0).
std::uint32_t spread_bits(std::uint32_t x) {
  x &= 0x1fu;
  x = (x | (x << 8)) & 0x100fu;
  x = (x | (x << 4)) & 0x10c3u;
  x = (x | (x << 2)) & 0x1249u;
  return x;
}

std::uint32_t cell(double x, double lo, double scale, std::uint32_t cells) {
  const double c = (x - lo) * scale;  // in [0, cells) for x in the bounds
  return std::min(cells - 1, static_cast<std::uint32_t>(std::max(0.0, c)));
}

}  // namespace

LargeVector<std::uint32_t> spatial_order(const SurfaceMesh& mesh) {
  const std::size_t n = mesh.vertex_count();
  const Vec3 lo = mesh.bounds_min(), hi = mesh.bounds_max();
  const int bits = bits_per_axis(n);
  const std::uint32_t cells = 1u << bits;
  const std::size_t all_cells = std::size_t{1} << (3 * bits);
  std::array<double, 3> scale{};
  for (int k = 0; k < 3; ++k) {
    const double extent = hi[k] - lo[k];
    scale[k] = extent > 0 ? cells / extent : 0.0;  // a flat axis: every vertex in cell 0
  }
  LargeVector<std::uint16_t> code(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 8192),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t v = r.begin(); v != r.end(); ++v) {
                        const Vec3& p = mesh.position(v);
                        code[v] = static_cast<std::uint16_t>(
                            spread_bits(cell(p.x, lo.x, scale[0], cells)) |
                            spread_bits(cell(p.y, lo.y, scale[1], cells)) << 1 |
                            spread_bits(cell(p.z, lo.z, scale[2], cells)) << 2);
                      }
                    });
  // A counting sort by cell: stable, so each cell keeps its vertices in index order.
  std::vector<std::uint32_t> start(all_cells + 1, 0);
  for (std::uint16_t c : code) ++start[c + 1];
  for (std::size_t c = 0; c < all_cells; ++c) start[c + 1] += start[c];
  LargeVector<std::uint32_t> order(n);
  for (std::size_t v = 0; v < n; ++v) order[start[code[v]]++] = static_cast<std::uint32_t>(v);
  return order;
}

std::span<const std::uint32_t> visit_order(const SurfaceMesh& mesh,
                                           std::span<const std::uint32_t> given,
                                           LargeVector<std::uint32_t>& storage) {
  if (given.empty() && mesh.vertex_count() > 0) {
    storage = spatial_order(mesh);
    return storage;
  }
  if (given.size() != mesh.vertex_count())
    throw InvalidInput("visit order: " + std::to_string(given.size()) + " entries for " +
                       std::to_string(mesh.vertex_count()) + " vertices");
  for (std::uint32_t v : given)
    if (v >= mesh.vertex_count())
      throw InvalidInput("visit order: vertex " + std::to_string(v) + " out of range");
  return given;
}

}  // namespace corrode
