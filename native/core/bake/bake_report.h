// The JSON report of a bake (<name>_bake.json): resolution, margin, height range, the files with
// their channels (names relative to the bake's folder), the layers used and the settings as
// resolved, and the time of each stage.
#pragma once

#include <string>

#include "core/bake/pbr_bake.h"

namespace corrode {

std::string bake_report_json(const PbrBakeRequest& request, const PbrBakeResult& result);

}  // namespace corrode
