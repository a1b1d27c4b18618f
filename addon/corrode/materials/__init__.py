"""Materials: node groups built from shaders/*.json (node_builder), the per-object Corrode Preview
heat-map material (preview) and the Corrode Rust materials from attributes or baked maps (rust)."""
