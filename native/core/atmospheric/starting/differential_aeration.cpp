#include "core/atmospheric/starting/differential_aeration.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "core/fields/ray_sampling.h"
#include "core/rays/ray_scene.h"
#include "core/util/errors.h"
#include "core/util/parallel.h"
#include "core/util/random.h"

namespace corrode {

namespace {

// corrode::Random stream of the aeration rays, apart from the fields' streams.
constexpr std::uint64_t kAerationStream = 0xae2a7e0ull;
// Rays per batched scene call; they share the face's origin, which packets trace well.
constexpr int kBlock = 16;

void validate(const AerationSettings& s) {
  if (!std::isfinite(s.distance) || s.distance < 0)
    throw InvalidInput("differential aeration: distance must be finite and >= 0 metres, got " +
                       std::to_string(s.distance));
  if (!(s.jump > 0 && s.jump <= 1))
    throw InvalidInput("differential aeration: jump must lie in (0, 1], got " + std::to_string(s.jump));
  if (s.rays < 1 || s.rays > 1024)
    throw InvalidInput("differential aeration: rays must lie in [1, 1024], got " + std::to_string(s.rays));
}

// Ray i of `count` over the hemisphere around unit n, cosine-weighted (the solid angle as the
// face "sees" it, seed 001 sect. 3.1): cos^2(theta) stratified in `count` equal strata, each
// jittered, with golden-angle azimuths turned by a per-face random offset.
class CosineHemisphere {
 public:
  CosineHemisphere(const Vec3& n, int count, Random& random) : n_(n), count_(count), random_(random) {
    orthonormal_basis(n_, t_, b_);
    rotation_ = random_.uniform();
  }
  Vec3 direction(int i) {
    constexpr double golden_turns = 0.38196601125010515;  // (3 - sqrt 5) / 2
    const double u = (i + random_.uniform()) / count_;   // sin^2(theta), uniform in its stratum
    const double sin_theta = std::sqrt(u), cos_theta = std::sqrt(1.0 - u);
    const double phi = 2.0 * std::numbers::pi * (rotation_ + golden_turns * i);
    return t_ * (sin_theta * std::cos(phi)) + b_ * (sin_theta * std::sin(phi)) + n_ * cos_theta;
  }

 private:
  Vec3 n_, t_, b_;
  int count_;
  Random& random_;
  double rotation_;
};

}  // namespace

DifferentialAeration find_differential_aeration(const SurfaceMesh& mesh, const std::vector<SurfaceMesh>& others,
                                                const AerationSettings& settings, Progress::Span progress) {
  validate(settings);
  const double distance = settings.distance > 0 ? settings.distance : 2e-3 * mesh.bounding_diagonal();
  const std::size_t T = mesh.triangle_count();
  DifferentialAeration result;
  result.eta.assign(T, 0.0f);
  result.uneven_face.assign(T, 0);

  const RayScene scene(mesh, others);
  // Rays leave from the centroid lifted a little along the normal, and ignore hits closer than
  // the ray epsilon the fields use, so a face never closes its own hemisphere.
  const double eps = ray_epsilon(mesh);
  const double lift = std::max(eps, 1e-3 * mesh.mean_edge_length());
  const float tnear = static_cast<float>(eps);
  const int rays = settings.rays;

  // eta_f: the share of the hemisphere closed by geometry nearer than `distance` (sect. 3.1,
  // "proportion of solid angle corresponding to near faces"). One Random per face, keyed by its
  // index: the result does not depend on the thread count.
  parallel_for_reporting(T, progress.head(0.95), [&](std::size_t t) {
    if (mesh.is_degenerate(t)) return;
    const Triangle& tri = mesh.triangle(t);
    const Vec3& n = mesh.triangle_normal(t);
    const Vec3 centroid = (mesh.position(tri[0]) + mesh.position(tri[1]) + mesh.position(tri[2])) / 3.0;
    Random random(settings.seed, kAerationStream, t);
    CosineHemisphere hemisphere(n, rays, random);
    Vec3 origins[kBlock], directions[kBlock];
    float tfar[kBlock];
    bool hit[kBlock];
    std::fill(origins, origins + kBlock, centroid + n * lift);
    std::fill(tfar, tfar + kBlock, static_cast<float>(distance));
    int hits = 0;
    for (int start = 0; start < rays; start += kBlock) {
      const int m = std::min(kBlock, rays - start);
      for (int k = 0; k < m; ++k) directions[k] = hemisphere.direction(start + k);
      scene.occluded(static_cast<std::size_t>(m), origins, directions, tnear, tfar, hit);
      for (int k = 0; k < m; ++k) hits += hit[k];
    }
    result.eta[t] = static_cast<float>(static_cast<double>(hits) / rays);
  });

  // A face is aerated unevenly where eta jumps across it: |eta_f - eta_g| > jump for a face g
  // sharing a vertex ("varies strongly with respect to ... neighboring faces", sect. 3.1).
  parallel_for_reporting(T, progress.tail(0.95), [&](std::size_t t) {
    if (mesh.is_degenerate(t)) return;
    for (const std::uint32_t v : mesh.triangle(t))
      for (const std::uint32_t g : mesh.vertex_triangles(v))
        if (std::abs(result.eta[t] - result.eta[g]) > settings.jump) {
          result.uneven_face[t] = 1;
          return;
        }
  });
  result.uneven_faces = static_cast<std::size_t>(std::count(result.uneven_face.begin(), result.uneven_face.end(), 1));
  return result;
}

}  // namespace corrode
