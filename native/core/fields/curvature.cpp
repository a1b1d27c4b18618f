#include "core/fields/curvature.h"

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "core/fields/corner_terms.h"
#include "core/fields/progress_chunks.h"
#include "core/util/errors.h"
#include "core/util/parallel.h"

namespace corrode {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr std::uint32_t kNoEdge = std::numeric_limits<std::uint32_t>::max();

// The one-ring quantities of a vertex, integrated over its mixed area.
struct OneRing {
  double area = 0;        // A_mixed, m^2
  double gaussian = 0;    // K * A_mixed: the angle defect, rad
  double mean = 0;        // H * A_mixed, m
};

// The angle sum about a vertex as the argument of the product of one complex number per corner,
// cos + i sin scaled by the edges (dot + i |cross|, in the upper half-plane), with the full turns
// counted: one atan2 per vertex instead of one per corner, and no rounding beyond that of the
// products. The corners' angles each lie in (0, pi), so the argument passes 2 pi exactly when it
// leaves the lower half-plane for the upper.
class AngleSum {
 public:
  void add(double cos_scaled, double sin_scaled) {
    const double re = re_ * cos_scaled - im_ * sin_scaled;
    const double im = re_ * sin_scaled + im_ * cos_scaled;
    if (im_ < 0 && im >= 0) ++turns_;
    re_ = re;
    im_ = im;
    // A ring of many small corners would underflow (or, of large ones, overflow): rescale then.
    const double size = std::max(std::abs(re_), std::abs(im_));
    if (!(size > 0x1p-500 && size < 0x1p500)) {
      re_ /= size;
      im_ /= size;
    }
  }
  double radians() const {
    const double angle = std::atan2(im_, re_);  // in [-pi, pi]
    return (angle < 0 ? angle + 2 * kPi : angle) + 2 * kPi * turns_;
  }

