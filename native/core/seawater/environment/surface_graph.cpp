#include "core/seawater/environment/surface_graph.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "core/seawater/environment/candidate_order.h"
#include "core/seawater/environment/point_grid.h"
#include "core/util/errors.h"
#include "core/util/random.h"

namespace corrode {
namespace {

constexpr std::uint64_t kCountStream = 0x67a9c0u;   // rounding of each triangle's candidate count
constexpr std::uint64_t kPointStream = 0x67a9c1u;   // candidate positions, per triangle
constexpr std::uint64_t kOrderStream = 0x67a9c2u;   // candidate visiting order
constexpr double kFallbackRadius = 2.5;             // x h, for nodes left without edges
constexpr double kMaxCandidates = 64e6;             // work guard (64 MB of them held at once)

void check_settings(const SurfaceGraphSettings& s) {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw InvalidInput(std::string("surface graph: ") + what);
  };
  require(std::isfinite(s.spacing) && s.spacing >= 0, "spacing must be finite and >= 0");
  require(std::isfinite(s.diagonal_fraction) && s.diagonal_fraction > 0,
          "diagonal_fraction must be > 0");
  require(s.edge_radius >= 1 && s.edge_radius <= 4, "edge_radius must lie in [1, 4]");
  require(s.candidate_density > 0 && s.candidate_density <= 100,
          "candidate_density must lie in (0, 100]");
  require(s.min_normal_dot >= -1 && s.min_normal_dot < 1, "min_normal_dot must lie in [-1, 1)");
  require(s.max_offset_cos > 0 && s.max_offset_cos <= 1, "max_offset_cos must lie in (0, 1]");
}

}  // namespace

bool surface_samples_linked(const Vec3& p, const Vec3& n, const Vec3& q, const Vec3& m,
                            const SurfaceGraphSettings& settings) {
  if (!(dot(n, m) > settings.min_normal_dot)) return false;
  const Vec3 d = q - p;
  const double limit = settings.max_offset_cos * length(d);
  return std::abs(dot(d, n)) < limit && std::abs(dot(d, m)) < limit;
}

SurfaceGraph::SurfaceGraph(const SurfaceMesh& mesh, const SurfaceGraphSettings& settings)
    : settings_(settings), mesh_vertices_(mesh.vertex_count()), mesh_triangles_(mesh.triangle_count()) {
  check_settings(settings_);
  spacing_ = settings_.spacing > 0 ? settings_.spacing
                                   : mesh.bounding_diagonal() * settings_.diagonal_fraction;
  if (!(spacing_ > 0)) throw InvalidInput("surface graph: the mesh has no extent");
  sample(mesh);
  connect(mesh);
}

