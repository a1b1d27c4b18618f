"""A steel pipe, DN 50 (EN 10255 / ISO 65 medium: 60.3 mm outside diameter, 3.9 mm wall),
1 m long, as a closed tube: outside, bore and two cut ends; and the same pipe passing
horizontally through a concrete wall (see wall.py) at half its height, the wall's faces met by
rings of the pipe's mesh. Units are metres; the pipe's origin is its middle, its axis local z."""

import math

import numpy as np

from . import surface_ops as ops
from .charted_mesh import ChartedMesh, to_object
from .uv_charts import PlanarChart, RevolutionChart
from .wall import build_wall

MM = 0.001
OUTER_DIAMETER = 60.3 * MM
WALL_THICKNESS = 3.9 * MM
TAU = 2.0 * math.pi


def build_pipe(name="Pipe", outer_diameter=OUTER_DIAMETER, wall_thickness=WALL_THICKNESS, length=1.0,
               segments=96, ring_step=10.0 * MM, ring_positions=(), location=(0.0, 0.0, 0.0),
               rotation=(0.0, 0.0, 0.0), collection=None):
    """The pipe as one closed mesh: `segments` around, rings every `ring_step` along and at each
    of `ring_positions` (local z). Outside and bore are cut lengthwise into pieces about as long
    as they are round, so their UV charts pack square."""
    r_out = 0.5 * outer_diameter
    r_in = r_out - wall_thickness
    half = 0.5 * length
    zs = np.linspace(-half, half, max(1, round(length / ring_step)) + 1)
    extra = [z for z in ring_positions if -half < z < half and np.min(np.abs(zs - z)) > 1e-6]
    zs = np.sort(np.concatenate([zs, extra]))
    angles = TAU * np.arange(segments) / segments

    charted = ChartedMesh()
    outside = [ops.ring(charted, r_out, angles, z) for z in zs]
    bore = [ops.ring(charted, r_in, angles, z) for z in zs]
    for rings, radius in ((outside, r_out), (bore, r_in)):
        pieces = max(1, round(length / (TAU * radius)))
        cuts = np.round(np.linspace(0, len(zs) - 1, pieces + 1)).astype(int)
        for start, end in zip(cuts, cuts[1:]):
            chart = charted.add_chart(RevolutionChart((0, 0, 0), (0, 0, 1), (1, 0, 0), radius=radius))
            ops.quad_strips(charted, rings[start:end + 1], chart)
    for index, v_axis in ((0, (0, -1, 0)), (-1, (0, 1, 0))):
        end_chart = charted.add_chart(PlanarChart((0, 0, 0), (1, 0, 0), v_axis))
        ops.quad_strip(charted, outside[index], bore[index], end_chart)
    return to_object(charted, name, location=location, rotation=rotation, collection=collection)


def build_pipe_through_wall(location=(0.0, 0.0, 0.0), pipe_length=1.0, wall_size=(1.5, 1.0),
                            wall_thickness=0.2, hole_height=None, hole_clearance=0.25 * MM,
                            segments=96, collection=None):
    """The wall standing on the ground at `location` (its bottom edge's middle), its faces
    normal to y; the pipe along y through a hole `hole_clearance` wider in radius than the
    pipe, at `hole_height` (default half the wall's height), its middle in the wall's.
    Returns {"pipe", "wall"}."""
    x, y, z = location
    if hole_height is None:
        hole_height = 0.5 * wall_size[1]
    hole_diameter = OUTER_DIAMETER + 2.0 * hole_clearance
    wall = build_wall(size=wall_size, thickness=wall_thickness, hole_diameter=hole_diameter,
                      hole_height=hole_height, hole_segments=segments, location=location,
                      collection=collection)
    # Local z turns to -y: rings where the pipe enters and leaves the wall.
    pipe = build_pipe(length=pipe_length, segments=segments,
                      ring_positions=(-0.5 * wall_thickness, 0.5 * wall_thickness),
                      location=(x, y, z + hole_height), rotation=(0.5 * math.pi, 0.0, 0.0),
                      collection=collection)
    return {"pipe": pipe, "wall": wall}
