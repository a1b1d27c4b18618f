#include "core/atmospheric/surface/texel_surface.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/atmospheric/surface/uv_test_meshes.h"
#include "core/util/errors.h"

namespace corrode {
namespace {

TexelSurface surface_of(const uv_test::UvMesh& m, int resolution) {
  Progress progress;
  return TexelSurface(m.mesh, m.uvs, resolution, Progress::Span(progress, 0, 1, "texels"));
}

bool linked(const TexelSurface& s, std::size_t a, std::size_t b) {
  const auto n = s.neighbours(a);
  return std::find(n.begin(), n.end(), b) != n.end();
}

TEST(TexelSurface, TexelAreasAddUpToTheMetal) {
  const auto m = uv_test::uv_plane(2.0, 8);
  const TexelSurface s = surface_of(m, 64);
  EXPECT_EQ(s.count(), 64u * 64u);
  double sum = 0;
  for (std::size_t k = 0; k < s.count(); ++k) sum += s.area(k);
  EXPECT_NEAR(sum, 4.0, 1e-9);
  EXPECT_NEAR(s.total_area(), 4.0, 1e-9);
  EXPECT_EQ(s.seam_links(), 0u);
  EXPECT_EQ(s.overlapping_texels(), 0u);
}

TEST(TexelSurface, TrianglesFinerThanATexelKeepTheirArea) {
  const auto m = uv_test::uv_plane(1.0, 64);  // 8192 triangles on 32^2 texels
  const TexelSurface s = surface_of(m, 32);
  EXPECT_NEAR(s.total_area(), 1.0, 1e-9);
  EXPECT_EQ(s.uncovered_area(), 0.0);
  double sum = 0;
  std::size_t adopted = 0;
  for (std::size_t k = 0; k < s.count(); ++k) sum += s.area(k);
  for (std::size_t t = 0; t < m.mesh.triangle_count(); ++t) {
    if (s.texel_count(t) != 0) continue;
    ++adopted;
    const std::int64_t k = s.adopted(t);
    ASSERT_GE(k, 0) << t;
    EXPECT_GE(s.texel_near(t, 0.3, 0.3, 0.4), 0);
  }
  EXPECT_GT(adopted, 4000u);
  EXPECT_NEAR(sum, 1.0, 1e-9);
}

TEST(TexelSurface, NeighboursAreTheEightAroundAndSymmetric) {
  const auto m = uv_test::uv_plane(1.0, 4);
  const TexelSurface s = surface_of(m, 32);
  const std::size_t centre = static_cast<std::size_t>(s.texel_at(16 * 32 + 16));
  EXPECT_EQ(s.neighbours(centre).size(), 8u);
  const std::size_t corner = static_cast<std::size_t>(s.texel_at(0));
  EXPECT_EQ(s.neighbours(corner).size(), 3u);
  for (std::size_t k = 0; k < s.count(); ++k)
    for (std::uint32_t j : s.neighbours(k)) ASSERT_TRUE(linked(s, j, k)) << k << " -> " << j;
}

TEST(TexelSurface, TexelsFacingAcrossAUvSeamAreNeighbours) {
  const auto m = uv_test::uv_plane(1.0, 8, /*seam=*/true);
  const int res = 64;
  const TexelSurface s = surface_of(m, res);
  EXPECT_GT(s.seam_links(), 40u);  // about two links per texel row along the cut
  // The left island ends at u = 0.45 (texel column ~28), the right one's cut edge is at u = 1
  // (column 63): a texel at the left edge's end must see one at column 62..63 on the same row.
  for (int y : {10, 32, 50}) {
    const std::int64_t left = s.texel_at(static_cast<std::size_t>(y) * res + 28);
    ASSERT_GE(left, 0);
    bool crosses = false;
    for (std::uint32_t j : s.neighbours(static_cast<std::size_t>(left))) {
      const std::size_t i = s.image_index(j);
      const int x = static_cast<int>(i % res), row = static_cast<int>(i / res);
      crosses |= x >= 62 && std::abs(row - y) <= 1;
    }
    EXPECT_TRUE(crosses) << "row " << y;
  }
}

TEST(TexelSurface, OverlappingIslandsOfDistantPartsNeverConnect) {
  // Two unit squares 5 m apart sharing one UV layout: same texels claimed twice.
  std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {5, 0, 0}, {6, 0, 0}, {6, 1, 0}, {5, 1, 0}};
  std::vector<Triangle> t = {{{0, 1, 2}}, {{0, 2, 3}}, {{4, 5, 6}}, {{4, 6, 7}}};
  std::vector<float> uv = {0, 0, 1, 0, 1, 1, 0, 0, 1, 1, 0, 1, 0, 0, 1, 0, 1, 1, 0, 0, 1, 1, 0, 1};
  // Shift the second square's UVs by half a texel column so texels of both islands interleave.
  const int res = 16;
  for (std::size_t k = 12; k < uv.size(); k += 2) uv[k] = uv[k] * 0.5f + 0.5f;
  for (std::size_t k = 0; k < 12; k += 2) uv[k] = uv[k] * 0.5f + 0.25f;
  const uv_test::UvMesh m{SurfaceMesh(std::move(p), std::move(t)), uv};
  const TexelSurface s = surface_of(m, res);
  EXPECT_GT(s.overlapping_texels(), 0u);
  for (std::size_t k = 0; k < s.count(); ++k)
    for (std::uint32_t j : s.neighbours(k)) ASSERT_EQ(s.triangle(k) / 2, s.triangle(j) / 2) << k << " " << j;
}

TEST(TexelSurface, TexelNearFindsATexelOfThatTriangle) {
  const auto m = uv_test::uv_plane(1.0, 4);
  const TexelSurface s = surface_of(m, 32);
  for (std::size_t t = 0; t < m.mesh.triangle_count(); ++t) {
    const std::int64_t k = s.texel_near(t, 0.2, 0.3, 0.5);
    ASSERT_GE(k, 0);
    EXPECT_EQ(s.triangle(static_cast<std::size_t>(k)), t);
  }
}

TEST(TexelSurface, EveryLinkGoesBothWaysEvenWhereSeamsCrowd) {
  // Folded, overlapping UV islands on a small map give texels more seam links than a row holds;
  // the rows must still agree (found by fuzzing, tests/fuzz/fuzz_atmospheric.cpp).
  const uv_test::UvMesh m = uv_test::crowded_seams();
  for (const int resolution : {8, 16, 32, 44, 64}) {
    const TexelSurface s = surface_of(m, resolution);
    for (std::size_t k = 0; k < s.count(); ++k)
      for (const std::uint32_t j : s.neighbours(k)) {
        ASSERT_NE(j, k);
        ASSERT_TRUE(linked(s, j, k)) << resolution << ": " << k << " -> " << j << " only";
      }
  }
}

// A fingerprint of every texel's neighbours, in order (FNV-1a over the count and the texels).
std::uint64_t neighbour_fingerprint(const TexelSurface& s, std::size_t& links) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  const auto add = [&](std::uint64_t x) {
    for (int b = 0; b < 8; ++b) h = (h ^ ((x >> (8 * b)) & 0xff)) * 0x100000001b3ull;
  };
  links = 0;
  for (std::size_t k = 0; k < s.count(); ++k) {
    const NeighbourList n = s.neighbours(k);
    add(n.size());
    links += n.size();
    for (const std::uint32_t j : n) add(j);
  }
  return h;
}