void SurfaceGraph::sample(const SurfaceMesh& mesh) {
  const std::size_t tri_count = mesh.triangle_count();
  const double per_area = settings_.candidate_density / (spacing_ * spacing_);
  double total_area = 0;
  for (std::size_t t = 0; t < tri_count; ++t) total_area += mesh.triangle_area(t);
  if (!(total_area > 0)) throw InvalidInput("surface graph: the mesh has no area");
  if (total_area * per_area > kMaxCandidates)
    throw InvalidInput("surface graph: spacing " + std::to_string(spacing_) +
                       " m is too small for this mesh");

  // Candidate count per triangle: its expected number, rounded up or down at random, so the
  // candidates form the same process on the surface whatever the triangles' sizes.
  std::vector<std::size_t> offset(tri_count + 1, 0);
  tbb::parallel_for(std::size_t{0}, tri_count, [&](std::size_t t) {
    const double expected = mesh.triangle_area(t) * per_area;
    const double u = to_unit_double(hash_combine(settings_.seed, kCountStream, t));
    offset[t + 1] = static_cast<std::size_t>(std::floor(expected + u));
  });
  for (std::size_t t = 0; t < tri_count; ++t) offset[t + 1] += offset[t];

  // A candidate is its key, its index and its triangle (16 bytes); its point is drawn again from
  // the triangle's stream when it is visited, and the candidates are made a key range at a time
  // (candidate_order.h), so only a slice of them is ever held. The k-th candidate's point: the (k - offset[t])-th pair of its triangle's uniforms.
  const auto point_of = [&](const SampleCandidate& c, double& r1, double& r2) {
    const Triangle& tri = mesh.triangle(c.triangle);
    const Vec3& a = mesh.position(tri[0]);
    const Vec3& b = mesh.position(tri[1]);
    const Vec3& v = mesh.position(tri[2]);
    Random random(settings_.seed, kPointStream, c.triangle);
    random.skip(2 * (c.index - offset[c.triangle]));
    r1 = random.uniform();
    r2 = random.uniform();
    if (r1 + r2 > 1) {  // fold the unit square onto the triangle: uniform by area
      r1 = 1 - r1;
      r2 = 1 - r2;
    }
    return a + (b - a) * r1 + (v - a) * r2;
  };

  // Dart throwing in key order against the samples accepted so far.
  const Vec3 pad(spacing_, spacing_, spacing_);
  PointGrid grid(mesh.bounds_min() - pad, mesh.bounds_max() + pad, spacing_);
  const double h2 = spacing_ * spacing_;
  const auto key = [&](std::size_t k) { return hash_combine(settings_.seed, kOrderStream, k); };
  visit_candidates_in_key_order(offset, key, [&](const SampleCandidate& cand) {
    double b1 = 0, b2 = 0;
    const Vec3 position = point_of(cand, b1, b2);
    const Vec3& n = mesh.triangle_normal(cand.triangle);
    bool blocked = false;
    grid.for_each_near(position, spacing_, [&](std::uint32_t s) {
      if (blocked) return;
      if (length_squared(positions_[s] - position) < h2 &&
          surface_samples_linked(position, n, positions_[s], mesh.triangle_normal(triangles_[s]), settings_))
        blocked = true;
    });
    if (blocked) return;
    const auto id = static_cast<std::uint32_t>(positions_.size());
    positions_.push_back(position);
    triangles_.push_back(cand.triangle);
    barycentric_.push_back({b1, b2});
    grid.insert(id, position);
  });
  // The node arrays grew by doubling; they live as long as the graph.
  positions_.shrink_to_fit();
  triangles_.shrink_to_fit();
  barycentric_.shrink_to_fit();
}

void SurfaceGraph::connect(const SurfaceMesh& mesh) {
  const std::size_t n = positions_.size();
  const Vec3 pad(spacing_, spacing_, spacing_);
  PointGrid grid(mesh.bounds_min() - pad, mesh.bounds_max() + pad, spacing_);
  grid.reserve(n);
  for (std::size_t i = 0; i < n; ++i) grid.insert(static_cast<std::uint32_t>(i), positions_[i]);

  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  const double r_edge = settings_.edge_radius * spacing_;
  const double r_fallback = std::max(r_edge, kFallbackRadius * spacing_);
  // Calls add(j) for node i's edges (linked nodes closer than r_edge) in the grid's fixed order;
  // returns its nearest linked node within r_fallback (kNone: none).
  const auto edges_of = [&](std::size_t i, auto&& add) {
    const Vec3& p = positions_[i];
    double best = std::numeric_limits<double>::infinity();
    std::uint32_t best_j = kNone;
    grid.for_each_near(p, r_fallback, [&](std::uint32_t j) {
      if (j == i) return;
      const double d = length(positions_[j] - p);
      if (d >= r_fallback || !nodes_linked(mesh, i, j)) return;
      if (d < r_edge) add(j);
      if (d < best || (d == best && j < best_j)) {
        best = d;
        best_j = j;
      }
    });
    return best_j;
  };
  // Each row is found twice, once to count it and once to fill it in place, so the rows are
  // never held apart from the compressed arrays (a vector per node took 1.6 MB of heap on a
  // 22 000-node graph, more than the graph).
  neighbour_start_.assign(n + 1, 0);
  std::vector<std::uint32_t> fallback(n, kNone);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
    std::size_t count = 0;
    const std::uint32_t nearest = edges_of(i, [&](std::uint32_t) { ++count; });
    neighbour_start_[i + 1] = count;
    if (count == 0) fallback[i] = nearest;
  });
  // A node left alone joins its nearest linked node, in both rows so edges stay symmetric.
  for (std::size_t i = 0; i < n; ++i)
    if (fallback[i] != kNone) {
      ++neighbour_start_[i + 1];
      ++neighbour_start_[fallback[i] + 1];
    }
  for (std::size_t i = 0; i < n; ++i) neighbour_start_[i + 1] += neighbour_start_[i];
  neighbour_index_.resize(neighbour_start_[n]);
  std::vector<std::uint32_t> filled(n, 0);  // entries written in each row so far
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
    std::uint32_t* row = neighbour_index_.data() + neighbour_start_[i];
    std::uint32_t count = 0;
    edges_of(i, [&](std::uint32_t j) { row[count++] = j; });
    filled[i] = count;
  });
  for (std::size_t i = 0; i < n; ++i)
    if (fallback[i] != kNone) {
      const std::uint32_t f = fallback[i];
      neighbour_index_[neighbour_start_[i] + filled[i]++] = f;
      neighbour_index_[neighbour_start_[f] + filled[f]++] = static_cast<std::uint32_t>(i);
    }
  // Rows ascending; a pair of lone nodes that chose each other lists each other twice.
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
    const auto first = neighbour_index_.begin() + static_cast<std::ptrdiff_t>(neighbour_start_[i]);
    const auto last = neighbour_index_.begin() + static_cast<std::ptrdiff_t>(neighbour_start_[i + 1]);
    std::sort(first, last);
    filled[i] = static_cast<std::uint32_t>(std::unique(first, last) - first);
  });
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t from = neighbour_start_[i];
    neighbour_start_[i] = kept;
    std::copy_n(neighbour_index_.begin() + static_cast<std::ptrdiff_t>(from), filled[i],
                neighbour_index_.begin() + static_cast<std::ptrdiff_t>(kept));
    kept += filled[i];
  }
  if (kept != neighbour_start_[n]) {
    neighbour_index_.resize(kept);
    neighbour_index_.shrink_to_fit();
  }
  neighbour_start_[n] = kept;
}

