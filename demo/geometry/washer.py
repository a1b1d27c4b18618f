"""A plain washer for M20, ISO 7089: inner diameter 21 mm, outer 37 mm, 3 mm thick, its outer
edges broken by 0.25 mm chamfers and its bore's by 0.5 mm ones, which clear the fillet under a
bolt's head. The origin is the centre of the bottom face; the axis is z."""

import math

import numpy as np

from . import surface_ops as ops
from .charted_mesh import ChartedMesh, to_object
from .uv_charts import PlanarChart, RevolutionChart

MM = 0.001
INNER_DIAMETER = 21.0 * MM
OUTER_DIAMETER = 37.0 * MM
WASHER_THICKNESS = 3.0 * MM
EDGE_CHAMFER = 0.25 * MM
BORE_CHAMFER = 0.5 * MM
TAU = 2.0 * math.pi


def build_washer(name="Washer", segments=192, face_rings=4, wall_rows=3, location=(0.0, 0.0, 0.0),
                 collection=None):
    """The washer as one closed mesh, a meridian profile turned about z at `segments` angles;
    `face_rings` quads across each flat face, `wall_rows` up each cylinder."""
    ri, ro, h = 0.5 * INNER_DIAMETER, 0.5 * OUTER_DIAMETER, WASHER_THICKNESS
    c, cb = EDGE_CHAMFER, BORE_CHAMFER
    across = np.linspace(ri + cb, ro - c, face_rings + 1)
    up = np.linspace(c, h - c, wall_rows + 1)
    bore_up = np.linspace(cb, h - cb, wall_rows + 1)
    # One closed loop in the (r, z) half-plane: bottom face out, outer wall up, top face in,
    # bore down; the chamfers belong to the walls.
    pieces = [
        ("bottom", [(r, 0.0) for r in across]),
        ("outer", [(ro, z) for z in up]),
        ("top", [(r, h) for r in across[::-1]]),
        ("inner", [(ri, z) for z in bore_up[::-1]]),
    ]
    profile, piece_of_segment = [], []
    for piece, points in pieces:
        profile.extend(points)
        piece_of_segment.extend([piece] * len(points))

    charted = ChartedMesh()
    charts = {
        "bottom": charted.add_chart(PlanarChart((0, 0, 0), (1, 0, 0), (0, -1, 0))),
        "top": charted.add_chart(PlanarChart((0, 0, 0), (1, 0, 0), (0, 1, 0))),
        "outer": _wall_charts(charted, ro, [(ro - c, 0.0), *[(ro, z) for z in up], (ro - c, h)], segments),
        "inner": _wall_charts(charted, ri, [(ri + cb, 0.0), *[(ri, z) for z in bore_up], (ri + cb, h)],
                              segments),
    }
    angles = TAU * np.arange(segments) / segments
    rings = ops.profile_rings(charted, profile, angles)
    n = len(rings)
    for k in range(n):
        # A segment between two pieces is a chamfer: it joins the wall next to it.
        here, after = piece_of_segment[k], piece_of_segment[(k + 1) % n]
        piece = here if here == after else (after if after in ("outer", "inner") else here)
        ops.quad_strip(charted, rings[k], rings[(k + 1) % n], charts[piece])
    return to_object(charted, name, location=location, collection=collection)


def _wall_charts(charted, radius, wall_profile, segments):
    """A cylinder wall with its chamfers, unrolled at `radius`, v by true length up the profile;
    cut round into pieces no longer than the washer's outer radius, so they pack closely
    beside the faces. Returns the chart of each quad round the wall."""
    r = np.array([p[0] for p in wall_profile])
    z = np.array([p[1] for p in wall_profile])
    lengths = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(r), np.diff(z)))])
    pieces = math.ceil(TAU * radius / (0.5 * OUTER_DIAMETER))
    charts = [charted.add_chart(RevolutionChart((0, 0, 0), (0, 0, 1), (1, 0, 0), radius=radius,
                                                v_of_axial=lambda a: np.interp(a, z, lengths)))
              for _ in range(pieces)]
    return [charts[i * pieces // segments] for i in range(segments)]
