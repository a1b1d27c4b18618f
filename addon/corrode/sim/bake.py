"""bake_maps: rust layers into texture maps in the mesh's UV layout (docs/baking.md).

One call writes, into one folder, the layers EXR (every layer given, one float channel each,
channel names = attribute names without the rust_ prefix, ARCHITECTURE.md "Baked maps") and the
PBR set a user exports: base colour, roughness, metallic, tangent-space normal, height, opacity,
age, as EXR and/or 16-bit PNG, packing presets for game engines, and a JSON report. The maps
hold the look of docs/look.md: the native baker evaluates the node graph the Corrode Rust material
draws (shaders/rust_look.json), so the detail it draws at physical lengths is in the maps too.

Call path: corrode.sim.bake_maps -> corrode._native.bake_pbr (native/python/bind_bake.cpp)
-> corrode::bake_pbr (native/core/bake/pbr_bake.h).
"""

import os
import re

import numpy as np

from .. import _native
from . import validation as check
from .look import look_settings

FORMATS = ("exr", "png")
PRESETS = ("gltf", "unreal", "unity")
MAP_KINDS = ("base_color", "roughness", "metallic", "normal", "height", "opacity")

def safe_file_name(name, fallback="object"):
    """`name` (an object name, say) as a file name: letters, digits, '.', '_' and '-' only, no
    leading dot, at most 100 characters."""
    text = re.sub(r"[^A-Za-z0-9._-]+", "_", str(name))
    text = re.sub(r"\.{2,}", "_", text)  # no '..' path steps
    text = re.sub(r"_{2,}", "_", text).strip("._-")[:100]
    return text or fallback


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
        channel = key[len("rust_"):] if key.startswith("rust_") else key
        if channel == "color" and np.issubdtype(a.dtype, np.floating) and a.ndim in (2, 3) and a.shape[-1] in (3, 4) \
                and (a.ndim == 3 or a.shape[0] == vertex_count):
            # The rust's own colour, (N, 3) per vertex or (H, W, 3) per texel: three channels.
            for i, c in enumerate("rgb"):
                split = {f"color_{c}": a[..., i]}
                sub_vertex, sub_texel = _split_layers(split, vertex_count)
                per_vertex += sub_vertex
                per_texel += sub_texel
                seen.add(f"color_{c}")
            continue
        if channel == "color":
            raise ValueError(f"layer '{key}' must be a float array of shape ({vertex_count}, 3) per vertex or "
                             f"(height, width, 3) per texel, got {a.dtype} {a.shape}")
        if not np.issubdtype(a.dtype, np.floating) or not (a.shape == (vertex_count,) or a.ndim == 2):
            raise ValueError(f"layer '{key}' must be a float array of shape ({vertex_count},) per vertex or "
                             f"(height, width) per texel, got {a.dtype} {a.shape}")
        if a.ndim == 2 and not (2 <= a.shape[0] <= 16384 and 2 <= a.shape[1] <= 16384):
            raise ValueError(f"layer '{key}': a per-texel map must have shape (height, width) with 2 to 16384 "
                             f"texels per side, got {a.shape}")
        if not np.isfinite(a).all():
            raise ValueError(f"layer '{key}' has non-finite values")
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
              formats=("exr",), preset=None, corner_normals=None, corner_tangents=None, look=None,
              metres_per_unit=1.0, threads=None, progress=None):
    """Bakes `layers` into `directory`; returns {kind: path} of the files written.

    vertices (N, 3) float and triangles (M, 3) int in object space (the look's detail is drawn at
        Object coordinates x metres_per_unit, like the material's). uvs: (M, 3, 2) float, one
        (u, v) per corner.
    layers: dict name -> (N,) float per vertex, or (H, W) float per texel of the same UV layout at
        any resolution, row 0 at v = 0 (the maps of simulate_atmospheric); names with or without
        "rust_": the look's state (docs/look.md): color ((N, 3) or (H, W, 3), the rust's own
        linear colour), front and thickness (m), loss (m), through (per texel), hole, pit, crack,
        blister (m), deposit, age; the constituents magnetite, hematite, goethite, lepidocrocite,
        maghemite (the colour comes from them when none is given); others go into the layers
        EXR only. What is left out is derived (core/bake/pbr_texels.h). A "coverage" map only
        weights the resampling of the other maps.
    resolution: texels per side (int) or (width, height), 1..16384. margin: padding in texels.
    directory: an existing folder; every file goes there and nowhere else. name: the object's
        name, made safe for a file name (safe_file_name).
    formats: some of "exr" (the layers EXR and the PBR set as 32-bit float EXR, plus age) and
        "png" (the PBR set as 16-bit PNG, base colour sRGB). preset: None, "gltf", "unreal",
        "unity" or a sequence of them: packed PNGs (docs/baking.md).
    corner_normals: (M, 3, 3) split normals per corner (None: smooth vertex normals);
        corner_tangents: (M, 3, 4) tangent xyz + bitangent sign per corner, Blender's MikkTSpace
        ones from Mesh.calc_tangents (None: derived from the UVs, MikkTSpace-like).
    look: the look's settings, some keys of corrode.sim.look.LOOK_DEFAULTS (steel, relief,
        feature_scale, tone). metres_per_unit: object units to metres (the object's scale).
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
    settings = dict(look_settings(look))
    settings["metres_per_unit"] = check.number(metres_per_unit, "metres_per_unit", low=1e-6, high=1e6)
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
