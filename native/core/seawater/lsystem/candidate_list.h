// The candidates M of a query symbol as a compact owning array: one pointer, with the count stored
// in front of the elements. Every module of a string takes the size of its largest alternative,
// the query, and most modules are rust nodes; a std::vector here would make each module 40 bytes
// instead of 24.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <span>
#include <vector>

namespace corrode::lsystem {

// A graph node of the surface: a mesh vertex index.
using VertexId = std::uint32_t;

class CandidateList {
 public:
  CandidateList() = default;
  CandidateList(std::initializer_list<VertexId> ids) : CandidateList(std::span<const VertexId>(ids.begin(), ids.size())) {}
  CandidateList(const std::vector<VertexId>& ids) : CandidateList(std::span<const VertexId>(ids)) {}
  explicit CandidateList(std::span<const VertexId> ids) {
    if (ids.empty()) return;
    data_ = std::make_unique_for_overwrite<VertexId[]>(ids.size() + 1);
    data_[0] = static_cast<VertexId>(ids.size());
    std::copy(ids.begin(), ids.end(), data_.get() + 1);
  }
  CandidateList(const CandidateList& other) : CandidateList(other.span()) {}
  CandidateList(CandidateList&&) noexcept = default;
  CandidateList& operator=(const CandidateList& other) {
    if (this != &other) *this = CandidateList(other);
    return *this;
  }
  CandidateList& operator=(CandidateList&&) noexcept = default;

  std::size_t size() const { return data_ ? data_[0] : 0; }
  bool empty() const { return size() == 0; }
  const VertexId* begin() const { return data_ ? data_.get() + 1 : nullptr; }
  const VertexId* end() const { return begin() + size(); }
  const VertexId& operator[](std::size_t i) const { return data_[i + 1]; }
  const VertexId& front() const { return data_[1]; }
  std::span<const VertexId> span() const { return {begin(), size()}; }

  bool operator==(const CandidateList& other) const { return std::ranges::equal(span(), other.span()); }

 private:
  std::unique_ptr<VertexId[]> data_;  // [count, ids...], null when empty
};

}  // namespace corrode::lsystem
