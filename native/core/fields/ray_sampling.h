// The per-vertex ray directions of the accessibility and current fields, in one place so that
// the fields and the benchmark (which replays the identical rays against bare scene queries)
// cannot drift apart. Each sampler is a pure function of (seed, vertex, sample index): results
// do not depend on the thread count or visiting order.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/math/vec3.h"
#include "core/mesh/surface_mesh.h"

namespace corrode {

// corrode::Random streams, so fields that share a seed draw independent numbers.
inline constexpr std::uint64_t kAccessibilityStream = 0xacce55ull;
inline constexpr std::uint64_t kCurrentStream = 0xc022e47ull;

// The most samples one directions() call fills: the stages' blocks of rays.
inline constexpr int kSampleBatch = 16;

// Distance in metres by which rays start off the surface (along the vertex normal, and again as
// tnear): far above float rounding at the mesh's coordinates, far below its edge length, so a
// ray grazing the vertex's own triangles cannot hit them.
double ray_epsilon(const SurfaceMesh& mesh);

// `count` directions over the hemisphere around unit normal n, one per equal solid-angle
// stratum of cos(theta) (descending with the index, so sample 0 is nearest the normal), with
// golden-angle azimuths (a spherical Fibonacci set). Each stratum is jittered and the whole set
// rotated about n by a per-vertex draw from (seed, vertex).
class HemisphereSampler {
 public:
  HemisphereSampler(const Vec3& n, int count, std::uint64_t seed, std::size_t vertex);
  int count() const { return count_; }
  // Unit direction of sample i in [0, count); cos_theta = direction . n, in (0, 1].
  Vec3 direction(int i, double& cos_theta) const;
  // Samples first, first + stride, ... (n of them, n <= kSampleBatch) at once: the same bits as
  // direction(), two at a time where the CPU has SSE2.
  void directions(int first, int n, Vec3* out, double* cos_theta, int stride = 1) const;

 private:
  // Sample i's cos(theta) about the normal and azimuth in turns.
  void polar(int i, double& cos_theta, double& turns) const;

  Vec3 n_, t_, b_;
  int count_;
  std::uint64_t start_;  // state of corrode::Random(seed, stream, vertex)
  double rotation_;      // azimuth offset, turns
};

// `count` directions on the cone of half-angle theta_max around unit axis, the distant disk of
// seed 000 sect. 4.1: cos(theta) = (1 - u1) + u1 cos(theta_max), phi = 2 pi u2, (u1, u2) one
// jittered point per cell of a rows x cols grid (rows = floor(sqrt(count)); when count is not
// a square the rows hold count / rows or one more cells). The grid and frame are shared by all
// vertices; at(vertex) gives that vertex's jitter, drawn from (seed, vertex).
class ConeSampler {
 public:
  ConeSampler(const Vec3& axis, double cos_theta_max, int count, std::uint64_t seed);
  int count() const { return count_; }

  // One sample of one vertex (Vertex::draw), so that the samples of several vertices can be
  // drawn in one call.
  struct Draw {
    std::uint64_t state;
    int sample;
  };

  class Vertex {
   public:
    // Unit direction of sample i in [0, count); weight = its cell's share of the disk (the
    // weights sum to 1; all 1/count when count is a square).
    Vec3 direction(int i, double& weight) const { return cone_.direction(state_, i, weight); }
    // Samples first, first + stride, ... (n of them, n <= kSampleBatch) at once: the same bits
    // as direction().
    void directions(int first, int n, Vec3* out, double* weight, int stride = 1) const {
      cone_.directions(state_, first, n, out, weight, stride);
    }
    Draw draw(int i) const { return {state_, i}; }

   private:
    friend class ConeSampler;
    Vertex(const ConeSampler& cone, std::uint64_t state) : cone_(cone), state_(state) {}
    const ConeSampler& cone_;
    std::uint64_t state_;  // of corrode::Random(seed, kCurrentStream, vertex)
  };
  Vertex at(std::size_t vertex) const;
  // The directions and weights of n draws (any n, of any vertices): the same bits as each
  // vertex's direction(). The disk's frame is the same for every vertex, so a group of
  // vertices' samples go through the vector sine and cosine together, where one vertex's
  // own few left most of the vector unit waiting on each other.
  void directions(const Draw* draws, int n, Vec3* out, double* weight) const;
  // The centre of sample i's cell, the same for every vertex (no jitter), and its weight: where
  // the shared rays (ray_sharing.h) weigh a sample the vertex borrows from its ring.
  Vec3 centre(int i, double& weight) const;

 private:
  Vec3 direction(std::uint64_t state, int i, double& weight) const;
  // Sample i's cos(theta) about the axis and azimuth in turns, and its weight.
  void polar(std::uint64_t state, int i, double& cos_theta, double& turns, double& weight) const;
  // The same at jitters (u, v) in [0, 1) of the cell's rows and columns.
  void polar_at(int i, double u, double v, double& cos_theta, double& turns, double& weight) const;
  void directions(std::uint64_t state, int first, int n, Vec3* out, double* weight, int stride) const;

  Vec3 axis_, t_, b_;
  double cos_max_;
  std::uint64_t key_;  // of (seed, kCurrentStream): at(vertex) hashes only the vertex
  int count_;
  // The grid: extra_rows_ rows of long_row_ cells (long_cells_ in all), then short_row_ cells.
  int long_cells_, long_row_, short_row_, extra_rows_;
  double inv_rows_, inv_long_row_, inv_short_row_;
};

}  // namespace corrode