 private:
  double re_ = 1, im_ = 0;
  int turns_ = 0;
};

// Meyer et al. 2003 at vertex v: mixed area (sect. 3.3, Fig. 4: Voronoi area, eq. 7, for
// non-obtuse triangles, else half or a quarter of the triangle), angle defect (sect. 4, eq. 9)
// and the mean-curvature normal K(x) = 2H n = (1/(2A)) sum (cot a + cot b)(x_i - x_j) (eq. 8).
OneRing one_ring(const SurfaceMesh& mesh, std::size_t v) {
  OneRing out;
  const Vec3& p = mesh.position(v);
  AngleSum angle_sum;
  Vec3 laplacian;  // sum over edges of (cot a + cot b)(x_i - x_j), m
  // The corners' terms a batch at a time (corner_terms.h), summed one corner after the other in
  // the fan's order. The fan holds no degenerate triangle (SurfaceMesh leaves them out).
  const std::span<const std::uint32_t> fan = mesh.vertex_triangles(v);
  CornerBatch batch;
  for (std::size_t first = 0; first < fan.size(); first += kCornerBatch) {
    const int count = static_cast<int>(std::min<std::size_t>(kCornerBatch, fan.size() - first));
    for (int c = 0; c < count; ++c) {
      const Triangle& tri = mesh.triangle(fan[first + static_cast<std::size_t>(c)]);
      const int k = tri[0] == v ? 0 : (tri[1] == v ? 1 : 2);
      const Vec3& q = mesh.position(tri[(k + 1) % 3]);
      const Vec3& r = mesh.position(tri[(k + 2) % 3]);
      batch.qx[c] = q.x, batch.qy[c] = q.y, batch.qz[c] = q.z;
      batch.rx[c] = r.x, batch.ry[c] = r.y, batch.rz[c] = r.z;
    }
    corner_terms(p, count, batch);
    for (int c = 0; c < count; ++c) {
      const std::uint32_t t = fan[first + static_cast<std::size_t>(c)];
      if (!(batch.twice_area[c] > 0)) continue;
      // The angle as the argument of dot + i |cross| (accurate near 0 and pi); cotangents as
      // cos/sin = dot/|cross|.
      angle_sum.add(batch.dot_p[c], batch.twice_area[c]);
      laplacian += Vec3{batch.lap_x[c], batch.lap_y[c], batch.lap_z[c]};
      if (batch.dot_p[c] < 0) {
        out.area += mesh.triangle_area(t) / 2;  // obtuse at v
      } else if (batch.dot_q[c] < 0 || batch.dot_r[c] < 0) {
        out.area += mesh.triangle_area(t) / 4;  // obtuse elsewhere
      } else {
        out.area += batch.voronoi[c];  // eq. 7
      }
    }
  }
  if (!(out.area > 0) || !std::isfinite(out.area)) return {};
  const bool boundary = mesh.is_boundary_vertex(v);
  out.gaussian = (boundary ? kPi : 2 * kPi) - angle_sum.radians();
  // H A = |K(x)| A / 2 = |laplacian| / 4, signed by the vertex normal so convex is positive. On
  // the boundary the operator also picks up the boundary's in-plane turning, so only the normal
  // component is kept there.
  const Vec3& n = mesh.vertex_normal(v);
  const double along_normal = dot(laplacian, n);
  out.mean = boundary ? along_normal / 4
                      : std::copysign(length(laplacian) / 4, along_normal);
  if (!std::isfinite(out.gaussian) || !std::isfinite(out.mean)) return {};
  return out;
}

// Principal curvature kappa_1 = H + sqrt(max(H^2 - K, 0)) (Meyer et al. 2003, sect. 5); the
// clamp keeps it real where the discrete K and H are not quite consistent (H^2 < K).
double max_principal(double gaussian, double mean) {
  return mean + std::sqrt(std::max(mean * mean - gaussian, 0.0));
}

// Edges of the non-degenerate triangles with their signed dihedral angle: the angle between the
// two face normals, > 0 where the surface is convex. Boundary, non-manifold and inconsistently
// wound edges get 0 (no defined bend).
struct EdgeBends {
  std::vector<std::uint32_t> triangle_edge;  // 3 per triangle: edge (t[k], t[k+1]); kNoEdge if degenerate
  std::vector<double> angle;                 // per edge, rad
};

EdgeBends edge_bends(const SurfaceMesh& mesh) {
  struct Half {
    std::uint32_t lo, hi, triangle, corner;
  };
  std::vector<Half> halves;
  halves.reserve(3 * mesh.triangle_count());
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    if (mesh.is_degenerate(t)) continue;
    const Triangle& tri = mesh.triangle(t);
    for (std::uint32_t k = 0; k < 3; ++k) {
      const std::uint32_t a = tri[k], b = tri[(k + 1) % 3];
      halves.push_back({std::min(a, b), std::max(a, b), static_cast<std::uint32_t>(t), k});
    }
  }
  std::sort(halves.begin(), halves.end(), [](const Half& x, const Half& y) {
    return x.lo != y.lo ? x.lo < y.lo : (x.hi != y.hi ? x.hi < y.hi : x.triangle < y.triangle);
  });
  EdgeBends out;
  out.triangle_edge.assign(3 * mesh.triangle_count(), kNoEdge);
  for (std::size_t begin = 0; begin < halves.size();) {
    std::size_t end = begin + 1;
    while (end < halves.size() && halves[end].lo == halves[begin].lo &&
           halves[end].hi == halves[begin].hi)
      ++end;
    const auto e = static_cast<std::uint32_t>(out.angle.size());
    double angle = 0;
    if (end - begin == 2) {
      const Half& h1 = halves[begin];
      const Half& h2 = halves[begin + 1];
      const std::uint32_t from = mesh.triangle(h1.triangle)[h1.corner];
      const std::uint32_t to = mesh.triangle(h1.triangle)[(h1.corner + 1) % 3];
      const bool consistent = mesh.triangle(h2.triangle)[h2.corner] == to;
      if (consistent) {
        const Vec3& n1 = mesh.triangle_normal(h1.triangle);
        const Vec3& n2 = mesh.triangle_normal(h2.triangle);
        const Vec3 along = normalized(mesh.position(to) - mesh.position(from));
        angle = std::atan2(dot(cross(n1, n2), along), dot(n1, n2));
      }
    }
    out.angle.push_back(angle);
    for (std::size_t i = begin; i < end; ++i)
      out.triangle_edge[3 * halves[i].triangle + halves[i].corner] = e;
    begin = end;
  }
  return out;
}

