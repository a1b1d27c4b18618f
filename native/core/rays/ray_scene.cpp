#include "core/rays/ray_scene.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstddef>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/rays/embree_compat.h"
#include "core/util/errors.h"
#include "core/util/large_buffer.h"
#include "core/util/parallel.h"

namespace corrode {

namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();

// Embree reports errors through a callback on the thread that made the failing call. The
// callback must not throw through Embree's C interface, so it only records the error; every
// build step then calls check(), which turns a recorded error into an exception.
struct PendingError {
  RTCError code = RTC_ERROR_NONE;
  std::string message;
};
thread_local PendingError pending_error;

void record_error(void*, RTCError code, const char* message) {
  if (pending_error.code != RTC_ERROR_NONE) return;  // keep the first, it names the cause
  pending_error.code = code;
  pending_error.message = message ? message : "";
}

std::string error_name(RTCError code) {
  switch (code) {
    case RTC_ERROR_NONE: return "no error";
    case RTC_ERROR_INVALID_ARGUMENT: return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION: return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY: return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU: return "unsupported CPU";
    case RTC_ERROR_CANCELLED: return "cancelled";
    default: return "unknown error";
  }
}

void check(const char* step) {
  if (pending_error.code == RTC_ERROR_NONE) return;
  const PendingError error = pending_error;
  pending_error = {};
  const std::string what =
      std::string("Embree ") + step + " failed: " + error_name(error.code) +
      (error.message.empty() ? "" : " (" + error.message + ")");
  // Invalid arguments come from data Embree refuses (e.g. too many primitives); anything else
  // is the machine or the library, not the input.
  if (error.code == RTC_ERROR_INVALID_ARGUMENT) throw InvalidInput(what);
  throw std::runtime_error(what);
}

// One device for the process: creating a device starts Embree's task scheduler and checks the
// CPU, too costly per scene. Deliberately never released: releasing it from a static
// destructor can run after TBB's own teardown at exit. rtcNewDevice neither prints nor aborts
// when it fails (it returns null and leaves a thread error); that becomes an exception here and
// creation is retried on the next scene, since a throwing static initialiser runs again.
RTCDevice create_device() {
  RTCDevice device = rtcNewDevice(nullptr);
  if (!device) {
    const RTCError code = rtcGetDeviceError(nullptr);
    throw std::runtime_error("Embree device creation failed: " + error_name(code));
  }
  rtcSetDeviceErrorFunction(device, record_error, nullptr);
  return device;
}

RTCDevice shared_device() {
  static RTCDevice device = create_device();
  return device;
}

// Packet width for the batched queries. The fields hand over the rays of one vertex at a time
// (a shared origin, and for currents a narrow cone), which packets trace faster than single
// rays. Measured with tests/bench on AVX-512 (Embree 3.13, one thread): 8-wide packets gave
// +15% (accessibility) and +25% (currents) over rtcOccluded1/rtcIntersect1 loops, 16-wide
// 5-10% less than 8-wide; so 8 where the device has it, else the widest it has.
int packet_width(RTCDevice device) {
  if (rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED)) return 8;
  if (rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED)) return 16;
  if (rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_NATIVE_RAY4_SUPPORTED)) return 4;
  return 1;
}

template <int W> struct Packet;
template <> struct Packet<4> { using Ray = RTCRay4; using RayHit = RTCRayHit4; };
template <> struct Packet<8> { using Ray = RTCRay8; using RayHit = RTCRayHit8; };
template <> struct Packet<16> { using Ray = RTCRay16; using RayHit = RTCRayHit16; };

// An empty or malformed segment is skipped rather than handed to Embree.
bool valid_segment(float tnear, float tfar) { return tnear >= 0 && tfar >= tnear; }

