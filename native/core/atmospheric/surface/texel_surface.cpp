#include "core/atmospheric/surface/texel_surface.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <unordered_map>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/util/errors.h"
#include "core/util/release_storage.h"

namespace corrode {

namespace {

constexpr float kMaxUv = 1e4f;  // largest |u| or |v| accepted

bool share_vertex(const Triangle& a, const Triangle& b) {
  for (std::uint32_t x : a)
    for (std::uint32_t y : b)
      if (x == y) return true;
  return false;
}

Vec3 texel_point(const SurfaceMesh& mesh, std::uint32_t t, const float* b) {
  const Triangle& tri = mesh.triangle(t);
  return mesh.position(tri[0]) * static_cast<double>(b[0]) + mesh.position(tri[1]) * static_cast<double>(b[1]) +
         mesh.position(tri[2]) * static_cast<double>(b[2]);
}

}  // namespace

TexelSurface::TexelSurface(const SurfaceMesh& mesh, std::span<const float> uvs, int resolution,
                           Progress::Span progress) {
  if (resolution < 8 || resolution > 16384)
    throw InvalidInput("map resolution must be in [8, 16384] texels per side, got " + std::to_string(resolution));
  // UVs far outside the unit square hold no texel, and in texel units they must stay well inside
  // an int (texel indices, windows): anything beyond +-1e4 is refused rather than overflowed.
  for (std::size_t i = 0; i < uvs.size(); ++i)
    if (!(std::fabs(uvs[i]) <= kMaxUv))
      throw InvalidInput("uv of triangle " + std::to_string(i / 6) + " is " +
                         (std::isfinite(uvs[i]) ? "beyond +-1e4" : "not finite"));
  coverage_ = rasterize_uvs(mesh, uvs, resolution, resolution, progress.head(0.4));
  uvs_.resize(uvs.size());
  for (std::size_t i = 0; i < uvs.size(); ++i) uvs_[i] = uvs[i] * static_cast<float>(i % 2 == 0 ? coverage_.width : coverage_.height);
  build_texels(mesh);
  if (count() == 0)
    throw InvalidInput("the UV layout covers no texel of a " + std::to_string(resolution) +
                       "^2 map: unwrap the mesh (UVs inside the unit square) or raise the resolution");
  progress.report(0.6);
  build_neighbours(mesh, uvs);
  progress.report(1.0);
}

void TexelSurface::build_texels(const SurfaceMesh& mesh) {
  const std::size_t image_size = coverage_.triangle.size();
  const std::size_t m = mesh.triangle_count();
  // Texels in image order: a block's count, their running sum, then each block numbers its own,
  // in parallel (each page of the index arrays first touched by the thread that fills it).
  const auto is_texel = [&](std::size_t i) {
    const std::int32_t t = coverage_.triangle[i];
    return t >= 0 && !mesh.is_degenerate(static_cast<std::size_t>(t));  // zero-area metal holds no mass
  };
  constexpr std::size_t kBlock = 1 << 16;
  const std::size_t blocks = (image_size + kBlock - 1) / kBlock;
  std::vector<std::size_t> block_start(blocks + 1, 0);
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t b) {
    std::size_t count = 0;
    for (std::size_t i = b * kBlock; i < std::min(image_size, (b + 1) * kBlock); ++i) count += is_texel(i);
    block_start[b + 1] = count;
  });
  for (std::size_t b = 0; b < blocks; ++b) block_start[b + 1] += block_start[b];
  texel_of_image_.resize(image_size);
  image_index_.resize(block_start[blocks]);
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t b) {
    std::size_t k = block_start[b];
    for (std::size_t i = b * kBlock; i < std::min(image_size, (b + 1) * kBlock); ++i) {
      if (!is_texel(i)) {
        texel_of_image_[i] = -1;
        continue;
      }
      texel_of_image_[i] = static_cast<std::int32_t>(k);
      image_index_[k++] = static_cast<std::uint32_t>(i);
    }
  });
  const std::size_t n = count();
  texel_count_.assign(m, 0);
  for (std::size_t k = 0; k < n; ++k) ++texel_count_[triangle(k)];

  // Each covered triangle's true area is shared evenly by its texels, so the texel areas add up
  // exactly to the metal the map stands for and the mass balance of ATMOSPHERIC-WALK.md holds.
  texel_share_.assign(m, 0.0);
  holds_adopter_.assign(m, 0);
  adopter_areas_.clear();
  total_area_ = 0;
  uncovered_area_ = 0;
  for (std::size_t t = 0; t < m; ++t) {
    if (texel_count_[t] == 0) continue;
    texel_share_[t] = mesh.triangle_area(t) / static_cast<double>(texel_count_[t]);
    total_area_ += mesh.triangle_area(t);
  }
  // Triangles smaller than a texel hold no texel centre. Their metal is still there: each is
  // adopted by the nearest texel of a triangle sharing one of its corners (else the nearest texel
  // around it in UV), which carries its area, so fine meshes lose no mass to the map.
  adopted_.assign(m, -1);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> adoptions;  // (texel, triangle it adopts)
  const int w = coverage_.width, h = coverage_.height;
  for (std::size_t t = 0; t < m; ++t) {
    if (texel_count_[t] != 0 || mesh.is_degenerate(t)) continue;
    const float* c = &uvs_[t * 6];
    const double px = (c[0] + c[2] + c[4]) / 3.0, py = (c[1] + c[3] + c[5]) / 3.0;
    // Clamped before the cast: a UV far outside the square must not overflow an int.
    const int cx = static_cast<int>(std::clamp(std::floor(px), -8.0, w + 8.0));
    const int cy = static_cast<int>(std::clamp(std::floor(py), -8.0, h + 8.0));
    std::int64_t best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    bool best_shares = false;
    for (int y = std::max(0, cy - 3); y <= std::min(h - 1, cy + 3); ++y)
      for (int x = std::max(0, cx - 3); x <= std::min(w - 1, cx + 3); ++x) {
        const std::int64_t k = texel_of_image_[static_cast<std::size_t>(y) * w + x];
        if (k < 0) continue;
        const bool shares = share_vertex(mesh.triangle(t), mesh.triangle(triangle(static_cast<std::size_t>(k))));
        const double d = (x + 0.5 - px) * (x + 0.5 - px) + (y + 0.5 - py) * (y + 0.5 - py);
        if ((shares && !best_shares) || (shares == best_shares && d < best_d)) best = k, best_d = d, best_shares = shares;
      }
    if (best < 0) {
      uncovered_area_ += mesh.triangle_area(t);
      continue;
    }
    adopted_[t] = best;
    adoptions.emplace_back(static_cast<std::uint32_t>(best), static_cast<std::uint32_t>(t));
    total_area_ += mesh.triangle_area(t);
  }
  // An adopting texel's area: its share, then the areas it adopted in triangle order.
  std::stable_sort(adoptions.begin(), adoptions.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [k, t] : adoptions) {
    if (adopter_areas_.empty() || adopter_areas_.back().first != k) {
      adopter_areas_.emplace_back(k, texel_share_[triangle(k)]);
      holds_adopter_[triangle(k)] = 1;
    }
    adopter_areas_.back().second += mesh.triangle_area(t);
  }

  // Overlapping islands: count texel centres that a second triangle's UVs also contain.
  overlapping_texels_ = 0;
  for (std::size_t t = 0; t < m; ++t) {
    const float* c = &uvs_[t * 6];
    const double area = (c[2] - c[0]) * static_cast<double>(c[5] - c[1]) - (c[4] - c[0]) * static_cast<double>(c[3] - c[1]);
    if (!(std::fabs(area) > 1e-12)) continue;
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({c[0], c[2], c[4]}) - 0.5f)));
    const int x1 = std::min(w - 1, static_cast<int>(std::ceil(std::max({c[0], c[2], c[4]}) - 0.5f)));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({c[1], c[3], c[5]}) - 0.5f)));
    const int y1 = std::min(h - 1, static_cast<int>(std::ceil(std::max({c[1], c[3], c[5]}) - 0.5f)));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * w + x;
        if (coverage_.triangle[i] < 0 || coverage_.triangle[i] == static_cast<std::int32_t>(t)) continue;
        const double cx = x + 0.5, cy = y + 0.5;
        const double w0 = ((c[2] - cx) * (c[5] - cy) - (c[4] - cx) * (c[3] - cy)) / area;
        const double w1 = ((c[4] - cx) * (c[1] - cy) - (c[0] - cx) * (c[5] - cy)) / area;
        // Strictly inside: a centre on an edge shared with the texel's own triangle is no overlap.
        if (w0 > 1e-6 && w1 > 1e-6 && 1.0 - w0 - w1 > 1e-6) ++overlapping_texels_;
      }
  }
}

