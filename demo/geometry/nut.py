"""An M20 hex nut, ISO 4032: across flats s = 30 mm, across corners e = 33.8 mm (ISO min
32.95), height m = 18 mm, both ends chamfered at 30 degrees down to 28 mm bearing circles
(ISO dw min 27.7 mm), the bore countersunk at 120 degrees to 21.5 mm (ISO da 20-21.6 mm) and
threaded M20 x 2.5 (ISO 68-1 internal profile) with 0.1 mm radial clearance on the bolt's.
The origin is the centre of the bottom face; the axis is z."""

import math

import numpy as np

from . import surface_ops as ops
from .charted_mesh import ChartedMesh, to_object
from .hex_body import add_hex_sides, rounded_hexagon
from .thread import band_chart, helical_band, internal_profile
from .uv_charts import PlanarChart

MM = 0.001
NOMINAL_DIAMETER = 20.0 * MM
PITCH = 2.5 * MM
ACROSS_FLATS = 30.0 * MM
ACROSS_CORNERS = 33.8 * MM
NUT_HEIGHT = 18.0 * MM
BEARING_DIAMETER = 28.0 * MM
COUNTERSINK_DIAMETER = 21.5 * MM
COUNTERSINK_SLOPE = math.tan(math.radians(60.0))  # 120 degrees included
THREAD_CLEARANCE = 0.1 * MM


def build_nut(name="Nut", thread_phase=0.0, columns=96, flank_segments=3, hex_turn=math.radians(17.0),
              location=(0.0, 0.0, 0.0), collection=None):
    """The nut as one closed mesh. `thread_phase` shifts the thread along the axis: give the
    bolt's origin height less the nut's so the two threads mesh; `hex_turn` turns the hexagon
    (not the thread) about the axis."""
    profile = internal_profile(NOMINAL_DIAMETER, PITCH, THREAD_CLEARANCE, flank_segments)
    r_countersink = 0.5 * COUNTERSINK_DIAMETER

    def shape_radius(z, r):
        depth = np.minimum(z, NUT_HEIGHT - z)
        return np.maximum(r, r_countersink - depth * COUNTERSINK_SLOPE)

    charted = ChartedMesh()
    helical_band(charted, profile, 0.0, NUT_HEIGHT, columns,
                 charted.add_chart(band_chart(profile, thread_phase)), shape_radius, thread_phase)
    ops.cut_band(charted.bm, 0.0, NUT_HEIGHT)
    bottom_loop = ops.cut_loop(charted.bm, 0.0)
    top_loop = ops.cut_loop(charted.bm, NUT_HEIGHT)

    outline = rounded_hexagon(ACROSS_FLATS, ACROSS_CORNERS, turn=hex_turn)
    bottom_ring, top_ring = add_hex_sides(charted, outline, 0.0, NUT_HEIGHT, 0.5 * BEARING_DIAMETER,
                                          0.5 * BEARING_DIAMETER, turn=hex_turn)
    ops.zip_loops(charted, bottom_loop, bottom_ring,
                  charted.add_chart(PlanarChart((0, 0, 0), (1, 0, 0), (0, -1, 0))))
    ops.zip_loops(charted, top_loop, top_ring,
                  charted.add_chart(PlanarChart((0, 0, 0), (1, 0, 0), (0, 1, 0))))
    return to_object(charted, name, location=location, collection=collection)