void set_ray(RTCRay& r, const Vec3& o, const Vec3& d, float tnear, float tfar) {
  r.org_x = static_cast<float>(o.x);
  r.org_y = static_cast<float>(o.y);
  r.org_z = static_cast<float>(o.z);
  r.tnear = tnear;
  r.dir_x = static_cast<float>(d.x);
  r.dir_y = static_cast<float>(d.y);
  r.dir_z = static_cast<float>(d.z);
  r.time = 0;
  r.tfar = tfar;
  r.mask = ~0u;  // Embree 4 geometries default to mask 1; all bits set matches either version
  r.id = 0;
  r.flags = 0;
}

template <class R>
void set_lane(R& r, int k, const Vec3& o, const Vec3& d, float tnear, float tfar) {
  r.org_x[k] = static_cast<float>(o.x);
  r.org_y[k] = static_cast<float>(o.y);
  r.org_z[k] = static_cast<float>(o.z);
  r.tnear[k] = tnear;
  r.dir_x[k] = static_cast<float>(d.x);
  r.dir_y[k] = static_cast<float>(d.y);
  r.dir_z[k] = static_cast<float>(d.z);
  r.time[k] = 0;
  r.tfar[k] = tfar;
  r.mask[k] = ~0u;
  r.id[k] = static_cast<unsigned>(k);
  r.flags[k] = 0;
}

// Fills lanes [0, n) from rays [start, start + n) and returns the valid mask; idle lanes copy
// the first active ray so the SIMD code never reads garbage.
template <int W, class R>
bool fill_packet(R& r, int* valid, std::size_t start, int n, const Vec3* o, const Vec3* d,
                 float tnear, const float* tfar) {
  int first = -1;
  for (int k = 0; k < n; ++k) {
    const std::size_t i = start + static_cast<std::size_t>(k);
    valid[k] = valid_segment(tnear, tfar[i]) ? -1 : 0;
    if (valid[k] && first < 0) first = k;
  }
  if (first < 0) return false;
  for (int k = 0; k < W; ++k) {
    const int lane = (k < n && valid[k]) ? k : first;
    const std::size_t i = start + static_cast<std::size_t>(lane);
    set_lane(r, k, o[i], d[i], tnear, tfar[i]);
    if (k >= n) valid[k] = 0;
  }
  return true;
}

template <int W>
void occluded_packets(RTCScene scene, std::size_t count, const Vec3* o, const Vec3* d,
                      float tnear, const float* tfar, bool* out) {
  embree::QueryContext query;
  for (std::size_t start = 0; start < count; start += W) {
    const int n = static_cast<int>(std::min<std::size_t>(W, count - start));
    alignas(64) typename Packet<W>::Ray packet;
    alignas(64) int valid[W];
    if (!fill_packet<W>(packet, valid, start, n, o, d, tnear, tfar)) {
      std::fill(out + start, out + start + n, false);
      continue;
    }
    embree::occluded(valid, scene, query, packet);
    for (int k = 0; k < n; ++k) out[start + k] = valid[k] && packet.tfar[k] == -kInfinity;
  }
}

template <int W>
void intersect_packets(RTCScene scene, std::size_t count, const Vec3* o, const Vec3* d,
                       float tnear, const float* tfar, float* distance) {
  embree::QueryContext query;
  for (std::size_t start = 0; start < count; start += W) {
    const int n = static_cast<int>(std::min<std::size_t>(W, count - start));
    alignas(64) typename Packet<W>::RayHit packet;
    alignas(64) int valid[W];
    if (!fill_packet<W>(packet.ray, valid, start, n, o, d, tnear, tfar)) {
      std::fill(distance + start, distance + start + n, kInfinity);
      continue;
    }
    for (int k = 0; k < W; ++k)
      packet.hit.geomID[k] = packet.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    embree::intersect(valid, scene, query, packet);
    for (int k = 0; k < n; ++k) {
      const bool hit = valid[k] && packet.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
      distance[start + k] = hit ? packet.ray.tfar[k] : kInfinity;
    }
  }
}

