#include "core/appearance/rust_look.h"

namespace corrode {

namespace {

// Generated from shaders/rust_look.json (cmake/EmbedText.cmake), NUL-terminated.
constexpr char kDefinition[] = {
#include "rust_look_definition.inc"
};

}  // namespace

std::string_view rust_look_definition() { return {kDefinition, sizeof kDefinition - 1}; }

const LookGraph& rust_look_graph() {
  static const LookGraph graph(rust_look_definition());
  return graph;
}

}  // namespace corrode
