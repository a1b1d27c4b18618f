"""A thin steel sheet, 400 x 300 mm and 0.5 mm thick (cold-rolled sheet, EN 10130 gauge),
standing on its long edge, upright or leaning back. A closed thin box: front and back faces on
a square grid and a 0.5 mm rim. The UV map holds the front and the back as two separate
islands at true scale, the rim unfolded around the front. Units are metres; the origin is the
middle of the bottom edge."""

import numpy as np

from .charted_mesh import ChartedMesh, to_object

MM = 0.001


def build_sheet(name="Sheet", size=(0.400, 0.300), thickness=0.5 * MM, cell=5.0 * MM, lean=0.0,
                heading=0.0, location=(0.0, 0.0, 0.0), collection=None):
    """The sheet as one closed mesh, its faces normal to y; `lean` (radians) tips its top
    towards +y about the bottom edge, turning the front (the -y face) up to the sky; `heading`
    (radians) then turns it about z. `cell` is the grid spacing on the faces."""
    width, height = size
    nx = max(1, round(width / cell))
    nz = max(1, round(height / cell))
    xs = np.linspace(-0.5 * width, 0.5 * width, nx + 1)
    zs = np.linspace(0.0, height, nz + 1)
    half = 0.5 * thickness

    charted = ChartedMesh()
    front = [[charted.vert((x, -half, z)) for x in xs] for z in zs]
    back = [[charted.vert((x, half, z)) for x in xs] for z in zs]
    front_chart, back_chart = charted.add_chart(), charted.add_chart()
    for j in range(nz):
        for i in range(nx):
            corners = ((i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1))
            uvs = [(xs[a], zs[b]) for a, b in corners]
            charted.face([front[b][a] for a, b in corners], front_chart, uvs)
            charted.face([back[b][a] for a, b in corners], back_chart, uvs)

    # The rim, one quad per border segment, unfolded outwards from the front's border.
    border = ([(i, 0) for i in range(nx)] + [(nx, j) for j in range(nz)]
              + [(i, nz) for i in range(nx, 0, -1)] + [(0, j) for j in range(nz, 0, -1)])
    for k, (a, b) in enumerate(border):
        c, d = border[(k + 1) % len(border)]
        if b == d:  # along the bottom or top edge
            out = (0.0, -1.0) if b == 0 else (0.0, 1.0)
        else:
            out = (-1.0, 0.0) if a == 0 else (1.0, 0.0)
        uv_a, uv_c = (xs[a], zs[b]), (xs[c], zs[d])
        shifted = [(u + thickness * out[0], v + thickness * out[1]) for u, v in (uv_c, uv_a)]
        charted.face((front[b][a], front[d][c], back[d][c], back[b][a]), front_chart,
                     [uv_a, uv_c, *shifted])
    return to_object(charted, name, location=location, rotation=(-lean, 0.0, heading),
                     collection=collection)
