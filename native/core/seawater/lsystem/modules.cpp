#include "core/seawater/lsystem/modules.h"

#include <string>

#include "core/util/errors.h"

namespace corrode::lsystem {

int torpid_period(int currents, int steps_per_current) {
  if (currents < 1 || steps_per_current < 1) {
    throw InvalidInput("torpid_period: currents and steps per current must be at least 1");
  }
  const int steps = steps_per_current * (currents - 1);
  return steps > 0 ? -steps : -1;
}

void Parameters::validate() const {
  if (P <= 6) throw InvalidInput("L-system: P must exceed the largest rust type code, 6");
  if (T1 >= 0) throw InvalidInput("L-system: T1 must be negative (p5 torpid period)");
  if (T2 <= 0) throw InvalidInput("L-system: T2 must be positive (p17 bud period)");
  if (m < 0) throw InvalidInput("L-system: m must not be negative (p4 torpid episodes)");
  if (crack_lifespan < 0) throw InvalidInput("L-system: crack_lifespan must not be negative (p20)");
}

namespace {

struct Printer {
  std::string operator()(const Query& q) const {
    std::string s = "Q([";
    for (std::size_t i = 0; i < q.candidates.size(); ++i) {
      if (i > 0) s += ',';
      s += std::to_string(q.candidates[i]);
    }
    return s + "]," + std::to_string(q.n) + ',' + std::to_string(q.c) + ')';
  }
  std::string operator()(const Apex& a) const {
    return "A(" + std::to_string(a.p) + ',' + std::to_string(a.l) + ',' + std::to_string(a.t) + ')';
  }
  std::string operator()(const Rust& r) const {
    return "R(" + std::to_string(r.p) + ',' + std::to_string(r.l) + ',' + std::to_string(r.t) + ')';
  }
  std::string operator()(const Bud& b) const {
    return "B(" + std::to_string(b.p) + ',' + std::to_string(b.l) + ',' + std::to_string(b.t) + ',' +
           std::to_string(b.d) + ')';
  }
};

}  // namespace

std::string to_string(const Module& module) { return std::visit(Printer{}, module); }

std::string to_string(const ModuleString& string) {
  std::string s;
  for (const Module& m : string) {
    if (!s.empty()) s += ' ';
    s += to_string(m);
  }
  return s;
}

ModuleString axiom(const std::vector<VertexId>& seeds, const Parameters& parameters) {
  ModuleString s;
  for (VertexId v : seeds) {
    s.emplace_back(Query{});
    s.emplace_back(Apex{v, parameters.L1, 0});
  }
  return s;
}

}  // namespace corrode::lsystem
