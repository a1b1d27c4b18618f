"""corrode.sim: Corrode without Blender.

Arrays in, arrays out: positions in world space (metres) as float32/float64 (N, 3), triangles as
int32/int64 (M, 3). Every argument is checked here first and again in the native core; bad input
raises ValueError, a cancelled call raises Cancelled, and nothing partial is ever returned.

    >>> from corrode import sim
    >>> fields = sim.compute_fields(vertices, triangles, currents=[{"direction": (1, 0, 0)}])
    >>> tendency = sim.tendencies(fields)          # seed 000 Table 2 weights
    >>> tendency["pit"].shape == (len(vertices),)
    >>> rust = sim.simulate_atmospheric(vertices, triangles, uvs, years=10, corrosivity="C3")
    >>> rust["maps"]["loss"].shape == (1024, 1024)   # metres lost per texel
    >>> quick = sim.preview_settings("atmospheric", {"years": 10, "resolution": 1024})
    >>> quick["resolution"]                          # a first look at 256 x 256 texels
"""

from . import history_plot
from .atmospheric import corrosion_law, expected_loss, galvanic_series, simulate_atmospheric
from .bake import bake_maps, safe_file_name
from .errors import Cancelled
from .fields import FIELD_NAMES, compute_fields
from .look import LOOK_DEFAULTS, LOOK_PRESETS, STEEL_CONDITIONS, evaluate_look, look_settings, steel_appearance
from .preview_quality import preview_settings
from .seawater import simulate_seawater
from .tendencies import RUST_TYPES, TABLE2_WEIGHTS, tendencies

__all__ = [
    "Cancelled",
    "FIELD_NAMES",
    "LOOK_DEFAULTS",
    "LOOK_PRESETS",
    "RUST_TYPES",
    "STEEL_CONDITIONS",
    "TABLE2_WEIGHTS",
    "bake_maps",
    "evaluate_look",
    "history_plot",
    "look_settings",
    "safe_file_name",
    "compute_fields",
    "corrosion_law",
    "expected_loss",
    "galvanic_series",
    "preview_settings",
    "simulate_atmospheric",
    "simulate_seawater",
    "steel_appearance",
    "tendencies",
]
