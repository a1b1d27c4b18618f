"""bake_maps: rust layers into texture maps in the mesh's UV layout (docs/baking.md).

One call writes, into one folder, the layers EXR (every layer given, one float channel each,
channel names = attribute names without the rust_ prefix, ARCHITECTURE.md "Baked maps") and the
PBR set a user exports: base colour, roughness, metallic, tangent-space normal, height, opacity,
age, as EXR and/or 16-bit PNG, packing presets for game engines, and a JSON report. The rust
boundary carries the procedural detail of seed 000 sect. 6 (noisy edges, a ridge just inside
them, rugged scales, pits), drawn from the same numbers as the Corrode Rust material:
BOUNDARY_DETAIL_DEFAULTS and boundary_detail() below are the one place those numbers live.

Call path: corrode.sim.bake_maps -> corrode._native.bake_pbr (native/python/bind_bake.cpp)
-> corrode::bake_pbr (native/core/bake/pbr_bake.h).
"""

import os
import re

import numpy as np

from .. import _native
from . import validation as check

FORMATS = ("exr", "png")
PRESETS = ("gltf", "unreal", "unity")
MAP_KINDS = ("base_color", "roughness", "metallic", "normal", "height", "opacity")

# The boundary detail of seed 000 sect. 6 (docs/baking.md "Boundary detail"): the baker and the
# Corrode Rust material read these same values. Lengths in metres (object units), scales in 1/m.
BOUNDARY_DETAIL_DEFAULTS = {
    "edge_noise": 0.5,         # A in [0, 1]: how far noise moves the boundary (0: plain interpolation)
    "noise_scale": None,       # the Noise Texture's Scale; None: NOISE_SCALE_PER_DIAGONAL / bounding diagonal
    "noise_detail": 3.0,       # the Noise Texture's Detail, [0, 15]
    "noise_roughness": 0.55,   # the Noise Texture's Roughness, [0, 1]
    "edge_band": 0.15,         # W in (0, 1]: width of the ridge inside the edge, in units of f
    "edge_bump": 20e-6,        # H_e: height of that ridge
    "scale_bump": 10e-6,       # H_s: amplitude of the rugged scales on rust
    "scale_bump_scale": None,  # noise scale of the scales; None: SCALE_BUMP_SCALE_FACTOR x noise_scale
    "pit_depth": 0.2e-3,       # depth at pit (or crack) = 1
}
NOISE_SCALE_PER_DIAGONAL = 25.0  # noise cells across the object's bounding-box diagonal
SCALE_BUMP_SCALE_FACTOR = 4.0    # scales are finer than the edge's wiggles

_DETAIL_RANGES = {
    "edge_noise": (0.0, 1.0), "noise_scale": (0.0, 1e15), "noise_detail": (0.0, 15.0),
    "noise_roughness": (0.0, 1.0), "edge_band": (0.0, 1.0), "edge_bump": (-1.0, 1.0),
    "scale_bump": (-1.0, 1.0), "scale_bump_scale": (0.0, 1e15), "pit_depth": (0.0, 1.0),
}


def safe_file_name(name, fallback="object"):
    """`name` (an object name, say) as a file name: letters, digits, '.', '_' and '-' only, no
    leading dot, at most 100 characters."""
    text = re.sub(r"[^A-Za-z0-9._-]+", "_", str(name))
    text = re.sub(r"\.{2,}", "_", text)  # no '..' path steps
    text = re.sub(r"_{2,}", "_", text).strip("._-")[:100]
    return text or fallback


def boundary_detail(detail=None, vertices=None):
    """The boundary-detail settings in force for a mesh: BOUNDARY_DETAIL_DEFAULTS updated by
    `detail` (a dict with some of its keys), the scales left at None derived from the bounding-box
    diagonal of `vertices` ((N, 3), object space; 1 m when not given). Returns a dict of floats.
    Raises ValueError for an unknown key or a value out of range."""
    if detail is None:
        detail = {}
    if not isinstance(detail, dict):
        raise ValueError(f"detail must be a dict of boundary-detail settings, got {type(detail).__name__}")
    unknown = set(detail) - set(BOUNDARY_DETAIL_DEFAULTS)
    if unknown:
        raise ValueError(f"detail has unknown keys {sorted(unknown)}; known: {', '.join(BOUNDARY_DETAIL_DEFAULTS)}")
    out = dict(BOUNDARY_DETAIL_DEFAULTS)
    out.update(detail)
    for key, (low, high) in _DETAIL_RANGES.items():
        if out[key] is None and key in ("noise_scale", "scale_bump_scale"):
            continue
        out[key] = check.number(out[key], f"detail['{key}']", low=low, high=high,
                                low_open=key in ("edge_band", "noise_scale", "scale_bump_scale"))
    diagonal = 1.0
    if vertices is not None:
        v = np.asarray(vertices, dtype=np.float64)
        diagonal = float(np.linalg.norm(v.max(axis=0) - v.min(axis=0))) if v.size else 0.0
        if not diagonal > 0 or not np.isfinite(diagonal):
            diagonal = 1.0
    if out["noise_scale"] is None:
        out["noise_scale"] = min(1e15, NOISE_SCALE_PER_DIAGONAL / diagonal)
    if out["scale_bump_scale"] is None:
        out["scale_bump_scale"] = min(1e15, SCALE_BUMP_SCALE_FACTOR * out["noise_scale"])
    return out


