"""True-scale UV mappings (metres) of the surfaces the builders make, computed from the corners'
positions so they hold after cuts: flat faces, surfaces of revolution (cylinders, helical thread
bands, prism sides unrolled around their outline) and cones unrolled exactly."""

import math

import numpy as np

TAU = 2.0 * math.pi


def _unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def _frame(axis, ref):
    """Orthonormal (e1, e2, e3) with e3 along `axis` and e1 towards `ref`."""
    e3 = _unit(axis)
    ref = np.asarray(ref, dtype=float)
    e1 = _unit(ref - np.dot(ref, e3) * e3)
    return e1, np.cross(e3, e1), e3


def angles_around(x, y, face_ids):
    """Angles in [0, 2 pi), then raised by 2 pi on the low side of faces straddling angle 0, so
    each face's corners stay together (the chart is cut along angle 0)."""
    angle = np.mod(np.arctan2(y, x), TAU)
    faces, index = np.unique(face_ids, return_inverse=True)
    low = np.full(len(faces), np.inf)
    high = np.full(len(faces), -np.inf)
    np.minimum.at(low, index, angle)
    np.maximum.at(high, index, angle)
    straddles = (high - low > math.pi)[index]
    return np.where(straddles & (angle < math.pi), angle + TAU, angle)


class PlanarChart:
    """Orthogonal projection onto a plane: exact on flat faces lying in it."""

    def __init__(self, origin, u_axis, v_axis):
        self.origin = np.asarray(origin, dtype=float)
        self.u_axis = _unit(u_axis)
        self.v_axis = _unit(v_axis)

    def map(self, points, face_ids):
        rel = points - self.origin
        return np.stack([rel @ self.u_axis, rel @ self.v_axis], axis=1)


class RevolutionChart:
    """A surface around an axis, cut along the half-plane towards `ref`.

    u = `u_of_angle(angle)`, by default angle * `radius` (exact on a cylinder of that radius);
    v = `v_of_axial(a)`, by default a, where a is the axial position less `pitch` * angle / 2 pi
    (constant along a helix of that pitch, so a helical thread unrolls into a straight band)."""

    def __init__(self, origin, axis, ref, radius=None, u_of_angle=None, v_of_axial=None, pitch=0.0):
        self.origin = np.asarray(origin, dtype=float)
        self.e1, self.e2, self.e3 = _frame(axis, ref)
        self.u_of_angle = u_of_angle or (lambda angle: angle * radius)
        self.v_of_axial = v_of_axial or (lambda a: a)
        self.pitch = pitch

    def map(self, points, face_ids):
        rel = points - self.origin
        angle = angles_around(rel @ self.e1, rel @ self.e2, face_ids)
        axial = rel @ self.e3 - self.pitch * angle / TAU
        return np.stack([self.u_of_angle(angle), self.v_of_axial(axial)], axis=1)


def periodic_table(angles, lengths):
    """u(angle) for angles beyond one turn too, from a table over one turn starting at angle 0:
    `angles` ascending in [0, 2 pi] with `lengths` the arc length so far."""
    angles = np.asarray(angles, dtype=float)
    lengths = np.asarray(lengths, dtype=float)
    turn_length = lengths[-1]

    def u_of_angle(angle):
        turns = np.floor(angle / TAU)
        return np.interp(angle - turns * TAU, angles, lengths) + turns * turn_length

    return u_of_angle


class ConeChart:
    """A piece of a cone around `axis` with its apex at `apex`, unrolled exactly (a cone is
    developable): a point at slant distance rho from the apex and angle phi around the axis goes
    to polar coordinates (rho, (phi - centre) * sin(half angle)) in the plane, where phi and the
    centre are angles about the axis, the centre that of `centre_direction`. Pieces must span
    less than a full turn around it."""

    def __init__(self, apex, axis, centre_direction, half_angle):
        self.apex = np.asarray(apex, dtype=float)
        self.e1, self.e2, self.e3 = _frame(axis, centre_direction)
        self.centre_angle = 0.0
        self.sin_half_angle = math.sin(half_angle)

    def map(self, points, face_ids):
        rel = points - self.apex
        rho = np.linalg.norm(rel, axis=1)
        phi = np.arctan2(rel @ self.e2, rel @ self.e1) - self.centre_angle
        phi = np.mod(phi + math.pi, TAU) - math.pi
        psi = phi * self.sin_half_angle
        return np.stack([rho * np.sin(psi), -rho * np.cos(psi)], axis=1)