// Signed area of the triangle (0, a, b) inside the disc of radius r about the origin (2D).
double sector_area_in_disc(double ax, double ay, double bx, double by, double r) {
  const double r2 = r * r;
  const double aa = ax * ax + ay * ay, bb = bx * bx + by * by;
  auto arc = [r2](double ux, double uy, double vx, double vy) {
    return 0.5 * r2 * std::atan2(ux * vy - uy * vx, ux * vx + uy * vy);
  };
  auto tri = [](double ux, double uy, double vx, double vy) { return 0.5 * (ux * vy - uy * vx); };
  if (aa <= r2 && bb <= r2) return tri(ax, ay, bx, by);
  const double dx = bx - ax, dy = by - ay;
  const double qa = dx * dx + dy * dy, qb = ax * dx + ay * dy, qc = aa - r2;
  const double disc = qb * qb - qa * qc;
  if (!(qa > 0) || disc <= 0) return arc(ax, ay, bx, by);
  const double s = std::sqrt(disc);
  const double t1 = (-qb - s) / qa, t2 = (-qb + s) / qa;
  const double p1x = ax + t1 * dx, p1y = ay + t1 * dy, p2x = ax + t2 * dx, p2y = ay + t2 * dy;
  if (aa <= r2) return tri(ax, ay, p2x, p2y) + arc(p2x, p2y, bx, by);  // leaves the disc
  if (bb <= r2) return arc(ax, ay, p1x, p1y) + tri(p1x, p1y, bx, by);  // enters the disc
  if (t1 > 0 && t2 < 1)  // crosses the disc
    return arc(ax, ay, p1x, p1y) + tri(p1x, p1y, p2x, p2y) + arc(p2x, p2y, bx, by);
  return arc(ax, ay, bx, by);
}

// Exact area of triangle t inside the ball (centre, rho): the triangle clipped by the disc in
// which the ball cuts the triangle's plane.
double triangle_area_in_ball(const SurfaceMesh& mesh, std::size_t t, const Vec3& centre,
                             double rho) {
  const Triangle& tri = mesh.triangle(t);
  const Vec3& a = mesh.position(tri[0]);
  const Vec3& b = mesh.position(tri[1]);
  const Vec3& c = mesh.position(tri[2]);
  const double r2 = rho * rho;
  if (length_squared(a - centre) <= r2 && length_squared(b - centre) <= r2 &&
      length_squared(c - centre) <= r2)
    return mesh.triangle_area(t);
  const Vec3& n = mesh.triangle_normal(t);
  const double height = dot(centre - a, n);
  const double disc_r2 = r2 - height * height;
  if (disc_r2 <= 0) return 0;
  const Vec3 foot = centre - height * n;
  const Vec3 e1 = normalized(b - a), e2 = cross(n, e1);
  const Vec3 pa = a - foot, pb = b - foot, pc = c - foot;
  const double ax = dot(pa, e1), ay = dot(pa, e2), bx = dot(pb, e1), by = dot(pb, e2);
  const double cx = dot(pc, e1), cy = dot(pc, e2);
  // No edge within the disc and the disc's centre outside the triangle: exactly nothing inside
  // (the sector sum would cancel only to round-off, and the walk must stop at such triangles).
  auto edge_reaches = [disc_r2](double px, double py, double qx, double qy) {
    const double dx = qx - px, dy = qy - py, dd = dx * dx + dy * dy;
    const double f = dd > 0 ? std::clamp(-(px * dx + py * dy) / dd, 0.0, 1.0) : 0.0;
    const double nx = px + f * dx, ny = py + f * dy;  // nearest point of the edge to the centre
    return nx * nx + ny * ny < disc_r2;
  };
  const double s1 = ax * by - ay * bx, s2 = bx * cy - by * cx, s3 = cx * ay - cy * ax;
  const bool centre_inside = (s1 >= 0 && s2 >= 0 && s3 >= 0) || (s1 <= 0 && s2 <= 0 && s3 <= 0);
  if (!centre_inside && !edge_reaches(ax, ay, bx, by) && !edge_reaches(bx, by, cx, cy) &&
      !edge_reaches(cx, cy, ax, ay))
    return 0;
  const double r = std::sqrt(disc_r2);
  const double area = sector_area_in_disc(ax, ay, bx, by, r) + sector_area_in_disc(bx, by, cx, cy, r) +
                      sector_area_in_disc(cx, cy, ax, ay, r);
  return std::clamp(std::abs(area), 0.0, mesh.triangle_area(t));
}

