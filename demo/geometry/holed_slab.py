"""A rectangular slab with a round hole straight through it, as quads on a regular grid with
the cells around the hole replaced by a strip of triangles from the grid to the hole's rim.
Local frame: x across the width, y across the height, the slab from z = -thickness to 0, the
hole's axis on z."""

import math

import numpy as np

from . import surface_ops as ops
from .uv_charts import PlanarChart, RevolutionChart

TAU = 2.0 * math.pi


def add_holed_slab(charted, width, height, thickness, hole_radius, cell, hole_segments=96,
                   depth_step=None, hole_centre=(0.0, 0.0)):
    """Add the slab's closed surface, centred on the origin, to `charted`. `cell` is the grid's
    spacing on the faces, `depth_step` the rows' spacing through the thickness (default
    `cell`), `hole_centre` the hole's axis (x, y)."""
    xs = _grid_lines(width, cell)
    ys = _grid_lines(height, cell)
    hx, hy = hole_centre
    keep_out = hole_radius + 0.75 * cell
    block = (_below(xs, hx - keep_out), _above(xs, hx + keep_out),
             _below(ys, hy - keep_out), _above(ys, hy + keep_out))
    if block[0] == 0 or block[1] == len(xs) - 1 or block[2] == 0 or block[3] == len(ys) - 1:
        raise ValueError("the hole must leave at least one cell of slab around it")
    depth_rows = max(1, round(thickness / (depth_step or cell)))
    depths = np.linspace(0.0, -thickness, depth_rows + 1)
    hole_angles = TAU * np.arange(hole_segments) / hole_segments

    faces = []
    for z, v_axis in ((0.0, (0, 1, 0)), (-thickness, (0, -1, 0))):
        chart = charted.add_chart(PlanarChart((0, 0, z), (1, 0, 0), v_axis))
        faces.append(_add_face(charted, xs, ys, block, z, hole_radius, hole_angles, hole_centre, chart))
    (top_border, top_hole), (bottom_border, bottom_hole) = faces

    _add_sides(charted, xs, ys, top_border, bottom_border, depths)
    bore_chart = charted.add_chart(RevolutionChart((hx, hy, 0), (0, 0, 1), (1, 0, 0), radius=hole_radius))
    bore = ([top_hole] + [ops.ring(charted, hole_radius, hole_angles, z, hole_centre) for z in depths[1:-1]]
            + [bottom_hole])
    ops.quad_strips(charted, bore, bore_chart)


def _grid_lines(extent, cell):
    return np.linspace(-0.5 * extent, 0.5 * extent, max(2, round(extent / cell)) + 1)


def _below(lines, value):
    return int(np.searchsorted(lines, value, side="right") - 1)


def _above(lines, value):
    return int(np.searchsorted(lines, value, side="left"))


def _add_face(charted, xs, ys, block, z, hole_radius, hole_angles, hole_centre, chart):
    """One face of the slab; returns its outer border (in the order of _border_points) and the
    hole's rim ring."""
    i0, i1, j0, j1 = block
    nx, ny = len(xs) - 1, len(ys) - 1
    verts = {}
    for j in range(ny + 1):
        for i in range(nx + 1):
            if not (i0 < i < i1 and j0 < j < j1):  # grid points inside the block go unused
                verts[i, j] = charted.vert((xs[i], ys[j], z))
    for j in range(ny):
        for i in range(nx):
            if not (i0 <= i < i1 and j0 <= j < j1):
                charted.face((verts[i, j], verts[i + 1, j], verts[i + 1, j + 1], verts[i, j + 1]), chart)
    block_border = ([(i, j0) for i in range(i0, i1)] + [(i1, j) for j in range(j0, j1)]
                    + [(i, j1) for i in range(i1, i0, -1)] + [(i0, j) for j in range(j1, j0, -1)])
    rim = ops.ring(charted, hole_radius, hole_angles, z, hole_centre)
    ops.zip_loops(charted, rim, [verts[p] for p in block_border], chart, hole_centre)
    return [verts[p] for p in _border_points(nx, ny)], rim


def _border_points(nx, ny):
    """Grid indices around the slab's outline, counter-clockwise from the corner (0, 0)."""
    return ([(i, 0) for i in range(nx)] + [(nx, j) for j in range(ny)]
            + [(i, ny) for i in range(nx, 0, -1)] + [(0, j) for j in range(ny, 0, -1)])


def _add_sides(charted, xs, ys, top_border, bottom_border, depths):
    """The four side faces, `depths` rows deep, each its own flat chart."""
    nx, ny = len(xs) - 1, len(ys) - 1
    w, h = xs[-1], ys[-1]
    sides = [  # (first border segment, segment count, chart)
        (0, nx, PlanarChart((0, -h, 0), (1, 0, 0), (0, 0, 1))),
        (nx, ny, PlanarChart((w, 0, 0), (0, 1, 0), (0, 0, 1))),
        (nx + ny, nx, PlanarChart((0, h, 0), (-1, 0, 0), (0, 0, 1))),
        (2 * nx + ny, ny, PlanarChart((-w, 0, 0), (0, -1, 0), (0, 0, 1))),
    ]
    rings = [top_border]
    for z in depths[1:-1]:
        rings.append([charted.vert((v.co.x, v.co.y, z)) for v in top_border])
    rings.append(bottom_border)
    count = len(top_border)
    for first, segments, mapping in sides:
        chart = charted.add_chart(mapping)
        for k in range(first, first + segments):
            for upper, lower in zip(rings, rings[1:]):
                charted.face((upper[k], upper[(k + 1) % count], lower[(k + 1) % count], lower[k]), chart)