def _choices(value, allowed, name, allow_none=False):
    """A str or a sequence of str -> a tuple of lower-case names, each in `allowed`."""
    if value is None:
        if allow_none:
            return ()
        raise ValueError(f"{name} must be some of {allowed}")
    items = (value,) if isinstance(value, str) else value
    try:
        items = tuple(items)
    except TypeError:
        raise ValueError(f"{name} must be a name or a sequence of names from {allowed}, got {value!r}") from None
    out = []
    for item in items:
        if not isinstance(item, str) or item.lower() not in allowed:
            raise ValueError(f"{name} must be some of {allowed}, got {value!r}")
        if item.lower() not in out:
            out.append(item.lower())
    if not out and not allow_none:
        raise ValueError(f"{name} must be some of {allowed}, got {value!r}")
    return tuple(out)


def _corner_array(array, triangle_count, width, name):
    if array is None:
        return None
    a = np.asarray(array)
    if not np.issubdtype(a.dtype, np.floating) or a.shape != (triangle_count, 3, width):
        raise ValueError(f"{name} must be a float array of shape ({triangle_count}, 3, {width}), got {a.dtype} {a.shape}")
    if not np.isfinite(a).all():
        raise ValueError(f"{name} has non-finite values")
    return np.ascontiguousarray(a, dtype=np.float32)


def _split_layers(layers, vertex_count):
    """{name: (N,) per vertex or (H, W) per texel} -> two lists of (channel name, float32 array)."""
    if not isinstance(layers, dict) or not layers:
        raise ValueError("layers must be a non-empty dict of name -> per-vertex array or per-texel map")
    per_vertex, per_texel, seen = [], [], set()
    for key, values in layers.items():
        if not isinstance(key, str):
            raise ValueError(f"layer names must be strings, got {key!r}")
        a = np.asarray(values)
        if not np.issubdtype(a.dtype, np.floating) or not (a.shape == (vertex_count,) or a.ndim == 2):
            raise ValueError(f"layer '{key}' must be a float array of shape ({vertex_count},) per vertex or "
                             f"(height, width) per texel, got {a.dtype} {a.shape}")
        if a.ndim == 2 and not (2 <= a.shape[0] <= 16384 and 2 <= a.shape[1] <= 16384):
            raise ValueError(f"layer '{key}': a per-texel map must have shape (height, width) with 2 to 16384 "
                             f"texels per side, got {a.shape}")
        if not np.isfinite(a).all():
            raise ValueError(f"layer '{key}' has non-finite values")
        channel = key[len("rust_"):] if key.startswith("rust_") else key
        if not re.fullmatch(r"[A-Za-z0-9_]+", channel):
            raise ValueError(f"layer name '{key}' must be letters, digits and underscores")
        if channel in seen:
            raise ValueError(f"layer '{channel}' is given twice (with and without the rust_ prefix)")
        seen.add(channel)
        (per_vertex if a.ndim == 1 else per_texel).append((channel, np.ascontiguousarray(a, dtype=np.float32)))
    if not (seen - {"coverage"}):
        raise ValueError("layers has nothing to bake but a coverage map")
    return per_vertex, per_texel