// Length of the segment a-b inside the ball (centre, rho).
double segment_length_in_ball(const Vec3& a, const Vec3& b, const Vec3& centre, double rho) {
  const Vec3 d = b - a, f = a - centre;
  const double qa = dot(d, d), qb = dot(f, d), qc = dot(f, f) - rho * rho;
  const double disc = qb * qb - qa * qc;
  if (!(qa > 0) || disc <= 0) return 0;
  const double s = std::sqrt(disc);
  const double t1 = std::max(0.0, (-qb - s) / qa), t2 = std::min(1.0, (-qb + s) / qa);
  return t2 > t1 ? (t2 - t1) * std::sqrt(qa) : 0;
}

// Per-thread marks for the neighbourhood walk, cleared by bumping the generation.
struct WalkScratch {
  std::vector<std::uint32_t> triangle_mark, edge_mark, vertex_mark;
  std::vector<std::uint32_t> queue;
  std::uint32_t generation = 0;

  void begin(std::size_t triangles, std::size_t edges, std::size_t vertices) {
    if (triangle_mark.size() != triangles || edge_mark.size() != edges ||
        vertex_mark.size() != vertices || generation == std::numeric_limits<std::uint32_t>::max()) {
      triangle_mark.assign(triangles, 0);
      edge_mark.assign(edges, 0);
      vertex_mark.assign(vertices, 0);
      generation = 0;
    }
    ++generation;
    queue.clear();
  }
};

// Curvature measures of the polyhedral surface restricted to the ball B of radius rho about
// vertex v (Cohen-Steiner & Morvan 2003, normal cycle): mean curvature sum_e (1/2) beta_e |e ^ B|
// over the edges' dihedral angles, Gaussian curvature the angle defects of the interior vertices
// inside B (a boundary vertex's pi - sum is the boundary's turning, not the surface's curvature),
// each divided by the exact area of the surface inside B. Flat faces carry no curvature and the
// clipped lengths and areas do not depend on how a face is cut, so a sharp edge or corner reads
// the same on a coarse and a fine mesh. The walk grows from v's triangles through shared
// vertices to every triangle that reaches into B.
void ball_curvature(const SurfaceMesh& mesh, const EdgeBends& bends,
                    const std::vector<OneRing>& rings, std::size_t v, double rho,
                    WalkScratch& scratch, double& gaussian, double& mean) {
  gaussian = 0;
  mean = 0;
  scratch.begin(mesh.triangle_count(), bends.angle.size(), mesh.vertex_count());
  const std::uint32_t g = scratch.generation;
  const Vec3& centre = mesh.position(v);
  for (const std::uint32_t t : mesh.vertex_triangles(v)) {
    if (mesh.is_degenerate(t) || scratch.triangle_mark[t] == g) continue;
    scratch.triangle_mark[t] = g;
    scratch.queue.push_back(t);
  }
  double area = 0, integrated_gaussian = 0, integrated_mean = 0;
  for (std::size_t head = 0; head < scratch.queue.size(); ++head) {
    const std::uint32_t t = scratch.queue[head];
    area += triangle_area_in_ball(mesh, t, centre, rho);
    const Triangle& tri = mesh.triangle(t);
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t e = bends.triangle_edge[3 * t + k];
      if (e != kNoEdge && scratch.edge_mark[e] != g) {
        scratch.edge_mark[e] = g;
        if (bends.angle[e] != 0)
          integrated_mean += 0.5 * bends.angle[e] *
                             segment_length_in_ball(mesh.position(tri[k]),
                                                    mesh.position(tri[(k + 1) % 3]), centre, rho);
      }
      const std::uint32_t w = tri[k];
      if (scratch.vertex_mark[w] == g) continue;
      scratch.vertex_mark[w] = g;
      if (!mesh.is_boundary_vertex(w) && length_squared(mesh.position(w) - centre) < rho * rho)
        integrated_gaussian += rings[w].gaussian;
      for (const std::uint32_t next : mesh.vertex_triangles(w)) {
        if (mesh.is_degenerate(next) || scratch.triangle_mark[next] == g) continue;
        scratch.triangle_mark[next] = g;
        if (triangle_area_in_ball(mesh, next, centre, rho) > 0) scratch.queue.push_back(next);
      }
    }
  }
  if (!(area > 0)) return;
  gaussian = integrated_gaussian / area;
  mean = integrated_mean / area;
  if (!std::isfinite(gaussian) || !std::isfinite(mean)) gaussian = mean = 0;
}

