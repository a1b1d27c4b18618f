"""An M20 hex bolt (ISO 4014, or ISO 4017 when threaded to the head) with a real helical ISO
metric thread, and the bolted joint around it: washer, plate and, optionally, nut.

Standard dimensions (M20, coarse pitch): d = 20 mm, P = 2.5 mm; head across flats s = 30 mm,
across corners e = 33.8 mm (ISO min 33.53; corners rounded as forged), height k = 12.5 mm,
a 30-degree chamfer down to a 28.5 mm top circle; 0.8 mm fillet under the head; thread length
b = 2d + 6 = 46 mm (ISO 4014, l <= 125 mm) ending in a run-out of 2P; the end chamfered at 45
degrees to just below the minor diameter (ISO 4753). Washer ISO 7089 (21 / 37 x 3 mm), nut
ISO 4032 (s 30 mm, m 18 mm), plate 200 x 150 x 10 mm with a 22 mm clearance hole (ISO 273,
medium). Units are metres; the bolt's origin is the centre of its head's bearing face, its
shank along -z."""

import math

import numpy as np

from . import surface_ops as ops
from .charted_mesh import ChartedMesh, to_object
from .hex_body import add_hex_sides, rounded_hexagon
from .nut import NUT_HEIGHT, build_nut
from .plate import build_plate
from .thread import band_chart, external_profile, helical_band
from .uv_charts import PlanarChart, RevolutionChart
from .washer import WASHER_THICKNESS, build_washer

MM = 0.001
NOMINAL_DIAMETER = 20.0 * MM
PITCH = 2.5 * MM
ACROSS_FLATS = 30.0 * MM
ACROSS_CORNERS = 33.8 * MM
HEAD_HEIGHT = 12.5 * MM
HEAD_TOP_DIAMETER = 28.5 * MM
UNDERHEAD_FILLET = 0.8 * MM
RUNOUT = 2.0 * PITCH
TIP_BELOW_ROOT = 0.3 * MM  # the end face's radius below the thread root's
SHANK_RING_STEP = 1.0 * MM
TAU = 2.0 * math.pi


def iso4014_thread_length(length, diameter=NOMINAL_DIAMETER):
    """b of ISO 4014: 2d + 6 mm up to 125 mm long, 2d + 12 mm up to 200 mm, else 2d + 25 mm."""
    extra = 6.0 if length <= 0.125 else 12.0 if length <= 0.200 else 25.0
    return 2.0 * diameter + extra * MM


def build_bolt(name="Bolt", length=60.0 * MM, thread_length=None, columns=96, flank_segments=3,
               head_turn=0.0, location=(0.0, 0.0, 0.0), collection=None):
    """The bolt as one closed mesh: head, fillet, plain shank, thread with run-out, chamfered end.
    `length` is under the head; `thread_length` (default ISO 4014's b) includes the run-out and
    is capped 2.5 P short of the head (ISO 4017's fully threaded bolt); `columns` vertices per
    turn of the thread, `flank_segments` quads across each flank."""
    profile = external_profile(NOMINAL_DIAMETER, PITCH, flank_segments)
    if thread_length is None:
        thread_length = iso4014_thread_length(length)
    thread_length = min(thread_length, length - 2.5 * PITCH)
    z_tip = -length
    z_thread_end = z_tip + thread_length
    z_band_top = z_thread_end + SHANK_RING_STEP  # the helical band runs a little into the shank
    r_major, r_root = profile.largest_radius, profile.smallest_radius
    r_tip = r_root - TIP_BELOW_ROOT

    def shape_radius(z, r):
        run_out = r_root + (r_major - r_root) * np.clip((z - (z_thread_end - RUNOUT)) / RUNOUT, 0, 1)
        end_chamfer = np.maximum(r_tip + (z - z_tip), 0.5 * r_tip)
        return np.minimum(np.maximum(r, run_out), end_chamfer)

    charted = ChartedMesh()
    helical_band(charted, profile, z_tip, z_band_top, columns, charted.add_chart(band_chart(profile)),
                 shape_radius)
    ops.cut_band(charted.bm, z_tip, z_band_top)
    tip_loop = ops.cut_loop(charted.bm, z_tip)
    band_top_loop = ops.cut_loop(charted.bm, z_band_top)

    outline = rounded_hexagon(ACROSS_FLATS, ACROSS_CORNERS, turn=head_turn)
    bearing_outline, top_ring = add_hex_sides(charted, outline, 0.0, HEAD_HEIGHT,
                                              0.5 * HEAD_TOP_DIAMETER, turn=head_turn)
    angles = np.arctan2(outline[:, 1], outline[:, 0])
    _add_shank(charted, angles, r_major, z_band_top, band_top_loop, bearing_outline)
    _add_disc(charted, top_ring, HEAD_HEIGHT, PlanarChart((0, 0, 0), (1, 0, 0), (0, 1, 0)))
    _add_disc(charted, tip_loop, z_tip, PlanarChart((0, 0, 0), (1, 0, 0), (0, -1, 0)))
    return to_object(charted, name, location=location, collection=collection)


