// The look's settings between Python dicts and corrode::LookSettings (core/appearance/look_settings.h):
// {"steel": "weathered" | "machined" | "mill_scale", "relief", "feature_scale", "tone",
//  "growth_exponent", "metres_per_unit"}, each key optional.
#pragma once

#include <pybind11/pybind11.h>

#include "core/appearance/look_settings.h"

namespace corrode::python {

namespace py = pybind11;

// Throws InvalidInput for an unknown key or a value out of range.
LookSettings look_from(const py::dict& d);
py::dict look_dict(const LookSettings& s);

}  // namespace corrode::python