void occluded_single(RTCScene scene, std::size_t count, const Vec3* o, const Vec3* d,
                     float tnear, const float* tfar, bool* out) {
  embree::QueryContext query;
  for (std::size_t i = 0; i < count; ++i) {
    out[i] = false;
    if (!valid_segment(tnear, tfar[i])) continue;
    RTCRay ray;
    set_ray(ray, o[i], d[i], tnear, tfar[i]);
    embree::occluded(scene, query, ray);
    out[i] = ray.tfar == -kInfinity;
  }
}

void intersect_single(RTCScene scene, std::size_t count, const Vec3* o, const Vec3* d,
                      float tnear, const float* tfar, float* distance) {
  embree::QueryContext query;
  for (std::size_t i = 0; i < count; ++i) {
    distance[i] = kInfinity;
    if (!valid_segment(tnear, tfar[i])) continue;
    RTCRayHit rayhit;
    set_ray(rayhit.ray, o[i], d[i], tnear, tfar[i]);
    rayhit.hit.geomID = rayhit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    embree::intersect(scene, query, rayhit);
    if (rayhit.hit.geomID != RTC_INVALID_GEOMETRY_ID) distance[i] = rayhit.ray.tfar;
  }
}

// The float copies Embree reads of one mesh, held by the scene until Embree is done with them:
// the point query callback reads its triangles here too. Allocated as large buffers and filled
// in parallel: Embree's own buffers come from the heap, which maps blocks this large afresh on
// 4 KiB pages, and filling them took a tenth of a 4M-triangle build (serial, a page fault every
// 4 KiB). Triangle indices stay aligned with the mesh's; degenerate triangles have zero area
// and are never hit.
struct MeshBuffers {
  LargeVector<float> vertices;    // 3 per vertex, then padding
  LargeVector<unsigned> indices;  // 3 per triangle
};

// Embree reads the last vertex with a 16-byte load (blender-notes, "Embree 3 -> 4"): one float
// of padding past it.
constexpr std::size_t kVertexPadding = 1;
constexpr std::size_t kCopyGrain = std::size_t{1} << 14;

MeshBuffers float_copies(const SurfaceMesh& mesh) {
  MeshBuffers m;
  m.vertices.resize(3 * mesh.vertex_count() + kVertexPadding);
  m.indices.resize(3 * mesh.triangle_count());
  m.vertices.back() = 0;
  parallel_blocks(mesh.vertex_count(), kCopyGrain, [&](std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v != end; ++v) {
      const Vec3& p = mesh.position(v);
      for (int k = 0; k < 3; ++k) m.vertices[3 * v + k] = static_cast<float>(p[k]);
    }
  });
  parallel_blocks(mesh.triangle_count(), kCopyGrain, [&](std::size_t begin, std::size_t end) {
    for (std::size_t t = begin; t != end; ++t) {
      const Triangle& tri = mesh.triangle(t);
      for (int k = 0; k < 3; ++k) m.indices[3 * t + k] = tri[k];
    }
  });
  return m;
}

// Adds one mesh, through its float copies, as triangle geometry `id`.
void attach_mesh(RTCDevice device, RTCScene scene, const SurfaceMesh& mesh, const MeshBuffers& m,
                 unsigned id) {
  RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  check("geometry creation");
  struct Release {
    RTCGeometry g;
    ~Release() { rtcReleaseGeometry(g); }
  } release{geometry};
  rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                             m.vertices.data(), 0, 3 * sizeof(float), mesh.vertex_count());
  check("vertex buffer");
  rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                             m.indices.data(), 0, 3 * sizeof(unsigned), mesh.triangle_count());
  check("index buffer");
  rtcCommitGeometry(geometry);
  check("geometry commit");
  rtcAttachGeometryByID(scene, geometry, id);
  check("geometry attachment");
}

