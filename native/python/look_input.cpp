#include "look_input.h"

#include <algorithm>
#include <iterator>
#include <string>

#include "core/util/errors.h"

namespace corrode::python {

namespace {

struct Field {
  const char* name;
  double LookSettings::*member;
};
constexpr Field kFields[] = {
    {"relief", &LookSettings::relief},
    {"feature_scale", &LookSettings::feature_scale},
    {"tone", &LookSettings::tone},
    {"growth_exponent", &LookSettings::growth_exponent},
    {"metres_per_unit", &LookSettings::metres_per_unit},
};

}  // namespace

LookSettings look_from(const py::dict& d) {
  LookSettings s;
  for (const auto& item : d) {
    const std::string key = item.first.cast<std::string>();
    if (key == "steel") {
      s.steel = steel_condition(item.second.cast<std::string>());
      continue;
    }
    const auto field = std::find_if(std::begin(kFields), std::end(kFields), [&](const Field& f) { return key == f.name; });
    if (field == std::end(kFields)) throw InvalidInput("unknown look setting '" + key + "'");
    s.*(field->member) = item.second.cast<double>();
  }
  check_look_settings(s);
  return s;
}

py::dict look_dict(const LookSettings& s) {
  py::dict d;
  d["steel"] = std::string(steel_condition_name(s.steel));
  for (const Field& f : kFields) d[f.name] = s.*(f.member);
  return d;
}

}  // namespace corrode::python
