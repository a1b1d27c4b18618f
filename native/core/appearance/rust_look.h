// The look of rust on steel, "Corrode Rust Look" (shaders/rust_look.json, written by
// shaders/source/rust_look.py and embedded here at build time): the node group the Corrode Rust
// material draws, evaluated by the baker and for the vertex colours (look_graph.h, docs/look.md).
#pragma once

#include <string_view>

#include "core/appearance/look_graph.h"

namespace corrode {

// The definition's JSON text, as the add-on's shaders/rust_look.json holds it.
std::string_view rust_look_definition();

// The parsed graph, made once (thread-safe).
const LookGraph& rust_look_graph();

}  // namespace corrode