// Closest point to p on triangle abc (Ericson, Real-Time Collision Detection, sect. 5.1.5):
// find the Voronoi region of p (a vertex, an edge or the face) from barycentric signs.
Vec3 closest_point_on_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double l2 = length_squared(ab);
  const double t = l2 > 0 ? std::clamp(dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
  return a + ab * t;
}

Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double sum = va + vb + vc;
  if (!(sum > 0)) {
    // A degenerate (zero-area) triangle is its longest edge: the nearest of the three.
    const Vec3 q[3] = {closest_point_on_segment(p, a, b), closest_point_on_segment(p, b, c),
                       closest_point_on_segment(p, c, a)};
    int best = 0;
    for (int k = 1; k < 3; ++k)
      if (length_squared(q[k] - p) < length_squared(q[best] - p)) best = k;
    return q[best];
  }
  return a + ab * (vb / sum) + ac * (vc / sum);
}

// State of one closest_distance call, handed to the callback through userPtr.
struct ClosestQuery {
  const std::vector<MeshBuffers>* meshes;
  Vec3 p;
  double best_squared;  // squared distance of the best triangle so far (max_distance^2 at first)
  float slack;          // float rounding of the query point, added to the radius Embree culls with
  unsigned geometry = RTC_INVALID_GEOMETRY_ID;
  unsigned triangle = RTC_INVALID_GEOMETRY_ID;
};

Vec3 vertex_at(const MeshBuffers& m, unsigned v) {
  const float* x = m.vertices.data() + 3 * static_cast<std::size_t>(v);
  return {x[0], x[1], x[2]};
}

// Called by Embree for each triangle in the BVH leaves the query sphere reaches. Distances are
// taken in double from the float vertices Embree traverses, so the BVH and the answer agree.
bool closest_point_callback(RTCPointQueryFunctionArguments* args) {
  auto& q = *static_cast<ClosestQuery*>(args->userPtr);
  const MeshBuffers& m = (*q.meshes)[args->geomID];
  const unsigned* tri = m.indices.data() + 3 * static_cast<std::size_t>(args->primID);
  const Vec3 a = vertex_at(m, tri[0]), b = vertex_at(m, tri[1]), c = vertex_at(m, tri[2]);
  const double d2 = length_squared(closest_point_on_triangle(q.p, a, b, c) - q.p);
  const bool tie_won = d2 == q.best_squared &&
                       (args->geomID < q.geometry ||
                        (args->geomID == q.geometry && args->primID < q.triangle));
  if (!(d2 < q.best_squared) && !tie_won) return false;
  q.best_squared = d2;
  q.geometry = args->geomID;
  q.triangle = args->primID;
  // Shrink the search sphere, but never below the best distance: Embree culls in float around
  // the float query point, so pad by its rounding and round up; ties are still visited.
  const float radius = std::nextafter(static_cast<float>(std::sqrt(d2)) + q.slack, kInfinity);
  if (radius < args->query->radius) {
    args->query->radius = radius;
    return true;
  }
  return false;
}

}  // namespace

bool RayHit::hit() const { return std::isfinite(distance); }

struct RayScene::Impl {
  RTCScene scene = nullptr;
  int width = 1;
  std::vector<MeshBuffers> meshes;  // by geometry id
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
  }
};

RayScene::RayScene(const SurfaceMesh& mesh, const std::vector<SurfaceMesh>& occluders)
    : impl_(std::make_unique<Impl>()) {
  pending_error = {};
  RTCDevice device = shared_device();
  impl_->width = packet_width(device);
  impl_->scene = rtcNewScene(device);
  check("scene creation");
  // Rays start on the surface and on gridded meshes often pass exactly through edges and
  // vertices (a 45 degree shadow ray across a slot wall does): without the robust (watertight)
  // traversal some of them slip through. It costs about 20% of throughput here. Medium
  // quality: a 1M triangle build takes 0.3 s against 1.5 s for high (reference/physics.md).
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_MEDIUM);
  check("scene setup");
  impl_->meshes.reserve(1 + occluders.size());
  const auto add = [&](const SurfaceMesh& m, unsigned id) {
    impl_->meshes.push_back(float_copies(m));
    attach_mesh(device, impl_->scene, m, impl_->meshes.back(), id);
  };
  add(mesh, 0);
  for (std::size_t k = 0; k < occluders.size(); ++k) add(occluders[k], static_cast<unsigned>(k + 1));
  rtcCommitScene(impl_->scene);
  check("scene build");
}

