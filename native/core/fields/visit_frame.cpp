#include "core/fields/visit_frame.h"

#include <atomic>
#include <string>

#include "core/util/errors.h"
#include "core/util/parallel.h"

namespace corrode {

namespace {

constexpr std::size_t kGrain = std::size_t{1} << 14;

}  // namespace

VisitFrame::VisitFrame(const SurfaceMesh& mesh, std::span<const std::uint32_t> order,
                       const RaySharing& plan)
    : VisitFrame(mesh, order) {
  set_plan(plan, order);
}

VisitFrame::VisitFrame(const SurfaceMesh& mesh, std::span<const std::uint32_t> order) {
  const std::size_t n = mesh.vertex_count();
  if (order.size() != n)
    throw InvalidInput("visit order: " + std::to_string(order.size()) + " entries for " +
                       std::to_string(n) + " vertices");
  // Each vertex's position in the order; a vertex left without one means the order repeats
  // another (relaxed atomic stores: a repeated vertex is written twice, and refused below).
  const std::uint32_t none = static_cast<std::uint32_t>(n);
  LargeVector<std::uint32_t> rank(n);
  parallel_blocks(n, kGrain, [&](std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v != end; ++v) rank[v] = none;
  });
  parallel_blocks(n, kGrain, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i != end; ++i) {
      if (order[i] >= n) continue;  // refused below: its slot stays empty
      std::atomic_ref<std::uint32_t>(rank[order[i]]).store(static_cast<std::uint32_t>(i), std::memory_order_relaxed);
    }
  });
  std::atomic<bool> complete{true};
  parallel_blocks(n, kGrain, [&](std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v != end; ++v)
      if (rank[v] == none) complete.store(false, std::memory_order_relaxed);
  });
  if (!complete) throw InvalidInput("visit order: not a permutation of the mesh's vertices");

  positions_.resize(n);
  normals_.resize(n);
  factor_.resize(n);
  own_class_.resize(n);
  ring_start_.resize(n + 1);
  parallel_blocks(n, kGrain, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i != end; ++i) {
      const std::size_t v = order[i];
      factor_[i] = 1;
      own_class_[i] = 0;
      const Vec3& position = mesh.position(v);
      const Vec3& normal = mesh.vertex_normal(v);
      positions_[i] = {position.x, position.y, position.z};
      normals_[i] = {normal.x, normal.y, normal.z};
      ring_start_[i + 1] = mesh.vertex_neighbours(v).size();
    }
  });
  ring_start_[0] = 0;
  for (std::size_t i = 0; i < n; ++i) ring_start_[i + 1] += ring_start_[i];
  ring_.resize(ring_start_[n]);
  parallel_blocks(n, kGrain, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i != end; ++i) {
      std::uint32_t* out = ring_.data() + ring_start_[i];
      for (std::uint32_t u : mesh.vertex_neighbours(order[i])) *out++ = rank[u];
    }
  });
}

void VisitFrame::set_plan(const RaySharing& plan, std::span<const std::uint32_t> order) {
  const std::size_t n = size();
  if (plan.factor.size() != n || plan.colour.size() != n)
    throw InvalidInput("ray sharing: the plan is for another mesh");
  if (order.size() != n)
    throw InvalidInput("visit order: " + std::to_string(order.size()) + " entries for a frame of " +
                       std::to_string(n) + " vertices");
  std::atomic<bool> factors_valid{true};
  parallel_blocks(n, kGrain, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i != end; ++i) {
      const std::size_t v = order[i];
      if (plan.factor[v] < 1 || plan.factor[v] > 4) {  // a plan splits samples in 1 to 4 classes
        factors_valid.store(false, std::memory_order_relaxed);
        factor_[i] = 1;
        own_class_[i] = 0;
      } else {
        factor_[i] = plan.factor[v];
        own_class_[i] = static_cast<std::uint8_t>(plan.colour[v] % plan.factor[v]);
      }
    }
  });
  if (!factors_valid) throw InvalidInput("ray sharing: the plan has a factor outside 1 to 4");
}

const VisitFrame& visit_frame(const SurfaceMesh& mesh, std::span<const std::uint32_t> order,
                              const RaySharing& plan, const VisitFrame* given,
                              std::optional<VisitFrame>& storage) {
  if (!given) return storage.emplace(mesh, order, plan);
  if (given->size() != mesh.vertex_count())
    throw InvalidInput("visit frame: " + std::to_string(given->size()) + " vertices for a mesh of " +
                       std::to_string(mesh.vertex_count()));
  return *given;
}

}  // namespace corrode