std::int64_t TexelSurface::nearest_texel_on(std::uint32_t t, double px, double py) const {
  // Search a growing window around the point for the nearest texel centre on triangle t.
  const int w = coverage_.width, h = coverage_.height;
  const int cx = static_cast<int>(std::clamp(std::floor(px), -8.0, w + 8.0));
  const int cy = static_cast<int>(std::clamp(std::floor(py), -8.0, h + 8.0));
  for (int radius = 1; radius <= 2; ++radius) {
    std::int64_t best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (int y = std::max(0, cy - radius); y <= std::min(h - 1, cy + radius); ++y)
      for (int x = std::max(0, cx - radius); x <= std::min(w - 1, cx + radius); ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * w + x;
        if (coverage_.triangle[i] != static_cast<std::int32_t>(t) || texel_of_image_[i] < 0) continue;
        const double d = (x + 0.5 - px) * (x + 0.5 - px) + (y + 0.5 - py) * (y + 0.5 - py);
        if (d < best_d) best_d = d, best = texel_of_image_[i];
      }
    if (best >= 0) return best;
  }
  return -1;
}

std::int64_t TexelSurface::texel_near(std::size_t t, double b0, double b1, double b2) const {
  const float* c = &uvs_[t * 6];
  const double px = b0 * c[0] + b1 * c[2] + b2 * c[4], py = b0 * c[1] + b1 * c[3] + b2 * c[5];
  if (texel_count_[t] == 0) return adopted_[t];
  const std::int64_t near = nearest_texel_on(static_cast<std::uint32_t>(t), px, py);
  if (near >= 0) return near;
  // A point far from its triangle's texel centres (a long thin triangle): the nearest of them,
  // searched in image order over the triangle's UV box (a texel beyond the box by a rounding
  // is still inside it grown by one).
  const int w = coverage_.width, h = coverage_.height;
  const auto clamped = [](double value, int size) { return static_cast<int>(std::clamp(value, 0.0, size - 1.0)); };
  const int x0 = clamped(std::floor(std::min({c[0], c[2], c[4]})) - 1, w), x1 = clamped(std::ceil(std::max({c[0], c[2], c[4]})) + 1, w);
  const int y0 = clamped(std::floor(std::min({c[1], c[3], c[5]})) - 1, h), y1 = clamped(std::ceil(std::max({c[1], c[3], c[5]})) + 1, h);
  std::int64_t best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      if (coverage_.triangle[i] != static_cast<std::int32_t>(t) || texel_of_image_[i] < 0) continue;
      const double d = (x + 0.5 - px) * (x + 0.5 - px) + (y + 0.5 - py) * (y + 0.5 - py);
      if (d < best_d) best_d = d, best = texel_of_image_[i];
    }
  return best;
}