TEST(TexelSurface, GridBitsAndSeamRowsGiveTheNeighbourListsOfExplicitRows) {
  // The fingerprints of the neighbour lists as explicit compressed rows (one list per texel,
  // UV neighbours then seam links) gave them on these meshes: the grid bits and the seam rows
  // must give the same neighbours in the same order (the walk's random choices depend on it).
  struct Case {
    const char* mesh;
    int resolution;
    std::uint64_t fingerprint;
    std::size_t links, seam_links;
  };
  const Case cases[] = {
      {"plane4", 32, 0xd9ba671038b63bc5ull, 7812, 0},      {"plane64", 32, 0xd9ba671038b63bc5ull, 7812, 0},
      {"seam8", 16, 0x1186e2061cce95c5ull, 1540, 8},       {"seam8", 64, 0x90de9fbffc568fb2ull, 28812, 112},
      {"seam8", 100, 0x795bf5ba44fa5fe1ull, 70628, 180},   {"seam40", 64, 0x1964ec5650fd78d4ull, 28516, 48},
      {"crowded", 8, 0x6b0d7ef32bc6e9c6ull, 164, 4},       {"crowded", 16, 0x3b4e831a48ef5ddbull, 554, 26},
      {"crowded", 32, 0x661b15035b81b0bfull, 2404, 65},    {"crowded", 44, 0x5135d4cf3d367a50ull, 4386, 78},
      {"crowded", 64, 0xbf5337cc28c59d72ull, 9990, 123},
  };
  for (const Case& c : cases) {
    const std::string mesh = c.mesh;
    const uv_test::UvMesh m = mesh == "plane4"    ? uv_test::uv_plane(1.0, 4)
                              : mesh == "plane64" ? uv_test::uv_plane(1.0, 64)
                              : mesh == "seam8"   ? uv_test::uv_plane(1.0, 8, true)
                              : mesh == "seam40"  ? uv_test::uv_plane(1.0, 40, true)
                                                  : uv_test::crowded_seams();
    const TexelSurface s = surface_of(m, c.resolution);
    std::size_t links = 0;
    EXPECT_EQ(neighbour_fingerprint(s, links), c.fingerprint) << c.mesh << " at " << c.resolution;
    EXPECT_EQ(links, c.links) << c.mesh << " at " << c.resolution;
    EXPECT_EQ(s.seam_links(), c.seam_links) << c.mesh << " at " << c.resolution;
  }
}

