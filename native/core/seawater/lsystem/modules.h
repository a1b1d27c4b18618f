// The alphabet of the rusting module's open L-system (seed 000 sect. 5) as value types, its
// constants, and the module string.
//
//   Q(M, n, c)   communication symbol: the query to the seawater module and its answer
//   A(p, l, t)   apex: a cell of rust type t moving over the surface, lifespan l, at vertex p
//   R(p, l, t)   rust node: rust t formed at p (l is kept: p21 grows a blister's height from it)
//   B(p, l, t, d) torpid apex (d < 0, counting up to -1: p15, p16) or bud of an upper-layer type
//                 (d > 0, counting down to 1: p17-p20)
//
// In A and R, t % P is the rust type (RustType, 1..6) and t / P the number of torpid episodes the
// apex has woken from (p16 adds P). A seed apex has t == 0 until p1/p2 give it its oxide.
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <variant>
#include <vector>

#include "core/seawater/lsystem/candidate_list.h"

namespace corrode::lsystem {

// "#define P 10": the increment of t per torpid episode. Must exceed the largest type code (6).
inline constexpr int kP = 10;
// "#define L1 80": the initial lifespan of the axiom's apices.
inline constexpr int kL1 = 80;

constexpr int rust_type(int t, int P = kP) { return t % P; }
constexpr int torpid_episodes(int t, int P = kP) { return t / P; }

// Layers bottom up (seed 000 Fig. 6): oxide {1, 2} -> blister {3} -> deposit {4} -> pit/crack
// {5, 6}. Type 0 (a seed before p1/p2) counts as the first layer. Conflicts are per layer.
constexpr int rust_layer(int type) { return type <= 2 ? 0 : type == 3 ? 1 : type == 4 ? 2 : 3; }
inline constexpr int kLayerCount = 4;

// |T1| (p5) = the steps one current stays in force times (k - 1): a torpid apex sleeps until the
// swing f1 f2 ... fk ... f2 f1 of Table 1 has carried the current in force from one end to the
// other, so it wakes under a different current. `currents` = k >= 1, `steps_per_current` = q =
// 1 / frequency >= 1. Returns T1 <= -1 (with one current, -1: a torpid apex still waits a step,
// since p15-p20 match no bud with d == 0). Throws InvalidInput for k or q below 1.
int torpid_period(int currents, int steps_per_current);

// The constants of the productions. validate() throws InvalidInput unless P > 6, T1 < 0, T2 > 0,
// m >= 0. Defaults are starting points (not yet tuned against renders); why each is what it is:
struct Parameters {
  int P = kP;    // t increment per torpid episode; t % P = type, t / P = episodes ("#define P 10")
  int L1 = kL1;  // lifespan of the axiom's apices ("#define L1 80")
  // Torpid period (p5, p15, p16), < 0: torpid_period(3, 2) = -4, the three currents of Table 1
  // at frequency 1/2 (its middle row).
  int T1 = -4;
  // Bud steps before germination (p10, p12, p17), > 0: 5, short next to L1 so most buds germinate
  // before their lifespan (which p17 also counts down, p14) runs out.
  int T2 = 5;
  // Lifespan of a germinated blister apex (p18): 9, so a blister node's l % 10 equals its l and
  // p21 swells every node of a blister (see derivation.h for the height law); the blister's
  // radius is at most 9 rings (p8 spends one unit of life per ring).
  int T3 = 9;
  // Torpid episodes before death (p4, p5): 2, since m * |T1| = 2 q (k - 1) is one full period of
  // the current swing: an apex that found nothing under every current will not find anything.
  int m = 2;
  // Most nodes a germinated crack apex may still claim (p20), 0: the bud's l - 1 as in the
  // paper. A crack has no ring to stop it: it runs as long as a neighbour's crack tendency
  // qualifies, which on a flat plate (tendencies varying only by the salt noise) is up to l - 1
  // ~ 79 nodes; a cap keeps cracks the short lines of the paper's figures.
  int crack_lifespan = 0;

  void validate() const;
};

// A query symbol. Before the seawater module answers: candidates empty, n = 0, c = the value the
// producing production wrote (0, or a crack's generation for p6/p7). After: candidates sorted by
// tendency, highest first; n = their count, 0 (nothing suitable now) or -1 (no room in the layer);
// c = the upper-layer type to trigger (3..6) or 0; for a seed, its oxide (1 or 2).
struct Query {
  CandidateList candidates;  // M
  int n = 0;
  int c = 0;
  bool operator==(const Query&) const = default;
};

struct Apex {
  VertexId p = 0;
  int l = 0;
  int t = 0;
  bool operator==(const Apex&) const = default;
};

struct Rust {
  VertexId p = 0;
  int l = 0;
  int t = 0;
  bool operator==(const Rust&) const = default;
};

struct Bud {
  VertexId p = 0;
  int l = 0;
  int t = 0;
  int d = 0;
  bool operator==(const Bud&) const = default;
};

using Module = std::variant<Query, Apex, Rust, Bud>;

// The module string in order. Every apex made by a production is preceded by its fresh Q, as in
// the paper's successors; the context-sensitive productions p1-p12 read the Q just left of an A.
// A deque: it grows without copying itself, and a derivation step can give up the old string
// from its front while it builds the new one (derivation.h).
using ModuleString = std::deque<Module>;

// The paper's notation, e.g. "Q([4,7],2,0)", "A(3,79,2)", "B(1,78,6,5)"; a string joins modules
// with spaces. For test messages and logs.
std::string to_string(const Module& module);
std::string to_string(const ModuleString& string);

// The axiom: Q(M,0,0) A(V_i, L1, 0) for each seed vertex, in the given order.
ModuleString axiom(const std::vector<VertexId>& seeds, const Parameters& parameters);

}  // namespace corrode::lsystem
