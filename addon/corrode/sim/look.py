"""The look of rust (docs/look.md): its settings, its presets, and the look at given points.

The look has two stages. The runs give every vertex (and the atmospheric model every texel) the
rust's state: its own colour from its phases and age, the thickness of its layer, the distance to
its front. The node graph "Corrode Rust Look" (shaders/rust_look.json) draws the detail over that
state at physical lengths and gives base colour, roughness, metallic, height and alpha; the
Corrode Rust material and the native baker evaluate the same graph.

The settings an artist turns (LOOK_DEFAULTS):
    steel          bare steel: "weathered" (tarnished grey, roughness 0.55), "machined" (bright, 0.3) or
                   "mill_scale" (hot-rolled blue-black oxide, 0.6)
    relief         scales the rust's relief (0 flat .. 4), 1 as measured
    feature_scale  scales every feature length (specks, blotches, plates, pits), 1 as measured
    tone           -1 fresher and orange .. +1 older and darker brown
Presets (LOOK_PRESETS): "Fresh rust", "Weathered steel", "Marine", "Heavy scale".
"""

import numpy as np

from .. import _native
from . import validation as check

# The runs' rust_front stops at +-FRONT_CAP metres: steel that far from rust is plain steel.
FRONT_CAP = float(_native.front_distance_cap)
STEEL_CONDITIONS = ("weathered", "machined", "mill_scale")
LOOK_DEFAULTS = {"steel": "weathered", "relief": 1.0, "feature_scale": 1.0, "tone": 0.0}
_RANGES = {"relief": (0.0, 4.0), "feature_scale": (0.05, 20.0), "tone": (-1.0, 1.0)}

LOOK_PRESETS = {
    "Fresh rust": {"steel": "machined", "relief": 0.6, "feature_scale": 1.0, "tone": -0.6},
    "Weathered steel": dict(LOOK_DEFAULTS),
    "Marine": {"steel": "weathered", "relief": 1.4, "feature_scale": 1.3, "tone": 0.5},
    "Heavy scale": {"steel": "mill_scale", "relief": 2.0, "feature_scale": 1.6, "tone": 0.3},
}


def look_settings(look=None, preset=None):
    """The look's settings: LOOK_DEFAULTS, updated by the preset's (a LOOK_PRESETS name), then by
    `look` (a dict with some of its keys). Raises ValueError for an unknown key, preset or a value
    out of range."""
    out = dict(LOOK_DEFAULTS)
    if preset is not None:
        if preset not in LOOK_PRESETS:
            raise ValueError(f"look preset must be one of {', '.join(LOOK_PRESETS)}, got {preset!r}")
        out.update(LOOK_PRESETS[preset])
    if look is None:
        look = {}
    if not isinstance(look, dict):
        raise ValueError(f"look must be a dict of look settings, got {type(look).__name__}")
    unknown = set(look) - set(LOOK_DEFAULTS)
    if unknown:
        raise ValueError(f"look has unknown keys {sorted(unknown)}; known: {', '.join(LOOK_DEFAULTS)}")
    out.update(look)
    if out["steel"] not in STEEL_CONDITIONS:
        raise ValueError(f"look['steel'] must be one of {', '.join(STEEL_CONDITIONS)}, got {out['steel']!r}")
    for key, (low, high) in _RANGES.items():
        out[key] = check.number(out[key], f"look['{key}']", low=low, high=high)
    return out


def steel_appearance(steel):
    """Bare steel's (base colour (r, g, b) linear, roughness, metallic) for a STEEL_CONDITIONS name."""
    if steel not in STEEL_CONDITIONS:
        raise ValueError(f"steel must be one of {', '.join(STEEL_CONDITIONS)}, got {steel!r}")
    color, roughness, metallic = _native.steel_appearance(steel)
    return tuple(float(c) for c in color), float(roughness), float(metallic)


def evaluate_look(positions, state, *, look=None, time=None, end=1.0, growth_exponent=0.5, through_threshold=0.5,
                  through_noise=0.3):
    """The look at points: positions (N, 3) in metres; state: a dict of the graph's per-point
    inputs by attribute name without "rust_" ("color" (N, 3), "front", "thickness", "loss",
    "hole" (as Through), "pit", "crack", "blister" (m), "deposit", "onset"), each (N,) (or a
    number for all). time: None for the end state. Returns {"base_color" (N, 3), "roughness",
    "metallic", "specular", "height", "alpha", "rust"} as float32.
    """
    p = check.positions(positions, "positions")
    n = p.shape[0]
    settings = look_settings(look)
    names = {"color": "Rust Color", "front": "Front", "thickness": "Thickness", "loss": "Loss", "hole": "Through",
             "through": "Through", "pit": "Pit", "crack": "Crack", "blister": "Blister", "deposit": "Deposit",
             "onset": "Onset"}
    inputs = {"Position": np.ascontiguousarray(p, dtype=np.float32)}
    for key, values in state.items():
        if key not in names:
            raise ValueError(f"state has an unknown layer {key!r}; known: {', '.join(names)}")
        a = np.asarray(values, dtype=np.float32)
        if not np.isfinite(a).all():
            raise ValueError(f"state['{key}'] has non-finite values")
        inputs[names[key]] = a
    color, roughness, metallic = steel_appearance(settings["steel"])
    inputs.update({"Steel Color": np.asarray(color, np.float32), "Steel Roughness": roughness,
                   "Steel Metallic": metallic, "Relief": settings["relief"], "Feature Scale": settings["feature_scale"],
                   "Tone": settings["tone"], "Time": 1e30 if time is None else float(time), "End": float(end),
                   "Growth Exponent": float(growth_exponent), "Through Threshold": float(through_threshold),
                   "Through Noise": float(through_noise)})
    out = _native.evaluate_look(inputs, n)
    return {"base_color": out["Base Color"], "roughness": out["Roughness"], "metallic": out["Metallic"],
            "specular": out["Specular"], "height": out["Height"], "alpha": out["Alpha"], "rust": out["Rust"]}


def vertex_look(vertices, result, *, look=None, hole="hole"):
    """The look at a run's vertices (world space, metres): {"roughness", "metallic"} (N,) float32,
    the rust_roughness and rust_metallic attributes. result: a simulate_seawater or
    simulate_atmospheric result (its "color", "thickness", "front", "loss" and layers)."""
    state = {key: result[key] for key in ("color", "thickness", "front", "loss", "pit", "crack", "deposit")
             if key in result}
    if hole in result:
        state["hole"] = result[hole]
    if "blister_height" in result:
        state["blister"] = result["blister_height"]
    out = evaluate_look(vertices, state, look=look)
    return {"roughness": out["roughness"], "metallic": out["metallic"]}