RayScene::~RayScene() = default;

bool RayScene::occluded(const Vec3& origin, const Vec3& direction, float tnear,
                        float tfar) const {
  bool out = false;
  occluded_single(impl_->scene, 1, &origin, &direction, tnear, &tfar, &out);
  return out;
}

RayHit RayScene::intersect(const Vec3& origin, const Vec3& direction, float tnear,
                           float tfar) const {
  RayHit result{kInfinity, RTC_INVALID_GEOMETRY_ID, RTC_INVALID_GEOMETRY_ID};
  if (!valid_segment(tnear, tfar)) return result;
  embree::QueryContext query;
  RTCRayHit rayhit;
  set_ray(rayhit.ray, origin, direction, tnear, tfar);
  rayhit.hit.geomID = rayhit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  embree::intersect(impl_->scene, query, rayhit);
  if (rayhit.hit.geomID != RTC_INVALID_GEOMETRY_ID)
    result = {rayhit.ray.tfar, rayhit.hit.geomID, rayhit.hit.primID};
  return result;
}

void RayScene::occluded(std::size_t count, const Vec3* origins, const Vec3* directions,
                        float tnear, const float* tfar, bool* out) const {
  const RTCScene s = impl_->scene;
  switch (impl_->width) {
    case 16: return occluded_packets<16>(s, count, origins, directions, tnear, tfar, out);
    case 8: return occluded_packets<8>(s, count, origins, directions, tnear, tfar, out);
    case 4: return occluded_packets<4>(s, count, origins, directions, tnear, tfar, out);
    default: return occluded_single(s, count, origins, directions, tnear, tfar, out);
  }
}

void RayScene::intersect(std::size_t count, const Vec3* origins, const Vec3* directions,
                         float tnear, const float* tfar, float* distance_out) const {
  const RTCScene s = impl_->scene;
  switch (impl_->width) {
    case 16: return intersect_packets<16>(s, count, origins, directions, tnear, tfar, distance_out);
    case 8: return intersect_packets<8>(s, count, origins, directions, tnear, tfar, distance_out);
    case 4: return intersect_packets<4>(s, count, origins, directions, tnear, tfar, distance_out);
    default: return intersect_single(s, count, origins, directions, tnear, tfar, distance_out);
  }
}

float RayScene::closest_distance(const Vec3& p, float max_distance, unsigned* geometry_out,
                                 unsigned* triangle_out) const {
  if (geometry_out) *geometry_out = RTC_INVALID_GEOMETRY_ID;
  if (triangle_out) *triangle_out = RTC_INVALID_GEOMETRY_ID;
  if (!(max_distance >= 0)) return kInfinity;  // also NaN
  const double limit = static_cast<double>(max_distance);
  const double magnitude = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  const float slack = static_cast<float>(2.0 * FLT_EPSILON * magnitude);
  ClosestQuery q{&impl_->meshes, p, std::isinf(limit) ? kInfinity : limit * limit, slack};
  alignas(16) RTCPointQuery query;
  query.x = static_cast<float>(p.x);
  query.y = static_cast<float>(p.y);
  query.z = static_cast<float>(p.z);
  query.time = 0;
  // Padded like the callback's radius, so a surface at exactly max_distance is found; the
  // exact bound is best_squared.
  query.radius = std::isinf(max_distance) ? kInfinity : std::nextafter(max_distance + slack, kInfinity);
  embree::PointQueryContext context;
  embree::point_query(impl_->scene, context, query, closest_point_callback, &q);
  if (q.geometry == RTC_INVALID_GEOMETRY_ID) return kInfinity;
  if (geometry_out) *geometry_out = q.geometry;
  if (triangle_out) *triangle_out = q.triangle;
  return static_cast<float>(std::sqrt(q.best_squared));
}

}  // namespace corrode
