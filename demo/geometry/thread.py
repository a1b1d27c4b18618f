"""ISO 68-1 metric screw threads: the basic 60-degree profile, external and internal, and the
right-handed helical band of quads that carries it around the z axis.

For pitch P the fundamental triangle is H = sqrt(3)/2 P high. The external thread's crest is
the major diameter d, H/8 below the sharp crest; its root is d3 = d - 1.22687 P (ISO 898-1's
minimum minor diameter). The internal thread's crest is D1 = d - 1.08253 P; its flanks stand a
clearance off the external flanks so a nut on a bolt touches without cutting into it."""

import math
from dataclasses import dataclass

import numpy as np

from .uv_charts import RevolutionChart

TAU = 2.0 * math.pi
FLANK_SLOPE = math.sqrt(3.0)  # radial rise per axial step: flanks 30 degrees off the radial


@dataclass(frozen=True)
class ThreadProfile:
    pitch: float
    sharp_crest_radius: float  # apex of the fundamental triangle, at axial position 0 (mod pitch)
    smallest_radius: float
    largest_radius: float
    flank_segments: int = 3

    def radius(self, t):
        p = self.pitch
        w = np.mod(np.asarray(t) + 0.5 * p, p) - 0.5 * p
        return np.clip(self.sharp_crest_radius - FLANK_SLOPE * np.abs(w),
                       self.smallest_radius, self.largest_radius)

    def rows(self):
        """Axial positions in [0, pitch) where the profile bends, plus the flanks' inner points."""
        large_end = (self.sharp_crest_radius - self.largest_radius) / FLANK_SLOPE
        small_start = (self.sharp_crest_radius - self.smallest_radius) / FLANK_SLOPE
        falling = np.linspace(large_end, small_start, self.flank_segments + 1)
        return np.concatenate([falling, self.pitch - falling[::-1]])

    def _length_table(self):
        knots = np.concatenate([[0.0], self.rows(), [self.pitch]])
        radii = self.radius(knots)
        steps = np.hypot(np.diff(knots), np.diff(radii))
        return knots, np.concatenate([[0.0], np.cumsum(steps)]), radii, steps

    def meridian_length(self, t):
        """Arc length along the profile from axial position 0 to t (any t)."""
        knots, lengths, _, _ = self._length_table()
        t = np.asarray(t, dtype=float)
        pitches = np.floor(t / self.pitch)
        return pitches * lengths[-1] + np.interp(t - pitches * self.pitch, knots, lengths)

    def mean_radius(self):
        """Radius averaged over the profile's length: the scale that keeps its area in UV."""
        _, _, radii, steps = self._length_table()
        return float(np.sum(0.5 * (radii[:-1] + radii[1:]) * steps) / np.sum(steps))


def external_profile(major_diameter, pitch, flank_segments=3):
    h = 0.5 * math.sqrt(3.0) * pitch
    return ThreadProfile(pitch, 0.5 * major_diameter + h / 8.0,
                         0.5 * major_diameter - 0.613435 * pitch, 0.5 * major_diameter, flank_segments)


def internal_profile(major_diameter, pitch, clearance, flank_segments=3):
    """The nut's thread: the external flanks moved out radially by `clearance` (half of it
    normal to the flanks), its crest at D1 and its root `clearance` beyond d."""
    h = 0.5 * math.sqrt(3.0) * pitch
    return ThreadProfile(pitch, 0.5 * major_diameter + h / 8.0 + clearance,
                         0.5 * major_diameter - 0.541266 * pitch,
                         0.5 * major_diameter + clearance, flank_segments)


def helical_band(charted, profile, z_low, z_high, columns, chart, shape_radius=None, phase=0.0):
    """The thread surface over more than z_low..z_high, to be cut to that range.

    Vertex (i, j) sits at angle 2 pi i / columns and height phase + t_j + pitch * i / columns,
    so each row t_j is a helix and the profile's bends run unbroken along the thread; column
    `columns` is column 0 one pitch up. `shape_radius(z, r)` reshapes the profile radius r at
    height z (chamfers, run-outs, countersinks)."""
    p = profile.pitch
    rows_in_pitch = profile.rows()
    per_pitch = len(rows_in_pitch)
    first = math.floor((z_low - phase) / p) - 2
    last = math.ceil((z_high - phase) / p) + 1
    t = np.concatenate([k * p + rows_in_pitch for k in range(first, last + 1)])
    base_radius = profile.radius(t)
    grid = []
    for i in range(columns):
        angle = TAU * i / columns
        z = phase + t + p * i / columns
        r = base_radius if shape_radius is None else shape_radius(z, base_radius)
        c, s = math.cos(angle), math.sin(angle)
        grid.append([charted.vert((rk * c, rk * s, zk)) for rk, zk in zip(r, z)])
    rows = len(t)
    for i in range(columns):
        last_column = i == columns - 1
        for j in range(rows - 1 - (per_pitch if last_column else 0)):
            if last_column:
                right, right_up = grid[0][j + per_pitch], grid[0][j + per_pitch + 1]
            else:
                right, right_up = grid[i + 1][j], grid[i + 1][j + 1]
            charted.face((grid[i][j], right, right_up, grid[i][j + 1]), chart)


def band_chart(profile, phase=0.0):
    """The thread band's UV chart: around the axis at the profile's mean radius, along the
    axis by true length across the flanks."""
    return RevolutionChart((0.0, 0.0, 0.0), (0.0, 0.0, 1.0), (1.0, 0.0, 0.0),
                           radius=profile.mean_radius(), pitch=profile.pitch,
                           v_of_axial=lambda a: profile.meridian_length(a - phase))