// Both estimates (see compute_curvature in curvature.h) for every vertex, handed to
// write(v, gaussian, mean, mixed_area) once each, in parallel; non-finite pairs read as flat.
template <class Write>
void curvature_pass(const SurfaceMesh& mesh, double radius, Progress::Span progress, Write&& write) {
  if (!std::isfinite(radius) || radius < 0)
    throw InvalidInput("curvature radius must be finite and >= 0, got " + std::to_string(radius));
  const std::size_t n = mesh.vertex_count();
  constexpr double split = 0.2;  // share of the span for the ball estimate's one-ring pass
  const auto finish = [&](std::size_t v, double gaussian, double mean, double mixed_area) {
    if (!std::isfinite(gaussian) || !std::isfinite(mean)) gaussian = mean = 0;
    write(v, gaussian, mean, mixed_area);
  };

  if (radius == 0) {
    // Everything from the vertex's own one ring: one pass.
    parallel_for_reporting(
        n, progress,
        [&](std::size_t v) {
          const OneRing ring = one_ring(mesh, v);
          if (ring.area > 0)
            finish(v, ring.gaussian / ring.area, ring.mean / ring.area, ring.area);
          else
            finish(v, 0.0, 0.0, ring.area);
        },
        progress_chunks(n, kCheapVerticesPerChunk));
    return;
  }

  // The ball walk reads the angle defects of the vertices it reaches: one-rings first.
  std::vector<OneRing> rings(n);
  parallel_for_reporting(
      n, progress.part(0.0, split), [&](std::size_t v) { rings[v] = one_ring(mesh, v); },
      progress_chunks(n, kCheapVerticesPerChunk));
  const EdgeBends bends = edge_bends(mesh);
  tbb::enumerable_thread_specific<WalkScratch> scratch;
  parallel_for_reporting(
      n, progress.part(split, 1.0),
      [&](std::size_t v) {
        double gaussian, mean;
        ball_curvature(mesh, bends, rings, v, radius, scratch.local(), gaussian, mean);
        finish(v, gaussian, mean, rings[v].area);
      },
      progress_chunks(n, kRayVerticesPerChunk));
}

// A double as the fields keep it: rounded to float, NaN as 0, and saturating at float's range:
// curvatures of sub-micrometre triangles (1/m^2 beyond 1e38) would otherwise turn into
// infinities the host stores and the tendency normalisation turns into NaN.
float to_field_float(double x) {
  constexpr double kLargest = std::numeric_limits<float>::max();
  return std::isnan(x) ? 0.f : static_cast<float>(std::clamp(x, -kLargest, kLargest));
}

}  // namespace

Curvature compute_curvature(const SurfaceMesh& mesh, double radius, Progress::Span progress) {
  Curvature out(mesh.vertex_count());
  curvature_pass(mesh, radius, progress, [&](std::size_t v, double gaussian, double mean, double mixed_area) {
    out.gaussian[v] = gaussian;
    out.mean[v] = mean;
    out.max_principal[v] = max_principal(gaussian, mean);
    out.mixed_area[v] = mixed_area;
  });
  return out;
}

CurvatureRows compute_curvature_rows(const SurfaceMesh& mesh, double radius, Progress::Span progress) {
  const std::size_t n = mesh.vertex_count();
  CurvatureRows out{VertexRow(n), VertexRow(n), VertexRow(n)};
  curvature_pass(mesh, radius, progress, [&](std::size_t v, double gaussian, double mean, double) {
    out.gaussian[v] = to_field_float(gaussian);
    out.mean[v] = to_field_float(mean);
    out.max_principal[v] = to_field_float(max_principal(gaussian, mean));
  });
  return out;
}

}  // namespace corrode