void TexelSurface::build_neighbours(const SurfaceMesh& mesh, std::span<const float> uvs) {
  const int w = coverage_.width, h = coverage_.height;
  const std::size_t n = count();
  std::vector<std::pair<std::uint32_t, std::uint32_t>> seam;  // (texel, texel across), both ways

  // Across UV seams: every mesh edge used by two triangles whose UVs for it differ.
  std::unordered_map<std::uint64_t, std::uint32_t> first_triangle_of_edge;
  first_triangle_of_edge.reserve(mesh.triangle_count() * 2);
  const auto corner_uv_matches = [&](std::uint32_t t1, int k1, std::uint32_t t2, int k2) {
    const double tolerance = 1e-6;
    return std::fabs(uvs[t1 * 6 + 2 * k1] - uvs[t2 * 6 + 2 * k2]) < tolerance &&
           std::fabs(uvs[t1 * 6 + 2 * k1 + 1] - uvs[t2 * 6 + 2 * k2 + 1]) < tolerance;
  };
  const auto corner_of = [&](std::uint32_t t, std::uint32_t v) {
    const Triangle& tri = mesh.triangle(t);
    return tri[0] == v ? 0 : tri[1] == v ? 1 : 2;
  };
  seam_links_ = 0;
  for (std::uint32_t t = 0; t < mesh.triangle_count(); ++t) {
    if (mesh.is_degenerate(t)) continue;
    const Triangle& tri = mesh.triangle(t);
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t a = tri[e], b = tri[(e + 1) % 3];
      const std::uint64_t key = (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
      const auto [it, inserted] = first_triangle_of_edge.emplace(key, t);
      if (inserted) continue;
      const std::uint32_t other = it->second;
      const int a1 = corner_of(t, a), b1 = corner_of(t, b), a2 = corner_of(other, a), b2 = corner_of(other, b);
      if (corner_uv_matches(t, a1, other, a2) && corner_uv_matches(t, b1, other, b2)) continue;  // not a seam
      const float* u1 = &uvs_[t * 6];
      const float* u2 = &uvs_[static_cast<std::size_t>(other) * 6];
      const double len1 = std::hypot(u1[2 * b1] - u1[2 * a1], u1[2 * b1 + 1] - u1[2 * a1 + 1]);
      const double len2 = std::hypot(u2[2 * b2] - u2[2 * a2], u2[2 * b2 + 1] - u2[2 * a2 + 1]);
      const int samples = std::min(1 << 16, static_cast<int>(std::ceil(2 * std::max(len1, len2))) + 1);
      for (int s = 0; s < samples; ++s) {
        // The same point of the shared edge, seen in each triangle's UVs, nudged a little
        // inside each so the nearest texel is one of its own.
        const double f = (s + 0.5) / samples;
        const auto inside_point = [&](const float* u, int ka, int kb) {
          // The point of the edge, moved half a texel towards the opposite corner.
          const int kc = 3 - ka - kb;
          const double px = u[2 * ka] + f * (u[2 * kb] - u[2 * ka]), py = u[2 * ka + 1] + f * (u[2 * kb + 1] - u[2 * ka + 1]);
          const double dx = u[2 * kc] - px, dy = u[2 * kc + 1] - py, d = std::hypot(dx, dy);
          const double step = d > 0 ? std::min(0.5, 0.5 * d) / d : 0.0;
          return std::pair<double, double>(px + dx * step, py + dy * step);
        };
        const auto [x1, y1] = inside_point(u1, a1, b1);
        const auto [x2, y2] = inside_point(u2, a2, b2);
        const std::int64_t p = nearest_texel_on(t, x1, y1), q = nearest_texel_on(other, x2, y2);
        if (p < 0 || q < 0 || p == q) continue;
        seam.emplace_back(static_cast<std::uint32_t>(p), static_cast<std::uint32_t>(q));
        seam.emplace_back(static_cast<std::uint32_t>(q), static_cast<std::uint32_t>(p));
      }
    }
  }

  std::sort(seam.begin(), seam.end());
  seam.erase(std::unique(seam.begin(), seam.end()), seam.end());

  // The UV 8-neighbourhood filtered to the metal, one bit per direction; each texel's bits a
  // pure function of the texel, so they are the same on any number of threads. These links go
  // both ways: the test below is symmetric in the two texels.
  for (int b = 0, dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx)
      if (dx != 0 || dy != 0) grid_offset_[static_cast<std::size_t>(b++)] = static_cast<std::int64_t>(dy) * w + dx;
  links_.resize(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t k = range.begin(); k != range.end(); ++k) {
      std::uint16_t bits = 0;
      const std::size_t i = image_index_[k];
      const int x = static_cast<int>(i % w), y = static_cast<int>(i / w);
      const std::uint32_t t = triangle(k);
      const Triangle& tri = mesh.triangle(t);
      const Vec3 pk = texel_point(mesh, t, barycentric(k));
      const double area_k = area(k);
      for (int b = 0, dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0) continue;
          const int bit = b++;
          if (x + dx < 0 || y + dy < 0 || x + dx >= w || y + dy >= h) continue;
          const std::int64_t j = texel_of_image_[static_cast<std::size_t>(y + dy) * w + (x + dx)];
          if (j < 0) continue;
          const std::uint32_t tj = triangle(static_cast<std::size_t>(j));
          bool adjacent = tj == t || share_vertex(tri, mesh.triangle(tj));
          if (!adjacent) {
            // Triangles finer than a texel: neighbours in UV that are also neighbours on the metal.
            const double reach = 2.0 * std::sqrt(std::max(area_k, area(static_cast<std::size_t>(j))));
            adjacent = length(texel_point(mesh, tj, barycentric(static_cast<std::size_t>(j))) - pk) <= reach;
          }
          if (adjacent) bits = static_cast<std::uint16_t>(bits | (1u << bit));
        }
      links_[k] = bits;
    }
  });

  // Across seams: a texel's links after its UV ones, by texel index, not repeating a UV link,
  // while its row has room (kMaxNeighbours). The walk keeps a texel's count of clean neighbours
  // by the rows of the texels around it, so a one-sided link (a row full before all its seam
  // links fit) would leave a texel on the frontier with no clean neighbour to spread to:
  // one-sided links are dropped.
  std::vector<std::uint32_t> offered_texels, offered_start{0}, offered;  // the rows before that
  for (std::size_t e = 0; e < seam.size();) {
    const std::uint32_t k = seam[e].first;
    const NeighbourList grid = neighbours(k);
    std::size_t row = grid.size();
    for (; e < seam.size() && seam[e].first == k; ++e) {
      const std::uint32_t j = seam[e].second;
      if (row < kMaxNeighbours && std::find(grid.begin(), grid.end(), j) == grid.end()) offered.push_back(j), ++row;
    }
    offered_texels.push_back(k);
    offered_start.push_back(static_cast<std::uint32_t>(offered.size()));
  }
  const auto offers = [&](std::uint32_t from, std::uint32_t to) {
    const auto it = std::lower_bound(offered_texels.begin(), offered_texels.end(), from);
    if (it == offered_texels.end() || *it != from) return false;
    const std::size_t r = static_cast<std::size_t>(it - offered_texels.begin());
    return std::binary_search(offered.begin() + offered_start[r], offered.begin() + offered_start[r + 1], to);
  };
  seam_texels_.clear();
  seam_start_.assign(1, 0);
  seam_index_.clear();
  seam_links_ = 0;
  for (std::size_t r = 0; r < offered_texels.size(); ++r) {
    const std::uint32_t k = offered_texels[r];
    const std::size_t before = seam_index_.size();
    for (std::size_t e = offered_start[r]; e < offered_start[r + 1]; ++e) {
      const std::uint32_t j = offered[e];
      if (!offers(j, k)) continue;
      seam_index_.push_back(j);
      // Links across seams that UV neighbourhoods did not already hold, each pair once.
      const std::size_t i = image_index_[k], ij = image_index_[j];
      const long dx = static_cast<long>(i % w) - static_cast<long>(ij % w), dy = static_cast<long>(i / w) - static_cast<long>(ij / w);
      if (j > k && (std::labs(dx) > 1 || std::labs(dy) > 1)) ++seam_links_;
    }
    if (seam_index_.size() == before) continue;
    seam_texels_.push_back(k);
    seam_start_.push_back(static_cast<std::uint32_t>(seam_index_.size()));
    links_[k] = static_cast<std::uint16_t>(links_[k] | kSeamBit);
  }
}

