#include "core/seawater/lsystem/derivation.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

#include "core/util/errors.h"

namespace corrode::lsystem {
namespace {

void check_answer(const Query& q, std::size_t at) {
  if (q.n < -1 || (q.n > 0 && q.candidates.size() < static_cast<std::size_t>(q.n))) {
    throw InvalidInput("L-system: query at module " + std::to_string(at) + " has n = " +
                       std::to_string(q.n) + " with " + std::to_string(q.candidates.size()) +
                       " candidates");
  }
}

std::uint64_t claim_key(VertexId v, int layer) {
  return (static_cast<std::uint64_t>(v) << 8) | static_cast<std::uint64_t>(layer);
}

// Where an apex of the output string stands and who produced it, for conflict resolution.
struct PlacedApex {
  std::size_t position;  // index of the A in the output; its Q is at position - 1
  std::size_t parent;    // index of the producing module in the input
  Role role;
};

}  // namespace

void answer_queries(ModuleString& string, const QueryFunction& query) {
  for (std::size_t i = 0; i + 1 < string.size(); ++i) {
    auto* q = std::get_if<Query>(&string[i]);
    const auto* a = std::get_if<Apex>(&string[i + 1]);
    if (q == nullptr || a == nullptr) continue;
    Query answer = query(*q, *a);
    check_answer(answer, i);
    *q = std::move(answer);
  }
}

namespace {

// The parallel rewrite of `input`. With `consumed` (the same string, given up by the caller), each
// input module is dropped once no later module reads it (an A reads the Q on its left), so the
// old string shrinks block by block while the new one grows and the two are never both whole.
Derivation rewrite_string(const ModuleString& input, ModuleString* consumed, const Parameters& parameters,
                          const TakenFunction& taken) {
  parameters.validate();
  Derivation result;
  StepReport& report = result.report;
  ModuleString& out = result.string;
  std::vector<PlacedApex> apices;
  const std::size_t count = input.size();
  std::size_t released = 0;  // input modules dropped from the front so far
  const auto at = [&](std::size_t i) -> const Module& { return input[i - released]; };

  Successor successor;
  for (std::size_t i = 0; i < count; ++i) {
    // Rewrite module i from the input string alone (parallel rewriting).
    const Module& module = at(i);
    const Query* q = i > 0 && std::holds_alternative<Apex>(module) ? std::get_if<Query>(&at(i - 1)) : nullptr;
    if (q != nullptr) check_answer(*q, i - 1);
    const Production* production = first_match({module, q, parameters});
    successor.clear();
    if (production == nullptr) {
      successor.kept(module);  // no production matches: the module stays (R nodes mostly)
    } else {
      production->build({module, q, parameters}, successor);
      ++report.fired[static_cast<std::size_t>(production->number)];
    }
    for (const Emitted& e : successor.modules()) {
      if (e.role == Role::NewRust) report.new_rust.push_back(std::get<Rust>(e.module));
      if ((e.role == Role::ApexHere || e.role == Role::ApexChild) && std::holds_alternative<Apex>(e.module))
        apices.push_back({out.size(), i, e.role});
      out.push_back(e.module);
    }
    if (consumed != nullptr)
      for (; released < i; ++released) consumed->pop_front();
  }

  // Conflicts: in-place apices claim first, then children, each pass in string order. An apex's
  // Q is the module just before it and goes with it.
  std::vector<bool> dropped;
  std::unordered_set<std::uint64_t> claimed;
  const auto resolve = [&](Role role) {
    for (const PlacedApex& placed : apices) {
      if (placed.role != role) continue;
      const auto& a = std::get<Apex>(out[placed.position]);
      const int layer = rust_layer(rust_type(a.t, parameters.P));
      const bool rusted = role == Role::ApexChild && taken && taken(a.p, layer);
      if (rusted || !claimed.insert(claim_key(a.p, layer)).second) {
        if (dropped.empty()) dropped.assign(out.size(), false);
        dropped[placed.position] = true;
        dropped[placed.position - 1] = true;
        report.conflicts.push_back({a.p, layer, placed.parent, rusted});
      }
    }
  };
  resolve(Role::ApexHere);
  resolve(Role::ApexChild);

  if (!dropped.empty()) {
    std::size_t kept = 0;
    for (std::size_t k = 0; k < out.size(); ++k) {
      if (dropped[k]) continue;
      if (kept != k) out[kept] = std::move(out[k]);
      ++kept;
    }
    out.erase(out.begin() + static_cast<std::ptrdiff_t>(kept), out.end());
  }
  return result;
}

}  // namespace

Derivation derive(const ModuleString& string, const Parameters& parameters,
                  const TakenFunction& taken) {
  return rewrite_string(string, nullptr, parameters, taken);
}

Derivation step(ModuleString string, const Parameters& parameters, const QueryFunction& query,
                const TakenFunction& taken) {
  answer_queries(string, query);
  return rewrite_string(string, &string, parameters, taken);
}

}  // namespace corrode::lsystem
