"""Names of what the runs write (part of the data contract: saved .blend files hold them).

A fields run (corrode.compute_fields) writes POINT FLOAT attributes

    rust_field_curvature_max, rust_field_curvature_gaussian, rust_field_curvature_mean,
    rust_field_accessibility, rust_field_orientation, rust_field_current_1 .. _k, rust_field_salt,
    rust_tendency_magnetite, _hematite, _blister, _deposit, _pit, _crack

with currents numbered from 1 in the order of Object.corrode.currents. A seawater run
(corrode.simulate, Seawater model) writes SEAWATER_ATTRIBUTES, the shape key BLISTER_SHAPE_KEY and
the image "Corrode History <object>"; an atmospheric run writes ATMOSPHERIC_ATTRIBUTES, the packed
images "Corrode Maps <object> loss|oxides|surface" (MAP_IMAGES) and the report
Object.corrode[REPORT_KEY], and reads the painted vertex groups SCRATCH_GROUP, GREASE_GROUP and WET_GROUP.
"""

import re

FIELD_PREFIX = "rust_field_"
TENDENCY_PREFIX = "rust_tendency_"
CURRENT_PREFIX = FIELD_PREFIX + "current_"

# Per-vertex scalar fields of corrode.sim.compute_fields, in panel order ("current" is (k, N)).
SCALAR_FIELDS = ("curvature_max", "curvature_gaussian", "curvature_mean", "accessibility",
                 "orientation", "salt")
# corrode.sim.RUST_TYPES, repeated so the UI can list them without importing the native module.
RUST_TYPES = ("magnetite", "hematite", "blister", "deposit", "pit", "crack")

_CURRENT_RE = re.compile(re.escape(CURRENT_PREFIX) + r"([0-9]+)$")


def field_attribute(field):
    return FIELD_PREFIX + field


def current_attribute(number):
    """Attribute of current `number`, counted from 1."""
    return f"{CURRENT_PREFIX}{number}"


def tendency_attribute(rust_type):
    return TENDENCY_PREFIX + rust_type


def current_number(attribute_name):
    """The 1-based current number of a rust_field_current_N name, or None."""
    match = _CURRENT_RE.match(attribute_name)
    return int(match.group(1)) if match else None


def is_run_output(attribute_name):
    return attribute_name.startswith(FIELD_PREFIX) or attribute_name.startswith(TENDENCY_PREFIX)


def run_attributes(fields, tendencies):
    """Attribute name -> (N,) array for the results of one fields run."""
    out = {field_attribute(name): fields[name] for name in SCALAR_FIELDS}
    for i, row in enumerate(fields["current"]):
        out[current_attribute(i + 1)] = row
    for name in RUST_TYPES:
        out[tendency_attribute(name)] = tendencies[name]
    return out


def resolve(short_or_full, current_count=None):
    """Attribute name for a user-typed name: 'salt', 'current_2', 'pit', 'tendency_pit' or a full
    attribute name. Raises ValueError for anything else."""
    name = short_or_full.strip()
    if name.startswith(FIELD_PREFIX) or name.startswith(TENDENCY_PREFIX):
        full = name
    elif name in SCALAR_FIELDS:
        full = field_attribute(name)
    elif name in RUST_TYPES:
        full = tendency_attribute(name)
    elif name.startswith("tendency_") and name[len("tendency_"):] in RUST_TYPES:
        full = TENDENCY_PREFIX + name[len("tendency_"):]
    elif name.startswith("current_"):
        full = FIELD_PREFIX + name
    else:
        full = None
    valid = full is not None and (
        full[len(FIELD_PREFIX):] in SCALAR_FIELDS
        or (full.startswith(TENDENCY_PREFIX) and full[len(TENDENCY_PREFIX):] in RUST_TYPES)
        or current_number(full) is not None)
    if not valid:
        choices = ", ".join(SCALAR_FIELDS + ("current_N",) + RUST_TYPES)
        raise ValueError(f"Unknown field or tendency '{short_or_full}' (choose from {choices})")
    number = current_number(full)
    if number is not None and (number < 1 or (current_count is not None and number > current_count)):
        raise ValueError(f"'{short_or_full}': there are {current_count or 0} currents")
    return full


