"""The baked maps played back in time, "Corrode Rust Reveal" (shaders/rust_reveal.json): the maps
hold the end of the run (base colour, roughness, metallic, height and opacity of the Corrode Rust
Look); where the rust formed after Time, bare steel shows instead.

    /usr/bin/python3 shaders/source/rust_reveal.py > shaders/rust_reveal.json
"""

import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from node_graph import COLOR, FLOAT, Graph, mix  # noqa: E402
from rust_look import RUST_SPECULAR, STEEL_SPECULAR, WEATHERED_ROUGHNESS, WEATHERED_STEEL  # noqa: E402


def build():
    g = Graph("Corrode Rust Reveal", "The baked maps at Time (docs/material.md): the rust of the maps where "
              "it had formed by then, bare steel elsewhere.", version=1)
    time = g.input("Time", FLOAT, 1.0e6, description="the run's time shown; at End or later, the maps as baked")
    end = g.input("End", FLOAT, 1.0)
    onset = g.input("Onset", FLOAT, 0.0, description="when the rust formed here")
    rusted = g.input("Rusted", FLOAT, 0.0, 0.0, 1.0, description="1 where the maps hold rust")
    color = g.input("Base Color", COLOR, WEATHERED_STEEL)
    roughness = g.input("Roughness", FLOAT, WEATHERED_ROUGHNESS, 0.0, 1.0)
    metallic = g.input("Metallic", FLOAT, 1.0, 0.0, 1.0)
    height = g.input("Height", FLOAT, 0.0)
    opacity = g.input("Opacity", FLOAT, 1.0, 0.0, 1.0)
    steel_color = g.input("Steel Color", COLOR, WEATHERED_STEEL)
    steel_roughness = g.input("Steel Roughness", FLOAT, WEATHERED_ROUGHNESS, 0.0, 1.0)
    steel_metallic = g.input("Steel Metallic", FLOAT, 1.0, 0.0, 1.0)
    formed = g.math("MAXIMUM", time > onset, (time < end) * -1.0 + 1.0, label="formed by Time")
    hidden = rusted * (1.0 - formed)
    shown_metallic = mix(metallic, steel_metallic, hidden)
    g.output("Base Color", COLOR, mix(color, steel_color, hidden))
    g.output("Roughness", FLOAT, mix(roughness, steel_roughness, hidden))
    g.output("Metallic", FLOAT, shown_metallic)
    # The look's specular of rust and of steel (rust_look.py); the maps' metallic tells them apart.
    g.output("Specular", FLOAT, g.math("MULTIPLY_ADD", shown_metallic, STEEL_SPECULAR - RUST_SPECULAR, RUST_SPECULAR))
    g.output("Height", FLOAT, height * (1.0 - hidden))
    g.output("Alpha", FLOAT, mix(opacity, 1.0, hidden))
    g.output("Shown", FLOAT, 1.0 - hidden, description="0 where the rust is hidden (flattens the normal map)")
    return g


def definition():
    return build().definition()


if __name__ == "__main__":
    json.dump(definition(), sys.stdout, indent=1)
    sys.stdout.write("\n")
