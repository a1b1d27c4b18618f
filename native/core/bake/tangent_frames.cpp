#include "core/bake/tangent_frames.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <tuple>

#include "core/util/errors.h"

namespace corrode {

namespace {

Vec3 read3(std::span<const float> a, std::size_t i) {
  return {static_cast<double>(a[i]), static_cast<double>(a[i + 1]), static_cast<double>(a[i + 2])};
}

void check_finite(std::span<const float> values, const char* what) {
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i])) throw InvalidInput(std::string(what) + ": a non-finite value at index " + std::to_string(i));
}

// Corners that share a tangent: same vertex, same UV (bit for bit), same UV orientation.
struct CornerKey {
  std::uint32_t vertex;
  std::uint32_t u, v;
  bool flipped;
  auto tie() const { return std::tie(vertex, u, v, flipped); }
  bool operator<(const CornerKey& o) const { return tie() < o.tie(); }
  bool operator==(const CornerKey& o) const { return tie() == o.tie(); }
};

std::uint32_t bits(float x) {
  if (x == 0.0f) x = 0.0f;  // -0 and +0 are one UV position
  std::uint32_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

}  // namespace

std::vector<float> corner_normals_or_smooth(const SurfaceMesh& mesh, std::span<const float> given) {
  const std::size_t m = mesh.triangle_count();
  std::vector<float> out(m * 9);
  if (given.empty()) {
    for (std::size_t t = 0; t < m; ++t)
      for (int k = 0; k < 3; ++k) {
        const Vec3& n = mesh.vertex_normal(mesh.triangle(t)[static_cast<std::size_t>(k)]);
        out[t * 9 + 3 * k] = static_cast<float>(n.x);
        out[t * 9 + 3 * k + 1] = static_cast<float>(n.y);
        out[t * 9 + 3 * k + 2] = static_cast<float>(n.z);
      }
    return out;
  }
  if (given.size() != m * 9)
    throw InvalidInput("corner normals must hold 3 values per triangle corner: expected " + std::to_string(m * 9) +
                       ", got " + std::to_string(given.size()));
  check_finite(given, "corner normals");
  for (std::size_t c = 0; c < m * 3; ++c) {
    Vec3 n = normalized(read3(given, 3 * c));
    if (length_squared(n) == 0) n = mesh.triangle_normal(c / 3);
    out[3 * c] = static_cast<float>(n.x);
    out[3 * c + 1] = static_cast<float>(n.y);
    out[3 * c + 2] = static_cast<float>(n.z);
  }
  return out;
}

std::vector<float> derive_corner_tangents(const SurfaceMesh& mesh, std::span<const float> uvs,
                                          std::span<const float> normals) {
  const std::size_t m = mesh.triangle_count();
  // Per corner: the triangle's tangent and bitangent in the corner normal's plane, angle-weighted.
  std::vector<Vec3> tangent(m * 3), bitangent(m * 3);
  std::vector<CornerKey> keys(m * 3);
  tbb::parallel_for(std::size_t{0}, m, [&](std::size_t t) {
    const Triangle& tri = mesh.triangle(t);
    const Vec3 p[3] = {mesh.position(tri[0]), mesh.position(tri[1]), mesh.position(tri[2])};
    const double u[3] = {uvs[t * 6], uvs[t * 6 + 2], uvs[t * 6 + 4]};
    const double v[3] = {uvs[t * 6 + 1], uvs[t * 6 + 3], uvs[t * 6 + 5]};
    const Vec3 e1 = p[1] - p[0], e2 = p[2] - p[0];
    const double du1 = u[1] - u[0], dv1 = v[1] - v[0], du2 = u[2] - u[0], dv2 = v[2] - v[0];
    const double det = du1 * dv2 - du2 * dv1;
    for (int k = 0; k < 3; ++k) {
      const std::size_t c = t * 3 + static_cast<std::size_t>(k);
      keys[c] = {tri[static_cast<std::size_t>(k)], bits(uvs[t * 6 + 2 * k]), bits(uvs[t * 6 + 2 * k + 1]), det < 0};
    }
    if (!(std::fabs(det) > 1e-20) || mesh.is_degenerate(t)) return;
    const Vec3 dpdu = (e1 * dv2 - e2 * dv1) / det, dpdv = (e2 * du1 - e1 * du2) / det;
    for (int k = 0; k < 3; ++k) {
      const std::size_t c = t * 3 + static_cast<std::size_t>(k);
      const Vec3 n = read3(normals, 3 * c);
      const Vec3 a = normalized(p[(k + 1) % 3] - p[k]), b = normalized(p[(k + 2) % 3] - p[k]);
      const double angle = std::acos(std::clamp(dot(a, b), -1.0, 1.0));
      tangent[c] = normalized(dpdu - n * dot(n, dpdu)) * angle;
      bitangent[c] = normalized(dpdv - n * dot(n, dpdv)) * angle;
    }
  });
  // Group the corners (sorted keys: the sums are the same on every run), sum, orthonormalize.
  std::vector<std::uint32_t> order(m * 3);
  for (std::size_t c = 0; c < order.size(); ++c) order[c] = static_cast<std::uint32_t>(c);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return keys[a] < keys[b]; });
  std::vector<float> out(m * 12);
  for (std::size_t g = 0; g < order.size();) {
    std::size_t end = g + 1;
    while (end < order.size() && keys[order[end]] == keys[order[g]]) ++end;
    Vec3 t_sum, b_sum;
    for (std::size_t k = g; k < end; ++k) {
      t_sum += tangent[order[k]];
      b_sum += bitangent[order[k]];
    }
    for (std::size_t k = g; k < end; ++k) {
      const std::size_t c = order[k];
      const Vec3 n = read3(normals, 3 * c);
      Vec3 t = normalized(t_sum - n * dot(n, t_sum));
      if (length_squared(t) == 0) {
        Vec3 unused;
        orthonormal_basis(n, t, unused);
      }
      const double sign = dot(cross(n, t), b_sum) < 0 ? -1.0 : 1.0;
      out[4 * c] = static_cast<float>(t.x);
      out[4 * c + 1] = static_cast<float>(t.y);
      out[4 * c + 2] = static_cast<float>(t.z);
      out[4 * c + 3] = static_cast<float>(sign);
    }
    g = end;
  }
  return out;
}

CornerFrames corner_frames(const SurfaceMesh& mesh, std::span<const float> uvs, std::span<const float> corner_normals,
                           std::span<const float> corner_tangents) {
  const std::size_t m = mesh.triangle_count();
  if (uvs.size() != m * 6)
    throw InvalidInput("uvs must hold 2 values per triangle corner: expected " + std::to_string(m * 6) + ", got " +
                       std::to_string(uvs.size()));
  CornerFrames frames;
  frames.normals = corner_normals_or_smooth(mesh, corner_normals);
  if (corner_tangents.empty()) {
    frames.tangents = derive_corner_tangents(mesh, uvs, frames.normals);
    return frames;
  }
  if (corner_tangents.size() != m * 12)
    throw InvalidInput("corner tangents must hold 4 values (x, y, z, bitangent sign) per triangle corner: expected " +
                       std::to_string(m * 12) + ", got " + std::to_string(corner_tangents.size()));
  check_finite(corner_tangents, "corner tangents");
  frames.tangents.assign(corner_tangents.begin(), corner_tangents.end());
  // Only the sign of the fourth value counts (MikkTSpace gives exactly +1 or -1).
  for (std::size_t c = 0; c < m * 3; ++c) frames.tangents[4 * c + 3] = frames.tangents[4 * c + 3] < 0 ? -1.0f : 1.0f;
  return frames;
}

}  // namespace corrode
