"""A short-link chain of round steel wire (EN 818-2 / DIN 766 proportions for 10 mm wire): each
link is the wire's circle swept along a stadium of inner length 35 mm and inner width 15 mm, so
the wire's centre line runs 20 mm straights joined by 12.5 mm radius bends (outside 55 x 35 mm).
Each link is turned 90 degrees about the chain's line from the one before and threaded through
it; the pitch is the inner length, where the insides of two bends bear on each other, less a
hair's gap (0.01 mm) so the meshes touch without cutting into each other.

By default the links are turned 45 degrees either way, so the chain lies on the ground z = 0
with every link resting on it: the way a chain settles on a floor. Units are metres."""

import math

import numpy as np
from mathutils import Matrix, Vector

from .charted_mesh import ChartedMesh, to_object

MM = 0.001
WIRE_DIAMETER = 10.0 * MM
INNER_LENGTH = 35.0 * MM
INNER_WIDTH = 15.0 * MM
CONTACT_GAP = 0.01 * MM
TAU = 2.0 * math.pi


def build_chain(name="Chain", links=10, wire_diameter=WIRE_DIAMETER, inner_length=INNER_LENGTH,
                inner_width=INNER_WIDTH, around=32, bend_segments=32, straight_segments=16,
                twist=math.radians(45.0), contact_gap=CONTACT_GAP, joined=True,
                location=(0.0, 0.0, 0.0), collection=None):
    """The chain along +x, its first link centred over `location`, its lowest points on the
    plane through `location`.

    One object (the default) holds every link as its own closed part, so whatever is computed
    on that object sees each link's contacts with, and shadow on, its neighbours; with `joined`
    False each link is an object of its own (named name.00, name.01, ...) and a list is
    returned. `around` vertices round the wire (even, so a vertex sits at each bearing point),
    `bend_segments` along each bend (even, for the same reason), `straight_segments` along each
    straight."""
    r = 0.5 * wire_diameter
    bend_radius = 0.5 * inner_width + r
    straight = inner_length - inner_width
    pitch = inner_length - contact_gap  # closer, since threaded links bear on their insides
    twists = [twist + k * 0.5 * math.pi for k in range(links)]
    height = r + bend_radius * max(abs(math.sin(t)) for t in twists[:2])
    x0, y0, z0 = location
    path = _stadium_path(straight, bend_radius, straight_segments, bend_segments)

    if joined:
        charted = ChartedMesh()
        for k, t in enumerate(twists):
            placement = Matrix.Translation((k * pitch, 0.0, height)) @ Matrix.Rotation(t, 4, "X")
            _add_link(charted, path, r, bend_radius, around, placement)
        return to_object(charted, name, location=location, collection=collection)
    objects = []
    for k, t in enumerate(twists):
        charted = ChartedMesh()
        _add_link(charted, path, r, bend_radius, around, Matrix.Identity(4))
        objects.append(to_object(charted, f"{name}.{k:02d}", location=(x0 + k * pitch, y0, z0 + height),
                                 rotation=(t, 0.0, 0.0), collection=collection))
    return objects


def _stadium_path(straight, bend_radius, straight_segments, bend_segments):
    """The link's centre line in its own plane (long axis x), counter-clockwise from the start
    of the straight at y = -R: four pieces (straight, bend, straight, bend), each a list of
    samples (point, outward normal, length along a straight, angle along a bend), a piece's
    last sample being the next one's first."""
    half = 0.5 * straight
    lower = [((-half + d, -bend_radius), (0.0, -1.0), d, None)
             for d in np.linspace(0.0, straight, straight_segments + 1)]
    right = []
    for alpha in np.linspace(0.0, math.pi, bend_segments + 1):
        a = alpha - 0.5 * math.pi
        right.append(((half + bend_radius * math.cos(a), bend_radius * math.sin(a)),
                      (math.cos(a), math.sin(a)), None, alpha))

    def half_turned(piece):
        return [((-x, -y), (-nx, -ny), length, alpha) for (x, y), (nx, ny), length, alpha in piece]

    return [lower, right, half_turned(lower), half_turned(right)]


def _add_link(charted, path, r, bend_radius, around, placement):
    """One link: a ring of `around` vertices round the wire at every path sample, quads between
    them, each piece of the path its own chart. Round the wire, angle 0 faces away from the
    link's middle: the charts are cut there, away from the bearing points."""
    wire_angles = TAU * np.arange(around + 1) / around
    verts = []
    for piece in path:
        rings = []
        for (px, py), (nx, ny), _, _ in piece[:-1]:
            rings.append([charted.vert(placement @ Vector((px + r * math.cos(a) * nx,
                                                            py + r * math.cos(a) * ny,
                                                            r * math.sin(a))))
                          for a in wire_angles[:-1]])
        verts.append(rings)
    for p in range(len(verts)):  # each piece ends on the next one's first ring
        verts[p].append(verts[(p + 1) % len(verts)][0])

    for piece, rings in zip(path, verts):
        chart = charted.add_chart()
        for q in range(len(piece) - 1):
            for j in range(around):
                corners = ((q, j), (q + 1, j), (q + 1, j + 1), (q, j + 1))
                charted.face([rings[i][k % around] for i, k in corners], chart,
                             uvs=[_uv(piece[i], wire_angles[k], r, bend_radius) for i, k in corners])


def _uv(sample, a, r, bend_radius):
    """True-scale UV of the wire's surface at a path sample, angle `a` round the wire. A straight
    unrolls exactly; a bend keeps every strip's true length along it, u = (alpha - pi/2)
    (R + r cos a) centred on its apex, which keeps areas exact and the apex unsheared."""
    _, _, length, alpha = sample
    if alpha is None:
        return (length, r * a)
    return ((alpha - 0.5 * math.pi) * (bend_radius + r * math.cos(a)), r * a)
