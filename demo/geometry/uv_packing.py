"""Packs true-scale UV charts into the unit square at one common scale, so every texel stands
for the same area of metal: charts are turned the right way up (mirrored where their corners
run clockwise), laid landscape, and placed on shelves with a margin between them."""

import numpy as np

MARGIN = 1.0 / 256.0  # between charts and at the border, in UV units: 4 texels at 1024^2


def pack(uv, loop_chart, loop_start, loop_total, margin=MARGIN):
    """uv: (L, 2) true-scale UVs per loop; loop_chart: chart id per loop; polygons given by
    loop_start / loop_total. Returns the packed (L, 2) UVs in [0, 1]^2."""
    uv = np.array(uv, dtype=float)
    charts, chart_of_loop = np.unique(loop_chart, return_inverse=True)
    count = len(charts)

    _mirror_clockwise_charts(uv, chart_of_loop, count, loop_start, loop_total)
    low, high = _bounds(uv, chart_of_loop, count)
    size = high - low
    upright = size[:, 1] > size[:, 0]
    # Turn tall charts a quarter turn (a rotation, so their orientation stays).
    rel = uv - low[chart_of_loop]
    turned = upright[chart_of_loop]
    rel[turned] = np.stack([rel[turned, 1], size[chart_of_loop[turned], 0] - rel[turned, 0]], axis=1)
    size[upright] = size[upright][:, ::-1]

    side = np.sqrt((size[:, 0] * size[:, 1]).sum()) * 1.3
    for _ in range(4):  # the margin is a share of the packed side, which depends on the margin
        gap = margin * side
        offsets, side = _shelf_pack(size, gap)
    gap = margin * side
    scale = 1.0 / (side + gap)
    return (rel + offsets[chart_of_loop] + 0.5 * gap) * scale


def _polygon_areas(uv, loop_start, loop_total):
    index = np.arange(len(uv))
    polygon = np.repeat(np.arange(len(loop_start)), loop_total)
    following = index + 1
    last = loop_start + loop_total - 1
    following[last] = loop_start
    cross = uv[:, 0] * uv[following, 1] - uv[following, 0] * uv[:, 1]
    return 0.5 * np.bincount(polygon, weights=cross, minlength=len(loop_start)), polygon


def _mirror_clockwise_charts(uv, chart_of_loop, count, loop_start, loop_total):
    area, polygon = _polygon_areas(uv, loop_start, loop_total)
    chart_of_polygon = chart_of_loop[loop_start]
    signed = np.bincount(chart_of_polygon, weights=area, minlength=count)
    flip = (signed < 0.0)[chart_of_loop]
    uv[flip, 0] *= -1.0


def _bounds(uv, chart_of_loop, count):
    low = np.full((count, 2), np.inf)
    high = np.full((count, 2), -np.inf)
    np.minimum.at(low, chart_of_loop, uv)
    np.maximum.at(high, chart_of_loop, uv)
    return low, high


def _shelf_pack(size, gap):
    """Offsets of rectangles `size` (n, 2) on shelves, tallest first, for the shelf width that
    gives the smallest enclosing square; returns (offsets, side of that square)."""
    order = np.lexsort((-size[:, 0], -size[:, 1]))
    widest = size[:, 0].max() + gap
    total = (size[:, 0] + gap).sum()
    best = None
    for width in np.linspace(widest, max(widest, total), 256):
        offsets, used = _shelves(size, order, gap, width)
        side = max(used)
        if best is None or side < best[1]:
            best = (offsets, side)
    return best


def _shelves(size, order, gap, width):
    offsets = np.zeros_like(size)
    x = y = shelf_height = used_width = 0.0
    for i in order:
        w, h = size[i]
        if x > 0.0 and x + w > width:
            y += shelf_height + gap
            x = shelf_height = 0.0
        offsets[i] = (x, y)
        used_width = max(used_width, x + w)
        shelf_height = max(shelf_height, h)
        x += w + gap
    return offsets, (used_width, y + shelf_height)