def bake_maps(vertices, triangles, uvs, layers, *, resolution=1024, margin=8, directory, name,
              formats=("exr",), preset=None, corner_normals=None, corner_tangents=None, detail=None,
              threads=None, progress=None):
    """Bakes `layers` into `directory`; returns {kind: path} of the files written.

    vertices (N, 3) float and triangles (M, 3) int in object space (the boundary noise is drawn at
        Object coordinates, like the material's). uvs: (M, 3, 2) float, one (u, v) per corner.
    layers: dict name -> (N,) float per vertex, or (H, W) float per texel of the same UV layout at
        any resolution, row 0 at v = 0 (the maps of simulate_atmospheric); names with or without
        "rust_" (magnetite, hematite, goethite, lepidocrocite, maghemite, deposit, pit, crack,
        blister and loss in metres, hole, age; others go into the layers EXR only). A "coverage"
        map only weights the resampling of the other maps.
    resolution: texels per side (int) or (width, height), 1..16384. margin: padding in texels.
    directory: an existing folder; every file goes there and nowhere else. name: the object's
        name, made safe for a file name (safe_file_name).
    formats: some of "exr" (the layers EXR and the PBR set as 32-bit float EXR, plus age) and
        "png" (the PBR set as 16-bit PNG, base colour sRGB). preset: None, "gltf", "unreal",
        "unity" or a sequence of them: packed PNGs (docs/baking.md).
    corner_normals: (M, 3, 3) split normals per corner (None: smooth vertex normals);
        corner_tangents: (M, 3, 4) tangent xyz + bitangent sign per corner, Blender's MikkTSpace
        ones from Mesh.calc_tangents (None: derived from the UVs, MikkTSpace-like).
    detail: boundary-detail settings, some keys of BOUNDARY_DETAIL_DEFAULTS (see boundary_detail).
    threads: None = all cores. progress: callable(fraction, stage) -> bool|None; False cancels
        (raises corrode.sim.Cancelled; no file is written or replaced then).

    Returns {kind: path}: "layers" (<name>_rust.exr, with "exr"), "base_color", "roughness",
    "metallic", "normal", "height", "opacity" (the PNG when "png" is asked for, else the EXR; with
    both formats the EXR is also under "<kind>_exr"), "age" (EXR, when an age layer is given),
    "gltf" / "unreal" / "unity" for presets, and "report" (<name>_bake.json: resolution, margin,
    height range of the PNG height, files and channels, settings, seconds per stage). "exr" names
    the layers EXR too, as it did before the PBR set.
    """
    v, t = check.mesh(vertices, triangles)
    uv = np.asarray(uvs)
    if not np.issubdtype(uv.dtype, np.floating) or uv.shape != (t.shape[0], 3, 2):
        raise ValueError(f"uvs must be a float array of shape ({t.shape[0]}, 3, 2), got {uv.dtype} {uv.shape}")
    if not np.isfinite(uv).all():
        raise ValueError("uvs has non-finite values")
    if isinstance(resolution, (tuple, list)):
        if len(resolution) != 2:
            raise ValueError(f"resolution must be an integer or (width, height), got {resolution!r}")
        width, height = (check.integer(r, "resolution", low=1, high=16384) for r in resolution)
    else:
        width = height = check.integer(resolution, "resolution", low=1, high=16384)
    margin = check.integer(margin, "margin", low=0, high=4096)
    per_vertex, per_texel = _split_layers(layers, v.shape[0])
    formats = _choices(formats, FORMATS, "formats")
    presets = _choices(preset, PRESETS, "preset", allow_none=True)
    normals = _corner_array(corner_normals, t.shape[0], 3, "corner_normals")
    tangents = _corner_array(corner_tangents, t.shape[0], 4, "corner_tangents")
    settings = boundary_detail(detail, v)
    if not isinstance(directory, (str, os.PathLike)) or not os.path.isdir(directory):
        raise ValueError(f"directory {directory!r} is not an existing folder")
    threads = 0 if threads is None else check.integer(threads, "threads", low=1, high=1024)
    check.callback(progress)

    folder = os.path.realpath(directory)
    stem = safe_file_name(name)
    result = _native.bake_pbr(v, t, np.ascontiguousarray(uv, dtype=np.float32), per_vertex, per_texel, normals,
                              tangents, width, height, margin, settings, folder, stem, "exr" in formats,
                              "png" in formats, list(presets), threads, progress)
    paths = {}
    for kind, file_format, path, _channels in result["files"]:
        if os.path.dirname(os.path.realpath(path)) != folder:
            raise RuntimeError(f"the bake wrote '{path}' outside {folder}")
        if kind in MAP_KINDS and "png" in formats and "exr" in formats:
            paths[f"{kind}_{file_format}" if file_format == "exr" else kind] = path
        else:
            paths[kind] = path
    if "layers" in paths:
        paths["exr"] = paths["layers"]  # the name earlier callers used for the layers EXR
    return paths
