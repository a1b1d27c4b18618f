#include "core/mesh/shape_generators.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <numbers>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/util/errors.h"
#include "core/util/random.h"

namespace corrode::shapes {
namespace {

constexpr double kPi = std::numbers::pi;

std::uint32_t index(std::size_t i) { return static_cast<std::uint32_t>(i); }

void require(bool ok, const char* what) {
  if (!ok) throw InvalidInput(std::string("shape generator: ") + what);
}

// Splits the quad a-b-c-d (counter-clockwise seen from outside) into two triangles.
void add_quad(std::vector<Triangle>& triangles, std::uint32_t a, std::uint32_t b, std::uint32_t c,
              std::uint32_t d) {
  triangles.push_back({a, b, c});
  triangles.push_back({a, c, d});
}

}  // namespace

SurfaceMesh torus(double R, double r, std::size_t major, std::size_t minor) {
  require(R > 0 && r > 0 && major >= 3 && minor >= 3, "torus needs R, r > 0 and at least 3x3 cells");
  // u runs around +Z (major circle), v around the tube; dP/du x dP/dv points out of the tube.
  std::vector<Vec3> positions;
  positions.reserve(major * minor);
  for (std::size_t i = 0; i < major; ++i) {
    const double u = 2 * kPi * static_cast<double>(i) / static_cast<double>(major);
    for (std::size_t j = 0; j < minor; ++j) {
      const double v = 2 * kPi * static_cast<double>(j) / static_cast<double>(minor);
      const double w = R + r * std::cos(v);
      positions.push_back({w * std::cos(u), w * std::sin(u), r * std::sin(v)});
    }
  }
  auto at = [&](std::size_t i, std::size_t j) { return index((i % major) * minor + (j % minor)); };
  std::vector<Triangle> triangles;
  triangles.reserve(2 * major * minor);
  for (std::size_t i = 0; i < major; ++i)
    for (std::size_t j = 0; j < minor; ++j)
      add_quad(triangles, at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
  return SurfaceMesh(std::move(positions), std::move(triangles));
}

SurfaceMesh ellipsoid(double a, double b, double c, std::size_t rings, std::size_t segments) {
  require(a > 0 && b > 0 && c > 0 && rings >= 2 && segments >= 3,
          "ellipsoid needs positive semi-axes, rings >= 2 and segments >= 3");
  // Vertex 0 is the north pole (+Z), then rings-1 latitude circles of `segments` vertices from
  // north to south, then the south pole. theta from the pole, phi around Z: dP/dtheta x dP/dphi
  // points outward.
  std::vector<Vec3> positions;
  positions.reserve(2 + (rings - 1) * segments);
  positions.push_back({0, 0, c});
  for (std::size_t k = 1; k < rings; ++k) {
    const double theta = kPi * static_cast<double>(k) / static_cast<double>(rings);
    for (std::size_t s = 0; s < segments; ++s) {
      const double phi = 2 * kPi * static_cast<double>(s) / static_cast<double>(segments);
      positions.push_back({a * std::sin(theta) * std::cos(phi), b * std::sin(theta) * std::sin(phi),
                           c * std::cos(theta)});
    }
  }
  const std::uint32_t south = index(positions.size());
  positions.push_back({0, 0, -c});
  auto at = [&](std::size_t k, std::size_t s) { return index(1 + (k - 1) * segments + s % segments); };

  std::vector<Triangle> triangles;
  triangles.reserve(2 * segments * (rings - 1));
  for (std::size_t s = 0; s < segments; ++s) triangles.push_back({0, at(1, s), at(1, s + 1)});
  for (std::size_t k = 1; k + 1 < rings; ++k)
    for (std::size_t s = 0; s < segments; ++s)
      add_quad(triangles, at(k, s), at(k + 1, s), at(k + 1, s + 1), at(k, s + 1));
  for (std::size_t s = 0; s < segments; ++s)
    triangles.push_back({at(rings - 1, s), south, at(rings - 1, s + 1)});
  return SurfaceMesh(std::move(positions), std::move(triangles));
}

SurfaceMesh icosphere(double radius, int subdivisions) {
  require(radius > 0 && subdivisions >= 0 && subdivisions <= 10,
          "icosphere needs radius > 0 and 0..10 subdivisions");
  // Regular icosahedron from the three golden rectangles, faces counter-clockwise from outside.
  const double g = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3> positions = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0},
                                 {0, -1, g}, {0, 1, g}, {0, -1, -g}, {0, 1, -g},
                                 {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
  for (Vec3& p : positions) p = normalized(p) * radius;
  std::vector<Triangle> triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                     {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                     {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                     {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  // Each subdivision splits every triangle in four through its edge midpoints, pushed back onto
  // the sphere; a midpoint is shared by the edge's two triangles.
  for (int level = 0; level < subdivisions; ++level) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoints;
    auto midpoint = [&](std::uint32_t i, std::uint32_t j) {
      const auto key = std::minmax(i, j);
      const auto found = midpoints.find(key);
      if (found != midpoints.end()) return found->second;
      const std::uint32_t m = index(positions.size());
      positions.push_back(normalized(positions[i] + positions[j]) * radius);
      midpoints.emplace(key, m);
      return m;
    };
    std::vector<Triangle> finer;
    finer.reserve(triangles.size() * 4);
    for (const Triangle& t : triangles) {
      const std::uint32_t ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]),
                          ca = midpoint(t[2], t[0]);
      finer.push_back({t[0], ab, ca});
      finer.push_back({t[1], bc, ab});
      finer.push_back({t[2], ca, bc});
      finer.push_back({ab, bc, ca});
    }
    triangles = std::move(finer);
  }
  return SurfaceMesh(std::move(positions), std::move(triangles));
}

SurfaceMesh box(double sx, double sy, double sz, std::size_t cells) {
  require(sx > 0 && sy > 0 && sz > 0 && cells >= 1, "box needs positive sides and cells >= 1");
  // The surface points of the integer lattice [0, cells]^3; a vertex on an edge or corner is
  // shared by the faces meeting there, so the box is closed.
  const std::size_t n = cells + 1;
  const std::array<double, 3> size = {sx, sy, sz};
  std::vector<Vec3> positions;
  std::unordered_map<std::size_t, std::uint32_t> lattice_to_vertex;
  auto vertex = [&](const std::array<std::size_t, 3>& l) {
    const std::size_t key = (l[0] * n + l[1]) * n + l[2];
    const auto [it, inserted] = lattice_to_vertex.emplace(key, index(positions.size()));
    if (inserted) {
      Vec3 p;
      double* xyz[3] = {&p.x, &p.y, &p.z};
      for (int a = 0; a < 3; ++a)
        *xyz[a] = size[a] * (static_cast<double>(l[a]) / static_cast<double>(cells) - 0.5);
      positions.push_back(p);
    }
    return it->second;
  };
  std::vector<Triangle> triangles;
  triangles.reserve(12 * cells * cells);
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      // e_u x e_v = +e_axis for the cyclic pair; swapped on the negative side so the winding
      // stays counter-clockwise seen from outside.
      int u = (axis + 1) % 3, v = (axis + 2) % 3;
      if (side == 0) std::swap(u, v);
      for (std::size_t i = 0; i < cells; ++i) {
        for (std::size_t j = 0; j < cells; ++j) {
          auto corner = [&](std::size_t di, std::size_t dj) {
            std::array<std::size_t, 3> l{};
            l[axis] = side == 0 ? 0 : cells;
            l[u] = i + di;
            l[v] = j + dj;
            return vertex(l);
          };
          add_quad(triangles, corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1));
        }
      }
    }
  }
  return SurfaceMesh(std::move(positions), std::move(triangles));
}

