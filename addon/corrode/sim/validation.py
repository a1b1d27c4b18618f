"""Argument checks shared by every corrode.sim entry point.

Each check raises ValueError naming the argument and what was wrong, before any native work
starts, so a caller (a Blender operator, a batch script) can report it and change nothing.
"""

import math
import numbers

import numpy as np

_FLOAT_DTYPES = (np.float32, np.float64)
# Largest coordinate magnitude in metres (SurfaceMesh::kMaxCoordinate): Embree takes rays from
# within 1.8e18 only.
MAX_COORDINATE = 1e15
_INT_DTYPES = (np.int32, np.int64)


def positions(array, name="vertices"):
    """(N, 3) float32/float64, finite; returned C-contiguous without a dtype change."""
    a = _as_array(array, name)
    if a.dtype.type not in _FLOAT_DTYPES:
        raise ValueError(f"{name} must be float32 or float64, got {a.dtype}")
    if a.ndim != 2 or a.shape[1] != 3:
        raise ValueError(f"{name} must have shape (N, 3), got {a.shape}")
    if a.shape[0] == 0:
        raise ValueError(f"{name} is empty: the mesh has no vertices")
    bad = ~np.isfinite(a).all(axis=1)
    if bad.any():
        raise ValueError(f"{name}: vertex {int(np.argmax(bad))} has a non-finite coordinate "
                         f"({int(bad.sum())} such vertices)")
    far = (np.abs(a) > MAX_COORDINATE).any(axis=1)
    if far.any():
        raise ValueError(f"{name}: vertex {int(np.argmax(far))} has a coordinate beyond {MAX_COORDINATE:g} m "
                         f"({int(far.sum())} such vertices)")
    return np.ascontiguousarray(a)


def triangles(array, vertex_count, name="triangles"):
    """(M, 3) int32/int64 with every index in [0, vertex_count)."""
    a = _as_array(array, name)
    if a.dtype.type not in _INT_DTYPES:
        raise ValueError(f"{name} must be int32 or int64, got {a.dtype}")
    if a.ndim != 2 or a.shape[1] != 3:
        raise ValueError(f"{name} must have shape (M, 3), got {a.shape}")
    if a.shape[0] == 0:
        raise ValueError(f"{name} is empty: the mesh has no triangles")
    low, high = int(a.min()), int(a.max())
    if low < 0:
        raise ValueError(f"{name}: negative vertex index {low}")
    if high >= vertex_count:
        raise ValueError(f"{name}: vertex index {high} out of range for {vertex_count} vertices")
    return np.ascontiguousarray(a)


def mesh(vertices, tris, name="mesh"):
    v = positions(vertices, f"{name} vertices")
    return v, triangles(tris, v.shape[0], f"{name} triangles")


def vector3(value, name, nonzero=True):
    try:
        x = tuple(float(c) for c in value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be three numbers, got {value!r}") from None
    if len(x) != 3 or not all(math.isfinite(c) for c in x):
        raise ValueError(f"{name} must be three finite numbers, got {value!r}")
    if nonzero:
        if not any(x):
            raise ValueError(f"{name} must not be the zero vector")
        # A direction: scaled so its largest component is +-1, so that neither a tiny (1e-300)
        # nor a huge (1e300) vector underflows or overflows in the core's dot products.
        largest = max(abs(c) for c in x)
        x = tuple(c / largest for c in x)
    return x


def number(value, name, *, low=None, high=None, low_open=False, allow_none=False):
    if value is None and allow_none:
        return None
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f"{name} must be a number, got {value!r}")
    x = float(value)
    if not math.isfinite(x):
        raise ValueError(f"{name} must be finite, got {value!r}")
    if low is not None and (x < low or (low_open and x == low)):
        raise ValueError(f"{name} must be {'>' if low_open else '>='} {low}, got {value!r}")
    if high is not None and x > high:
        raise ValueError(f"{name} must be <= {high}, got {value!r}")
    return x


def integer(value, name, *, low=None, high=None):
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise ValueError(f"{name} must be an integer, got {value!r}")
    x = int(value)
    if (low is not None and x < low) or (high is not None and x > high):
        raise ValueError(f"{name} must be in [{low}, {high}], got {value!r}")
    return x


def flag(value, name):
    """True or False (a numpy bool too); not a string or a number, whose truth would be a guess."""
    if not isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name} must be True or False, got {value!r}")
    return bool(value)


def callback(value, name="progress"):
    if value is not None and not callable(value):
        raise ValueError(f"{name} must be callable(fraction, stage) or None")
    return value


def current(spec, index):
    """A current dict -> (dx, dy, dz, intensity, spread) for the native call."""
    name = f"currents[{index}]"
    if not isinstance(spec, dict):
        raise ValueError(f"{name} must be a dict with 'direction', 'intensity', 'spread'")
    unknown = set(spec) - {"direction", "intensity", "spread"}
    if unknown:
        raise ValueError(f"{name} has unknown keys {sorted(unknown)}")
    if "direction" not in spec:
        raise ValueError(f"{name} needs a 'direction'")
    d = vector3(spec["direction"], f"{name}['direction']")
    intensity = number(spec.get("intensity", 1.0), f"{name}['intensity']", low=0)
    spread = number(spec.get("spread", 15.0), f"{name}['spread']", low=0, high=89.9)
    return (*d, intensity, spread)


def sequence(value, name):
    if value is None:
        return ()
    if isinstance(value, (str, bytes, dict)):
        raise ValueError(f"{name} must be a sequence")
    try:
        return list(value)
    except TypeError:
        raise ValueError(f"{name} must be a sequence") from None


