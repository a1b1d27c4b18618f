"""Building blocks for meshes around the local z axis: rings of vertices, quad strips between
rings, triangle strips zipping two loops with different vertex counts, fans, and the open loop
a planar cut leaves."""

import math

import bmesh
import numpy as np

TAU = 2.0 * math.pi


def ring(charted, radius, angles, z, centre=(0.0, 0.0)):
    cx, cy = centre
    return [charted.vert((cx + radius * math.cos(a), cy + radius * math.sin(a), z)) for a in angles]


def profile_rings(charted, profile, angles):
    """One ring per (radius, z) point of a meridian profile, at the same angles."""
    return [ring(charted, r, angles, z) for r, z in profile]


def quad_strip(charted, lower, upper, chart):
    """Quads between two closed rings with the same number of vertices, matched in order;
    `chart` is one chart for all, or a list with one per quad."""
    n = len(lower)
    charts = chart if isinstance(chart, list) else [chart] * n
    for i in range(n):
        j = (i + 1) % n
        charted.face((lower[i], lower[j], upper[j], upper[i]), charts[i])


def quad_strips(charted, rings, chart):
    for lower, upper in zip(rings, rings[1:]):
        quad_strip(charted, lower, upper, chart)


def angle_of(vert, centre=(0.0, 0.0)):
    return math.atan2(vert.co.y - centre[1], vert.co.x - centre[0]) % TAU


def sorted_by_angle(verts, centre=(0.0, 0.0)):
    return sorted(verts, key=lambda v: angle_of(v, centre))


def zip_loops(charted, first, second, chart, centre=(0.0, 0.0)):
    """Triangles between two closed loops, each star-shaped about `centre` and in angle order
    (from any start): walk both loops together, always stepping the one whose next vertex comes
    first in angle, so no triangle folds over another."""
    start_angle = angle_of(first[0], centre)
    a = [(angle_of(v, centre) - start_angle) % TAU for v in first]
    b = [(angle_of(v, centre) - start_angle) % TAU for v in second]
    start = int(np.argmin(b))
    second = second[start:] + second[:start]
    b = b[start:] + b[:start]
    a.append(TAU)
    b.append(b[0] + TAU)
    na, nb = len(first), len(second)
    i = j = 0
    while i < na or j < nb:
        if j == nb or (i < na and a[i + 1] <= b[j + 1]):
            charted.face((first[i], first[(i + 1) % na], second[j % nb]), chart)
            i += 1
        else:
            charted.face((first[i % na], second[(j + 1) % nb], second[j]), chart)
            j += 1


def fan(charted, loop, centre_vert, chart):
    n = len(loop)
    for i in range(n):
        charted.face((loop[i], loop[(i + 1) % n], centre_vert), chart)


def cut_loop(bm, z, tolerance=1e-7):
    """The vertices of the open border left at height z by `cut_band`, in angle order."""
    verts = {v for e in bm.edges if e.is_boundary for v in e.verts if abs(v.co.z - z) < tolerance}
    return sorted_by_angle(verts)


CUT_SNAP = 1e-5  # vertices this close to a cut join it, rather than leave slivers beside it


def cut_band(bm, z_low, z_high):
    """Cut everything in `bm` to z_low <= z <= z_high, leaving open borders at both heights."""
    for z, normal in ((z_low, (0.0, 0.0, -1.0)), (z_high, (0.0, 0.0, 1.0))):
        geom = bm.verts[:] + bm.edges[:] + bm.faces[:]
        bmesh.ops.bisect_plane(bm, geom=geom, dist=CUT_SNAP, plane_co=(0.0, 0.0, z), plane_no=normal,
                               clear_outer=True)
        for v in bm.verts:
            if abs(v.co.z - z) < CUT_SNAP:
                v.co.z = z
