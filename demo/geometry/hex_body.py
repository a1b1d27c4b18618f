"""The six-sided body of a hex bolt head or a hex nut: a prism on a hexagon whose corners are
rounded as forged (across corners e below the sharp s / cos 30), with its top edge, and for a
nut its bottom edge too, turned off by a 30-degree chamfer cone down to a bearing circle."""

import math

import numpy as np

from .uv_charts import ConeChart, RevolutionChart, periodic_table

TAU = 2.0 * math.pi
CHAMFER_SLOPE = math.tan(math.radians(30.0))  # the chamfer cone rises 30 degrees off the faces
CONE_HALF_ANGLE = math.radians(60.0)  # its generators against the axis
SIXTH = TAU / 6.0


def rounded_hexagon(across_flats, across_corners, flat_segments=10, corner_segments=4, turn=0.0):
    """Outline points (n, 2), counter-clockwise, corners at angles turn + k * 60 degrees;
    `flat_segments` even puts a point at the middle of every flat."""
    cos30 = math.cos(math.radians(30.0))
    half = 0.5 * across_flats
    # Half across corners = (half - rho) / cos30 + rho for corner radius rho.
    rho = (half / cos30 - 0.5 * across_corners) / (1.0 / cos30 - 1.0)
    centre_distance = (half - rho) / cos30
    points = []
    for k in range(6):
        corner = turn + k * SIXTH
        centre = centre_distance * np.array([math.cos(corner), math.sin(corner)])
        arc = [centre + rho * np.array([math.cos(a), math.sin(a)])
               for a in corner - SIXTH / 2 + SIXTH * np.arange(corner_segments + 1) / corner_segments]
        following = turn + (k + 1) * SIXTH
        next_centre = centre_distance * np.array([math.cos(following), math.sin(following)])
        next_start = next_centre + rho * np.array([math.cos(following - SIXTH / 2),
                                                   math.sin(following - SIXTH / 2)])
        flat = [arc[-1] + (next_start - arc[-1]) * m / flat_segments for m in range(1, flat_segments)]
        points.extend(arc + flat)
    return np.array(points)


def add_hex_sides(charted, outline, z_bottom, z_top, top_face_radius, bottom_face_radius=None,
                  turn=0.0):
    """Side faces and chamfer cones; returns the (bottom, top) rings of border vertices, one per
    outline point: the outline itself at an unchamfered bottom, else the bearing circles."""
    radii = np.hypot(outline[:, 0], outline[:, 1])
    angles = np.arctan2(outline[:, 1], outline[:, 0])
    side_mapping = _side_chart(outline, turn)
    # Three pieces of two flats each, cut at flats' middles: they pack closer than one long band.
    sides = [charted.add_chart(side_mapping) for _ in range(3)]
    corners = [(math.cos(turn + k * SIXTH), math.sin(turn + k * SIXTH), 0.0) for k in range(6)]
    top_apex = (0, 0, z_top + top_face_radius * CHAMFER_SLOPE)
    top_cones = [charted.add_chart(ConeChart(top_apex, (0, 0, -1), corner, CONE_HALF_ANGLE))
                 for corner in corners]
    bottom_cones = None
    if bottom_face_radius is not None:
        bottom_apex = (0, 0, z_bottom - bottom_face_radius * CHAMFER_SLOPE)
        bottom_cones = [charted.add_chart(ConeChart(bottom_apex, (0, 0, 1), corner, CONE_HALF_ANGLE))
                        for corner in corners]

    columns = []
    for (x, y), r, a in zip(outline, radii, angles):
        c, s = math.cos(a), math.sin(a)
        column = []
        if bottom_face_radius is not None:
            column.append(charted.vert((bottom_face_radius * c, bottom_face_radius * s, z_bottom)))
            column.append(charted.vert((x, y, z_bottom + (r - bottom_face_radius) * CHAMFER_SLOPE)))
        else:
            column.append(charted.vert((x, y, z_bottom)))
        column.append(charted.vert((x, y, z_top - (r - top_face_radius) * CHAMFER_SLOPE)))
        column.append(charted.vert((top_face_radius * c, top_face_radius * s, z_top)))
        columns.append(column)

    n = len(columns)
    for i in range(n):
        left, right = columns[i], columns[(i + 1) % n]
        corner = _nearest_corner(math.atan2(left[-1].co.y + right[-1].co.y,
                                            left[-1].co.x + right[-1].co.x), turn)
        charts = [sides[(corner + 5) % 6 // 2], top_cones[corner]]
        if bottom_cones is not None:
            charts.insert(0, bottom_cones[corner])
        for level, chart in enumerate(charts):
            charted.face((left[level], right[level], right[level + 1], left[level + 1]), chart)
    return [column[0] for column in columns], [column[-1] for column in columns]


def _nearest_corner(angle, turn):
    return int(round((angle - turn) / SIXTH)) % 6


def _side_chart(outline, turn):
    """The sides unrolled around the outline (a prism is developable), from a flat's middle."""
    seam = turn + SIXTH / 2
    ref = (math.cos(seam), math.sin(seam), 0.0)
    angles = np.mod(np.arctan2(outline[:, 1], outline[:, 0]) - seam, TAU)
    start = int(np.argmin(np.minimum(angles, TAU - angles)))
    ordered = np.roll(outline, -start, axis=0)
    table_angles = np.mod(np.arctan2(ordered[:, 1], ordered[:, 0]) - seam, TAU)
    table_angles[0] = 0.0
    closed = np.vstack([ordered, ordered[:1]])
    lengths = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(closed, axis=0), axis=1))])
    table_angles = np.concatenate([table_angles, [TAU]])
    return RevolutionChart((0, 0, 0), (0, 0, 1), ref, u_of_angle=periodic_table(table_angles, lengths))
