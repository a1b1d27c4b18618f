"""When the rust formed at a point, "Corrode Rust Time" (shaders/rust_time.json), from the run's
rust_age: the mean age over the rusted corners, (age + (1 - c)) / c (clean corners hold -1, and
c is the share of rusted corners), as the iteration it rusted at (seawater) or End - age
(atmospheric: the age counts the years back from the end). The Corrode Rust Look group turns the
onset into what Time shows.

    /usr/bin/python3 shaders/source/rust_time.py > shaders/rust_time.json
"""

import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from node_graph import FLOAT, Graph, maximum, mix  # noqa: E402


def build():
    g = Graph("Corrode Rust Time", "When the rust formed here (docs/material.md): rust-only mean age "
              "(age + (1 - c)) / c, as the onset itself (seawater) or End - age (atmospheric).", version=2)
    age = g.input("Age", FLOAT, -1.0, description="rust_age, interpolated")
    coverage = g.input("Coverage", FLOAT, 0.0, 0.0, 1.0, description="share of rusted corners (rust_color's alpha)")
    end = g.input("End", FLOAT, 1.0, description="the run's end (iterations or years)")
    counts_back = g.input("Age Counts Back", FLOAT, 0.0, 0.0, 1.0, description="1: age is the time since")
    rust_age = (age + (1.0 - coverage)) / maximum(coverage, 1.0e-4)
    g.output("Onset", FLOAT, mix(rust_age, end - rust_age, counts_back), description="when the rust formed")
    return g


def definition():
    return build().definition()


if __name__ == "__main__":
    json.dump(definition(), sys.stdout, indent=1)
    sys.stdout.write("\n")
