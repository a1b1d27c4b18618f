// `corrode atmospheric`: a UV-mapped mesh file in; the atmospheric model's texel maps (EXR), its
// per-vertex values (PLY vertex properties) and its report (JSON) out.
#pragma once

#include <ostream>
#include <string>

#include "cli/arguments.h"

namespace corrode::cli {

// The files a run writes: DIR/<name>_rust.exr, DIR/<name>_rust.ply, DIR/<name>_report.json,
// <name> being the input's file name without its extension.
struct AtmosphericOutputs {
  std::string exr, ply, report;
};
AtmosphericOutputs atmospheric_outputs(const AtmosphericCommand& command);

// Runs the command; with --bake, then bakes the maps into the PBR set (docs/baking.md). Progress lines go to `log` (pass nullptr for silence). Throws InvalidInput
// for unusable input (no UVs, bad settings), std::runtime_error when an output cannot be written.
void run_atmospheric(const AtmosphericCommand& command, std::ostream* log);

}  // namespace corrode::cli