TEST(TexelSurface, NeighboursComeUvFirstThenSeamsInTexelOrder) {
  const auto m = uv_test::uv_plane(1.0, 8, /*seam=*/true);
  const int res = 64;
  const TexelSurface s = surface_of(m, res);
  std::size_t across = 0;
  for (std::size_t k = 0; k < s.count(); ++k) {
    const NeighbourList n = s.neighbours(k);
    ASSERT_EQ(s.neighbour_count(k), n.size());
    ASSERT_LE(n.size(), kMaxNeighbours);
    const long x = static_cast<long>(s.image_index(k) % res), y = static_cast<long>(s.image_index(k) / res);
    std::size_t e = 0;
    long last_offset = -res - 2;
    for (; e < n.size(); ++e) {  // the UV ring, row by row
      const long xj = static_cast<long>(s.image_index(n[e]) % res), yj = static_cast<long>(s.image_index(n[e]) / res);
      if (std::labs(xj - x) > 1 || std::labs(yj - y) > 1) break;
      const long offset = (yj - y) * res + (xj - x);
      if (offset <= last_offset) break;  // a seam link that happens to lie beside the texel
      last_offset = offset;
    }
    for (std::size_t f = e; f < n.size(); ++f) {  // then the links across the seam, by texel
      if (f > e) {
        ASSERT_LT(n[f - 1], n[f]);
      }
      ++across;
    }
  }
  EXPECT_GT(across, 0u);
}

TEST(TexelSurface, ReleasingTheWalkStructuresKeepsTexelsAndAreas) {
  const auto m = uv_test::uv_plane(1.0, 64);
  TexelSurface s = surface_of(m, 32);
  std::vector<double> areas;
  for (std::size_t k = 0; k < s.count(); ++k) areas.push_back(s.area(k));
  const std::size_t n = s.count();
  s.release_walk_structures();
  ASSERT_EQ(s.count(), n);
  for (std::size_t k = 0; k < n; ++k) {
    ASSERT_EQ(s.area(k), areas[k]);
    ASSERT_LT(s.triangle(k), m.mesh.triangle_count());
  }
}

TEST(TexelSurface, RefusesALayoutWithoutTexels) {
  auto m = uv_test::uv_plane(1.0, 2);
  std::fill(m.uvs.begin(), m.uvs.end(), 0.f);  // every triangle collapsed in UV
  EXPECT_THROW(surface_of(m, 32), InvalidInput);
  EXPECT_THROW(surface_of(uv_test::uv_plane(1.0, 2), 4), InvalidInput);
}

}  // namespace
}  // namespace corrode