double TexelSurface::adopter_area(std::size_t texel, std::uint32_t t) const {
  const auto it = std::lower_bound(adopter_areas_.begin(), adopter_areas_.end(), texel,
                                   [](const auto& entry, std::size_t k) { return entry.first < k; });
  return it != adopter_areas_.end() && it->first == texel ? it->second : texel_share_[t];
}

std::span<const std::uint32_t> TexelSurface::seam_neighbours(std::size_t texel) const {
  const auto it = std::lower_bound(seam_texels_.begin(), seam_texels_.end(), texel);
  const std::size_t r = static_cast<std::size_t>(it - seam_texels_.begin());
  return {seam_index_.data() + seam_start_[r], seam_index_.data() + seam_start_[r + 1]};
}

std::vector<std::uint32_t> TexelSurface::seam_image_indices() const {
  std::vector<std::uint32_t> images(seam_texels_.size());
  for (std::size_t r = 0; r < seam_texels_.size(); ++r) images[r] = static_cast<std::uint32_t>(image_index_[seam_texels_[r]]);
  return images;
}

void TexelSurface::release_walk_structures() {
  // Swapped with an empty one to free the storage (= {} would only clear it).
  release_storage(links_);
  release_storage(texel_of_image_);
  release_storage(seam_texels_);
  release_storage(seam_start_);
  release_storage(seam_index_);
}

}  // namespace corrode