def _add_shank(charted, angles, radius, z_low, band_top_loop, bearing_outline):
    """Plain shank from the thread band up to the fillet under the head, and the head's bearing
    face between the fillet and the hexagon."""
    fillet = [(radius + UNDERHEAD_FILLET * (1.0 - math.cos(a)), -UNDERHEAD_FILLET * (1.0 - math.sin(a)))
              for a in np.linspace(0.0, 0.5 * math.pi, 5)]
    shank_z = np.linspace(z_low + SHANK_RING_STEP, -UNDERHEAD_FILLET,
                          max(2, round((-UNDERHEAD_FILLET - z_low) / SHANK_RING_STEP)))
    profile = [(radius, z) for z in shank_z[:-1]] + fillet
    z_table = [z_low] + [z for _, z in profile]
    r_table = [radius] + [r for r, _ in profile]
    lengths = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(z_table), np.diff(r_table)))])
    shank_chart = charted.add_chart(RevolutionChart(
        (0, 0, 0), (0, 0, 1), (1, 0, 0), radius=radius,
        v_of_axial=lambda a: np.interp(a, z_table, lengths)))
    rings = ops.profile_rings(charted, profile, angles)
    ops.zip_loops(charted, band_top_loop, rings[0], shank_chart)
    ops.quad_strips(charted, rings, shank_chart)
    bearing_chart = charted.add_chart(PlanarChart((0, 0, 0), (1, 0, 0), (0, -1, 0)))
    ops.quad_strip(charted, rings[-1], bearing_outline, bearing_chart)


def _add_disc(charted, border, z, mapping):
    """A flat round face inside `border`: two rings of fewer vertices, then a fan."""
    chart = charted.add_chart(mapping)
    radius = float(np.mean([math.hypot(v.co.x, v.co.y) for v in border]))
    outer = border
    for share, count in ((2.0 / 3.0, 48), (1.0 / 3.0, 24)):
        inner = ops.ring(charted, share * radius, TAU * np.arange(count) / count, z)
        ops.zip_loops(charted, inner, outer, chart)
        outer = inner
    ops.fan(charted, outer, charted.vert((0.0, 0.0, z)), chart)


def build_bolted_plate(location=(0.0, 0.0, 0.0), length=60.0 * MM, plate_size=(0.200, 0.150),
                       plate_thickness=10.0 * MM, with_nut=True, columns=96, flank_segments=3,
                       collection=None):
    """Bolt, washer, plate and nut as separate objects, assembled: the plate's top at
    `location`, the washer on it, the bolt's head on the washer, the nut against the plate's
    underside, all touching. The thread reaches into the plate's hole so the nut sits on full
    thread. Returns {"bolt", "washer", "plate", "nut"} (no "nut" without one)."""
    x, y, z = location
    grip = WASHER_THICKNESS + plate_thickness
    bolt_z = z + WASHER_THICKNESS
    parts = {
        "plate": build_plate(size=plate_size, thickness=plate_thickness, location=(x, y, z),
                             collection=collection),
        "washer": build_washer(location=(x, y, z), collection=collection),
        "bolt": build_bolt(length=length, thread_length=length - grip + 2.0 * PITCH, columns=columns,
                           flank_segments=flank_segments, location=(x, y, bolt_z),
                           collection=collection),
    }
    if with_nut:
        nut_z = z - plate_thickness - NUT_HEIGHT
        parts["nut"] = build_nut(location=(x, y, nut_z), thread_phase=bolt_z - nut_z, columns=columns,
                                 flank_segments=flank_segments, collection=collection)
    return parts