bool SurfaceGraph::linked(const SurfaceMesh& mesh, std::size_t i, std::size_t j) const {
  check_mesh(mesh);
  return nodes_linked(mesh, i, j);
}

bool SurfaceGraph::nodes_linked(const SurfaceMesh& mesh, std::size_t i, std::size_t j) const {
  return surface_samples_linked(positions_[i], mesh.triangle_normal(triangles_[i]), positions_[j],
                                mesh.triangle_normal(triangles_[j]), settings_);
}

void SurfaceGraph::check_mesh(const SurfaceMesh& mesh) const {
  if (mesh.vertex_count() != mesh_vertices_ || mesh.triangle_count() != mesh_triangles_)
    throw InvalidInput("surface graph: not the mesh the graph was built on");
}

std::vector<Vec3> SurfaceGraph::normals(const SurfaceMesh& mesh) const {
  check_mesh(mesh);
  std::vector<Vec3> out(triangles_.size());
  for (std::size_t i = 0; i < triangles_.size(); ++i) out[i] = mesh.triangle_normal(triangles_[i]);
  return out;
}

double SurfaceGraph::mean_degree() const {
  if (positions_.empty()) return 0.0;
  return static_cast<double>(neighbour_index_.size()) / static_cast<double>(positions_.size());
}

std::vector<float> SurfaceGraph::vertices_to_nodes(const SurfaceMesh& mesh,
                                                   std::span<const float> field) const {
  std::vector<float> out;
  vertices_to_nodes(mesh, field, out);
  return out;
}

void SurfaceGraph::vertices_to_nodes(const SurfaceMesh& mesh, std::span<const float> field,
                                     std::vector<float>& out) const {
  check_mesh(mesh);
  if (field.size() != mesh.vertex_count())
    throw InvalidInput("surface graph: field has " + std::to_string(field.size()) +
                       " values for " + std::to_string(mesh.vertex_count()) + " vertices");
  out.resize(positions_.size());
  for (std::size_t i = 0; i < positions_.size(); ++i) {
    const Triangle& tri = mesh.triangle(triangles_[i]);
    const auto b = barycentric(i);
    out[i] = static_cast<float>(b[0] * field[tri[0]] + b[1] * field[tri[1]] + b[2] * field[tri[2]]);
  }
}

}  // namespace corrode
