// One derivation step of the rusting module (seed 000 sect. 3 Fig. 4, sect. 5): the seawater
// module answers every query, then every module is rewritten in parallel from the state at the
// start of the step (productions.h), and the step reports what the seawater module needs for its
// update (the new rust nodes) and what it resolved.
//
// Who resolves what:
// - The seawater module (the QueryFunction) picks candidates: free neighbours of p in the apex's
//   layer, sorted by tendency, highest first, n = their count, 0 or -1; it gives c (for a crack
//   apex it returns the c it was given, the crack's generation, p6/p7; for p6 it should put two
//   roughly opposite directions first). It is asked in string order, so it may already exclude
//   the vertices it handed to earlier apices of the same step.
// - The derivation then guarantees that each (vertex, layer) receives at most one new apex per
//   step whatever the query did: first the apices that stay at their own vertex (p1, p2, p11's
//   deposit apex, p16, p18, p20), in string order, claim it (a second one on the same (vertex,
//   layer) is dropped); then the children placed on candidates (p6-p12), in string order: a child
//   is dropped, with its Q, when its (vertex, layer) is claimed already this step or when the
//   caller's TakenFunction says the vertex is already rusted in that layer (rusted-ness is the
//   environment's knowledge). Every drop is reported as a conflict.
//
// Blister height (p21): a blister rust node R(p, l0, 3) made with l0 = 10 h + d (0 <= d <= 9) has
// after a further steps l(a) = l0 + 9 min(a, d): each step adds 9 and lowers the last digit by one
// until it is 0, so it rises for d steps and ends at 10 (h + d). With T3 = 9 (p18) and p8 spending
// one unit of life per ring, ring k of a blister gets its node k steps after the centre with
// l0 = 9 - k, so tau steps after the centre's node formed, l = 9 (tau + 1) - 10 k for tau <= 9:
// the centre's l = 9 (age + 1) is proportional to its age + 1, every ring rises by 9 per step at
// the same time, and all stop together at tau = 9 with l = 10 (9 - k): a round blister, highest
// at its centre. Its height is proportional to l ("the pulling distance is proportional to the
// lifespan of the blister").
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <vector>

#include "core/seawater/lsystem/modules.h"
#include "core/seawater/lsystem/productions.h"

namespace corrode::lsystem {

// The seawater module's answer to the query symbol `pending` left of `apex`.
using QueryFunction = std::function<Query(const Query& pending, const Apex& apex)>;
// True when `vertex` is already rusted in `layer` (rust_layer of a type), before this step.
using TakenFunction = std::function<bool(VertexId vertex, int layer)>;

// A new apex the derivation dropped (see above).
struct Conflict {
  VertexId vertex = 0;
  int layer = 0;
  std::size_t parent = 0;  // index, in the step's input string, of the module that produced it
  bool rusted = false;     // dropped because TakenFunction said so (else: claimed this step)
  bool operator==(const Conflict&) const = default;
};

struct StepReport {
  std::array<std::size_t, kProductionCount + 1> fired{};  // fired[k]: times pk fired ([0] unused)
  std::vector<Rust> new_rust;     // rust nodes formed this step, in string order (the feedback)
  std::vector<Conflict> conflicts;
  bool operator==(const StepReport&) const = default;
};

struct Derivation {
  ModuleString string;
  StepReport report;
};

// Replaces every Q that stands left of an A by query(Q, A), in string order. Throws InvalidInput
// when an answer has n < -1 or fewer than n candidates.
void answer_queries(ModuleString& string, const QueryFunction& query);

// The parallel rewrite of an answered string. `taken` may be empty (nothing counts as rusted).
// Throws InvalidInput for invalid parameters or an answered query with fewer than n candidates.
Derivation derive(const ModuleString& string, const Parameters& parameters,
                  const TakenFunction& taken = {});

// answer_queries then derive; the old string's memory goes from its front as the new string is
// built, so a step holds little more than one string.
Derivation step(ModuleString string, const Parameters& parameters, const QueryFunction& query,
                const TakenFunction& taken = {});

}  // namespace corrode::lsystem