def occluders(value):
    """A sequence of (vertices, triangles) pairs, each a valid mesh."""
    out = []
    for i, occluder in enumerate(sequence(value, "occluders")):
        try:
            ov, ot = occluder
        except (TypeError, ValueError):
            raise ValueError(f"occluders[{i}] must be a (vertices, triangles) pair") from None
        out.append(mesh(ov, ot, f"occluders[{i}]"))
    return out


def _as_array(array, name):
    if isinstance(array, np.ndarray):
        return array
    try:
        return np.asarray(array)
    except (TypeError, ValueError) as error:
        raise ValueError(f"{name} is not an array: {error}") from None


def uvs(array, triangle_count, name="uvs"):
    """(M, 3, 2) float32/float64, one finite (u, v) per triangle corner -> flat float32 (M*6,)."""
    if array is None:
        raise ValueError(f"the mesh has no {name}: the atmospheric model runs on the UV layout, "
                         "unwrap the mesh first")
    a = _as_array(array, name)
    if a.dtype.type not in _FLOAT_DTYPES:
        raise ValueError(f"{name} must be float32 or float64, got {a.dtype}")
    if a.ndim != 3 or a.shape[1:] != (3, 2):
        raise ValueError(f"{name} must have shape (M, 3, 2), one (u, v) per triangle corner, got {a.shape}")
    if a.shape[0] != triangle_count:
        raise ValueError(f"{name} has {a.shape[0]} triangles, the mesh {triangle_count}")
    bad = ~np.isfinite(a).all(axis=(1, 2))
    if bad.any():
        raise ValueError(f"{name}: triangle {int(np.argmax(bad))} has a non-finite UV "
                         f"({int(bad.sum())} such triangles)")
    return np.ascontiguousarray(a, dtype=np.float32).reshape(-1)


def vertex_factor(array, vertex_count, name, *, low=None, high=None, low_open=False):
    """A per-vertex mask (N,) of finite numbers in range -> float32 (N,); None stays None."""
    if array is None:
        return None
    a = _as_array(array, name)
    if a.dtype.kind not in "fiu":
        raise ValueError(f"{name} must be an array of numbers, got {a.dtype}")
    if a.ndim != 1 or a.shape[0] != vertex_count:
        raise ValueError(f"{name} must have one value per vertex, shape ({vertex_count},), got {a.shape}")
    a = a.astype(np.float64)
    bad = ~np.isfinite(a)
    if low is not None:
        bad |= (a <= low) if low_open else (a < low)
    if high is not None:
        bad |= a > high
    if bad.any():
        i = int(np.argmax(bad))
        low_text = "" if low is None else f"{'>' if low_open else '>='} {low}"
        high_text = "" if high is None else f"<= {high}"
        wanted = " and ".join(t for t in (low_text, high_text) if t) or "finite"
        raise ValueError(f"{name} must be finite and {wanted}: vertex {i} has {float(a[i])!r} "
                         f"({int(bad.sum())} such vertices)")
    return np.ascontiguousarray(a, dtype=np.float32)


def metal(value, lookup, name="nobility"):
    """A metal's nobility: a name, turned into its position in the galvanic series by `lookup`
    (name -> number, ValueError for an unknown name), or a finite number as it is."""
    if isinstance(value, str):
        try:
            return float(lookup(value))
        except ValueError as error:
            raise ValueError(f"{name}: {error}") from None
    return number(value, name)


def partners(value, lookup):
    """Galvanic partners: dicts {"vertices", "triangles", "nobility"} or (vertices, triangles,
    nobility) tuples -> [(vertices, triangles, nobility number)]; names go through `lookup`."""
    out = []
    for i, partner in enumerate(sequence(value, "partners")):
        name = f"partners[{i}]"
        if isinstance(partner, dict):
            unknown = set(partner) - {"vertices", "triangles", "nobility"}
            if unknown:
                raise ValueError(f"{name} has unknown keys {sorted(unknown)}")
            missing = {"vertices", "triangles", "nobility"} - set(partner)
            if missing:
                raise ValueError(f"{name} needs {sorted(missing)}")
            pv, pt, nobility = partner["vertices"], partner["triangles"], partner["nobility"]
        else:
            try:
                pv, pt, nobility = partner
            except (TypeError, ValueError):
                raise ValueError(f"{name} must be a dict or a (vertices, triangles, nobility) tuple") from None
        out.append((*mesh(pv, pt, name), metal(nobility, lookup, f"{name} nobility")))
    return out


def climate(spec, name="corrosivity"):
    """A site climate for the ISO 9223 dose-response -> (temperature, humidity, so2, chloride)."""
    keys = ("temperature", "humidity", "so2", "chloride")
    unknown = set(spec) - set(keys)
    if unknown:
        raise ValueError(f"{name} climate has unknown keys {sorted(unknown)}; use {', '.join(keys)}")
    missing = [k for k in keys if k not in spec]
    if missing:
        raise ValueError(f"{name} climate needs {missing} (temperature deg C, humidity %, so2 and chloride "
                         "deposition mg/(m^2 d))")
    t = number(spec["temperature"], f"{name}['temperature']")
    rh = number(spec["humidity"], f"{name}['humidity']", low=0, high=100)
    so2 = number(spec["so2"], f"{name}['so2']", low=0)
    cl = number(spec["chloride"], f"{name}['chloride']", low=0)
    return t, rh, so2, cl