# --- seawater run (corrode.simulate) ------------------------------------------------------------
# Layers of corrode.sim.simulate_seawater and the attributes they go to (POINT, FLOAT; rust_blister
# holds the blister HEIGHT in metres, rust_age the iteration the vertex rusted at, -1 clean).
SEAWATER_LAYERS = {
    "rust_magnetite": "magnetite",
    "rust_hematite": "hematite",
    "rust_blister": "blister_height",
    "rust_deposit": "deposit",
    "rust_pit": "pit",
    "rust_crack": "crack",
    "rust_age": "age",
    "rust_loss": "loss",
    "rust_thickness": "thickness",
    "rust_front": "front",
}
COLOR_ATTRIBUTE = "rust_color"        # FLOAT_COLOR, POINT, linear: the rust's own colour (docs/look.md)
# The look at each vertex (corrode.sim.look.vertex_look), for exporters and viewport display.
LOOK_ATTRIBUTES = {"rust_roughness": "roughness", "rust_metallic": "metallic"}
SEAWATER_ATTRIBUTES = tuple(SEAWATER_LAYERS) + (COLOR_ATTRIBUTE,) + tuple(LOOK_ATTRIBUTES)
BLISTER_SHAPE_KEY = "Corrode Blisters"
HISTORY_IMAGE_PREFIX = "Corrode History "


def history_image_name(object_name):
    return HISTORY_IMAGE_PREFIX + object_name


# Seed 000 Table 2, repeated (like RUST_TYPES) so the settings can default to it without loading
# the native module; tests check it against corrode.sim.TABLE2_WEIGHTS. Rows in RUST_TYPES order,
# columns in WEIGHT_COLUMNS order.
WEIGHT_COLUMNS = ("curvature_max", "curvature_gaussian", "accessibility", "orientation", "current", "salt")
TABLE2_WEIGHTS = {
    "magnetite": (0.17, 0.17, 0.17, 0.17, 0.17, 0.15),
    "hematite": (0.2, 0.1, 0.3, -0.15, 0.15, 0.1),
    "blister": (0.1, 0.1, 0.25, 0.1, 0.2, 0.25),
    "deposit": (-0.05, 0.05, -0.2, -0.25, -0.3, 0.05),
    "pit": (0.2, 0.0, 0.15, -0.05, -0.3, 0.3),
    "crack": (0.15, 0.3, 0.2, 0.0, 0.25, 0.1),
}


# --- atmospheric run (corrode.simulate, Atmospheric model) -------------------------------------
# Attribute -> key of corrode.sim.simulate_atmospheric's result (POINT, FLOAT; rust_loss in metres,
# rust_age in years, -1 clean).
ATMOSPHERIC_LAYERS = {
    "rust_loss": "loss",
    "rust_hole": "hole",
    "rust_magnetite": "magnetite",
    "rust_hematite": "hematite",
    "rust_goethite": "goethite",
    "rust_lepidocrocite": "lepidocrocite",
    "rust_maghemite": "maghemite",
    "rust_age": "age",
    "rust_thickness": "thickness",
    "rust_front": "front",
}
ATMOSPHERIC_ATTRIBUTES = tuple(ATMOSPHERIC_LAYERS) + (COLOR_ATTRIBUTE,) + tuple(LOOK_ATTRIBUTES)
# Layers only one model makes: stale on an object the other model has just rusted.
SEAWATER_ONLY = tuple(n for n in SEAWATER_ATTRIBUTES if n not in ATMOSPHERIC_ATTRIBUTES)
ATMOSPHERIC_ONLY = tuple(n for n in ATMOSPHERIC_ATTRIBUTES if n not in SEAWATER_ATTRIBUTES)

# The texel maps, four channels to a float RGBA image (None: unused, 0); each image is held by
# Object.corrode.maps_<kind> (blender/map_images.py).
MAP_IMAGES = (
    ("loss", ("loss", "hole", "coverage", "age")),
    ("oxides", ("magnetite", "hematite", "goethite", "lepidocrocite")),
    ("surface", ("maghemite", "front", "through", None)),
)
# A seawater run's maps (corrode.sim.simulate_seawater with uvs): the layers read from the graph's
# own nodes, and the look's state.
SEAWATER_MAP_IMAGES = (
    ("loss", ("loss", "thickness", "coverage", "age")),
    ("oxides", ("magnetite", "hematite", "pit", "crack")),
    ("surface", ("blister", "deposit", "front", None)),
    ("color", ("color_r", "color_g", "color_b", None)),
)
MAP_IMAGE_PREFIX = "Corrode Maps "
REPORT_KEY = "atmospheric_report"  # ID property on Object.corrode: the last run's report

# Painted vertex groups: weight 1 is a scratch (rust starts more often) or grease (less often).
SCRATCH_GROUP = "corrode_scratch"
GREASE_GROUP = "corrode_grease"
WET_GROUP = "corrode_wet"  # weight 1: the steel stays wet there (time of wetness), corrodes faster


def map_image_name(object_name, kind):
    return f"{MAP_IMAGE_PREFIX}{object_name} {kind}"