SurfaceMesh plane(double size, std::size_t cells) {
  require(size > 0 && cells >= 1, "plane needs size > 0 and cells >= 1");
  const std::size_t n = cells + 1;
  std::vector<Vec3> positions;
  positions.reserve(n * n);
  for (std::size_t j = 0; j < n; ++j)
    for (std::size_t i = 0; i < n; ++i)
      positions.push_back({size * (static_cast<double>(i) / static_cast<double>(cells) - 0.5),
                           size * (static_cast<double>(j) / static_cast<double>(cells) - 0.5), 0});
  std::vector<Triangle> triangles;
  triangles.reserve(2 * cells * cells);
  for (std::size_t j = 0; j < cells; ++j)
    for (std::size_t i = 0; i < cells; ++i)
      add_quad(triangles, index(j * n + i), index(j * n + i + 1), index((j + 1) * n + i + 1),
               index((j + 1) * n + i));
  return SurfaceMesh(std::move(positions), std::move(triangles));
}

SurfaceMesh slotted_block(double width, double depth, double length, double cell) {
  require(width > 0 && depth > 0 && length > 0 && cell > 0,
          "slotted_block needs positive width, depth, length and cell");
  // The cross-section in XZ, left to right: flange, wall down, floor, wall up, flange. With the
  // profile tangent t and the extrusion along +Y, t x e_y points out of the solid.
  const double h = width / 2;
  const std::array<Vec3, 6> corners = {Vec3{-h - 2 * width, 0, depth}, Vec3{-h, 0, depth},
                                       Vec3{-h, 0, 0},                 Vec3{h, 0, 0},
                                       Vec3{h, 0, depth},              Vec3{h + 2 * width, 0, depth}};
  std::vector<Vec3> profile = {corners[0]};
  for (std::size_t s = 0; s + 1 < corners.size(); ++s) {
    const double span = length_squared(corners[s + 1] - corners[s]);
    const auto steps = static_cast<std::size_t>(std::max(1.0, std::round(std::sqrt(span) / cell)));
    for (std::size_t k = 1; k <= steps; ++k)
      profile.push_back(corners[s] + (corners[s + 1] - corners[s]) *
                                         (static_cast<double>(k) / static_cast<double>(steps)));
  }
  const auto rows = static_cast<std::size_t>(std::max(1.0, std::round(length / cell)));
  std::vector<Vec3> positions;
  positions.reserve(profile.size() * (rows + 1));
  for (std::size_t j = 0; j <= rows; ++j) {
    const double y = length * (static_cast<double>(j) / static_cast<double>(rows) - 0.5);
    for (const Vec3& p : profile) positions.push_back({p.x, y, p.z});
  }
  const std::size_t n = profile.size();
  std::vector<Triangle> triangles;
  triangles.reserve(2 * (n - 1) * rows);
  for (std::size_t j = 0; j < rows; ++j)
    for (std::size_t s = 0; s + 1 < n; ++s)
      add_quad(triangles, index(j * n + s), index(j * n + s + 1), index((j + 1) * n + s + 1),
               index((j + 1) * n + s));
  return SurfaceMesh(std::move(positions), std::move(triangles));
}

SurfaceMesh translated(const SurfaceMesh& mesh, const Vec3& offset) {
  std::vector<Vec3> positions = mesh.positions();
  for (Vec3& p : positions) p += offset;
  return SurfaceMesh(std::move(positions), mesh.triangles());
}

SurfaceMesh with_shuffled_vertices(const SurfaceMesh& mesh) {
  const std::size_t n = mesh.vertex_count();
  std::vector<std::uint32_t> slot(n);
  for (std::size_t v = 0; v < n; ++v) slot[v] = static_cast<std::uint32_t>(v);
  for (std::size_t i = n; i > 1; --i) std::swap(slot[i - 1], slot[mix64(i) % i]);
  std::vector<Vec3> positions(n);
  for (std::size_t v = 0; v < n; ++v) positions[slot[v]] = mesh.position(v);
  std::vector<Triangle> triangles = mesh.triangles();
  for (Triangle& t : triangles)
    for (std::uint32_t& v : t) v = slot[v];
  return SurfaceMesh(std::move(positions), std::move(triangles));
}

}  // namespace corrode::shapes
