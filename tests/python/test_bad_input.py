"""Bad input for every corrode.sim entry point: each case gives a correct result or a clear
ValueError, never a crash and never a silent wrong result.

Geometry cases run through the four functions that take a mesh (compute_fields,
simulate_seawater, simulate_atmospheric, bake_maps); UV, mask and parameter cases through the
functions that take them; layer cases through evaluate_look. A case expecting a result checks
that every output is finite, has the documented shape and lies in its documented range.
"""

import math

import numpy as np
import pytest

from corrode import sim

import shapes

SIZE = 0.1
V, T, UV = shapes.uv_plane(SIZE, 4)  # 25 vertices, 32 triangles, UVs filling [0, 1]^2
N, M = len(V), len(T)
ATMOSPHERIC_RESOLUTION = 32


# --- the entry points, each run small, each checking its result -------------------------------

def finite(a):
    return bool(np.isfinite(np.asarray(a, np.float64)).all())


def run_fields(vertices, triangles, uvs=None, **kwargs):
    options = dict(currents=[{"direction": (1, 0, 0)}], accessibility_rays=4, current_samples=4)
    options.update(kwargs)
    f = sim.compute_fields(vertices, triangles, **options)
    n = len(vertices)
    for name in sim.FIELD_NAMES:
        assert finite(f[name]), name
        assert f[name].dtype == np.float32
        assert f[name].shape == ((len(options["currents"]), n) if name == "current" else (n,)), name
    assert (f["accessibility"] >= 0).all()
    assert (np.abs(f["orientation"]) <= 1 + 1e-6).all()
    assert ((f["salt"] >= 0) & (f["salt"] <= 1)).all()
    return f


def run_seawater(vertices, triangles, uvs=None, **kwargs):
    options = dict(iterations=4, currents=[{"direction": (1, 0, 0)}], accessibility_rays=4,
                   current_samples=4, seeds=4)
    options.update(kwargs)
    r = sim.simulate_seawater(vertices, triangles, **options)
    n = len(vertices)
    for name in sim.RUST_TYPES:
        assert r[name].shape == (n,) and finite(r[name]), name
        assert ((r[name] >= 0) & (r[name] <= 1)).all(), name
    assert r["blister_height"].shape == (n,) and finite(r["blister_height"])
    assert (r["blister_height"] >= 0).all()
    age = r["age"]
    assert age.shape == (n,) and finite(age)
    assert ((age == -1) | ((age >= 0) & (age <= options["iterations"]))).all()
    assert len(r["history"]["living_apices"]) == options["iterations"]
    assert r["graph_nodes"] > 0 and math.isfinite(r["spacing"]) and r["spacing"] > 0
    return r


def run_atmospheric(vertices, triangles, uvs, **kwargs):
    options = dict(years=3, corrosivity="C4", resolution=ATMOSPHERIC_RESOLUTION, aeration=False)
    options.update(kwargs)
    r = sim.simulate_atmospheric(vertices, triangles, uvs, **options)
    n = len(vertices)
    thickness = options.get("thickness", 1.2e-3)
    for name in ("loss", "hole", "magnetite", "hematite", "goethite", "lepidocrocite", "maghemite",
                 "age", "thickness", "front"):
        assert r[name].shape == (n,) and finite(r[name]), name
    assert r["color"].shape == (n, 3) and finite(r["color"]) and (r["color"] >= 0).all()
    assert ((r["loss"] >= 0) & (r["loss"] <= thickness * (1 + 1e-5))).all()
    for name in ("hole", "magnetite", "hematite", "goethite", "lepidocrocite", "maghemite"):
        assert ((r[name] >= -1e-6) & (r[name] <= 1 + 1e-6)).all(), name
    assert ((r["age"] >= -1) & (r["age"] <= options["years"] + 1e-6)).all()
    res = options["resolution"]
    for name, plane in r["maps"].items():
        assert plane.shape == (res, res) and finite(plane), name
    report = r["report"]
    for key in ("target_mass_g", "lost_mass_g", "area_m2", "max_loss_m", "mean_loss_m"):
        assert math.isfinite(report[key]) and report[key] >= 0, key
    assert report["area_m2"] > 0 and report["texels"] > 0
    if not report["exhausted"] and not report["is_protected"]:
        assert report["lost_mass_g"] == pytest.approx(report["target_mass_g"], rel=0.05)
    return r


def run_bake(vertices, triangles, uvs, tmp_path=None, layers=None, **kwargs):
    options = dict(resolution=16, margin=2, directory=str(tmp_path), name="bad input")
    options.update(kwargs)
    if layers is None:
        layers = {"rust_loss": np.linspace(0, 1, len(vertices), dtype=np.float32)}
    out = sim.bake_maps(vertices, triangles, uvs, layers, **options)
    with open(out["exr"], "rb") as f:
        assert f.read(4) == b"\x76\x2f\x31\x01"  # OpenEXR magic number
    return out


ENTRY_POINTS = {"fields": run_fields, "seawater": run_seawater, "atmospheric": run_atmospheric,
                "bake": run_bake}


def call(entry, vertices, triangles, uvs, tmp_path, **kwargs):
    if entry == "bake":
        return run_bake(vertices, triangles, uvs, tmp_path, **kwargs)
    return ENTRY_POINTS[entry](vertices, triangles, uvs, **kwargs)


def planar_uvs(vertices, triangles):
    """Per-corner UVs from x, y over the mesh's extent."""
    v = np.asarray(vertices, np.float64)
    lo, hi = v[:, :2].min(axis=0), v[:, :2].max(axis=0)
    span = np.where(hi - lo > 0, hi - lo, 1)
    uv = (v[:, :2] - lo) / span * 0.9 + 0.05
    return np.ascontiguousarray(uv.astype(np.float32)[np.asarray(triangles)])


# --- geometry: (vertices, triangles, uvs) and the expected outcome ------------------------------

def with_vertex(value, index=7, axis=1):
    v = V.copy()
    v[index, axis] = value
    return v, T, UV


def with_index(value, dtype=np.int32):
    t = T.astype(dtype)
    t[3, 1] = value
    return V, t, UV


def appended(extra_vertices=(), extra_triangles=(), extra_uvs=None):
    v = np.concatenate([V, np.asarray(extra_vertices, np.float32).reshape(-1, 3)])
    t = np.concatenate([T, np.asarray(extra_triangles, np.int32).reshape(-1, 3)])
    if extra_uvs is None:
        extra_uvs = np.full((len(t) - M, 3, 2), 0.5, np.float32) + np.float32([[0, 0], [0.01, 0], [0, 0.01]])
    return v, t, np.concatenate([UV, np.asarray(extra_uvs, np.float32).reshape(-1, 3, 2)])


def non_manifold_edge():
    # A fin on the edge (0, 1): a third triangle on an edge two triangles already share.
    a, b = T[0][0], T[0][2]
    top = (V[a] + V[b]) / 2 + np.float32([0, 0, SIZE / 4])
    return appended([top], [(a, b, N)])


def bow_tie():
    # A second fan on the plane's corner vertex 0, pointing away from it: two sheets meet in one vertex.
    base = V[0]
    fan = [base + np.float32([-SIZE / 4, 0, 0.01]), base + np.float32([0, -SIZE / 4, 0.01])]
    return appended(fan, [(0, N, N + 1)])


def flipped_half():
    t = T.copy()
    t[::2] = t[::2, ::-1]
    uv = UV.copy()
    uv[::2] = uv[::2, ::-1]
    return V, t, uv


def tetrahedron():
    v = np.float32([[0, 0, 0], [SIZE, 0, 0], [0, SIZE, 0], [0, 0, SIZE]])
    t = np.int32([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    uv = np.float32([[[0.05, 0.05], [0.45, 0.05], [0.05, 0.45]], [[0.55, 0.05], [0.95, 0.05], [0.55, 0.45]],
                     [[0.05, 0.55], [0.45, 0.55], [0.05, 0.95]], [[0.55, 0.55], [0.95, 0.55], [0.55, 0.95]]])
    return v, t, uv


def first(count):
    return V, np.ascontiguousarray(T[:count]), np.ascontiguousarray(UV[:count])


def scaled(factor, dtype=np.float32, offset=0.0):
    v = (V.astype(np.float64) * factor + offset).astype(dtype)
    return v, T, UV


ERROR = "error"  # a ValueError is expected; the value in a case is its message pattern
GEOMETRY = {
    # name: (builder, expected) where expected is "ok", or a regex of the ValueError, or a dict
    # entry point -> either, with "*" for the rest.
    "nan_coordinate": (lambda: with_vertex(np.nan), "vertex 7 has a non-finite coordinate"),
    "inf_coordinate": (lambda: with_vertex(np.inf), "vertex 7 has a non-finite coordinate"),
    "minus_inf_coordinate": (lambda: with_vertex(-np.inf, 0, 2), "vertex 0 has a non-finite coordinate"),
    "negative_index": (lambda: with_index(-1), "negative vertex index -1"),
    "index_equal_to_vertex_count": (lambda: with_index(N), f"vertex index {N} out of range"),
    "index_beyond_32_bits": (lambda: with_index(2**40, np.int64), "out of range"),
    "most_negative_index": (lambda: with_index(-2**63, np.int64), "negative vertex index"),
    "int_positions": (lambda: (V.astype(np.int32), T, UV), "float32 or float64"),
    "float16_positions": (lambda: (V.astype(np.float16), T, UV), "float32 or float64"),
    "object_positions": (lambda: (V.astype(object), T, UV), "float32 or float64"),
    "string_positions": (lambda: ("vertices", T, UV), "float32 or float64"),
    "ragged_positions": (lambda: ([[0, 0, 0], [1, 0]], T, UV), "not an array|float32 or float64"),
    "float_indices": (lambda: (V, T.astype(np.float64), UV), "int32 or int64"),
    "uint8_indices": (lambda: (V, T.astype(np.uint8), UV), "int32 or int64"),
    "object_indices": (lambda: (V, T.astype(object), UV), "int32 or int64"),
    "string_indices": (lambda: (V, "triangles", UV), "int32 or int64"),
    "positions_n_by_2": (lambda: (np.ascontiguousarray(V[:, :2]), T, UV), r"shape \(N, 3\)"),
    "positions_n_by_3_by_1": (lambda: (V[:, :, None].copy(), T, UV), r"shape \(N, 3\)"),
    "positions_1d": (lambda: (V.reshape(-1).copy(), T, UV), r"shape \(N, 3\)"),
    "triangles_1d": (lambda: (V, T.reshape(-1).copy(), UV), r"shape \(M, 3\)"),
    "triangles_m_by_3_by_1": (lambda: (V, T[:, :, None].copy(), UV), r"shape \(M, 3\)"),
    "triangles_m_by_4": (lambda: (V, np.concatenate([T, T[:, :1]], axis=1), UV), r"shape \(M, 3\)"),
    "non_contiguous_positions": (lambda: (np.asfortranarray(V), T, UV), "ok"),
    "python_lists": (lambda: (V.astype(np.float64).tolist(), T.tolist(), UV), "ok"),
    "no_vertices": (lambda: (np.zeros((0, 3), np.float32), T, UV), "no vertices"),
    "no_triangles": (lambda: (V, np.zeros((0, 3), np.int32), np.zeros((0, 3, 2), np.float32)), "no triangles"),
    "one_triangle": (lambda: first(1), "ok"),
    "two_triangles": (lambda: first(2), "ok"),
    "closed_tetrahedron": (tetrahedron, "ok"),
    "all_zero_area": (lambda: (np.zeros_like(V), T, UV),
                      {"fields": "ok", "bake": "ok", "seawater": "no area|no extent",
                       "atmospheric": "no area|covers no texel|no texel"}),
    "collinear_vertices": (lambda: (np.stack([V[:, 0], V[:, 0], V[:, 0]], axis=1).copy(), T, UV),
                           {"fields": "ok", "bake": "ok", "seawater": "no area|no extent",
                            "atmospheric": "no area|covers no texel|no texel"}),
    "one_zero_area_triangle": (lambda: appended([V[0], V[1]], [(0, N, N + 1)]), "ok"),
    "repeated_vertex_triangle": (lambda: appended([], [(0, 0, 1)]), "ok"),
    "duplicate_triangles": (lambda: (V, np.concatenate([T, T]), np.concatenate([UV, UV])), "ok"),
    "non_manifold_edge": (non_manifold_edge, "ok"),
    "non_manifold_vertex": (bow_tie, "ok"),
    "isolated_vertices": (lambda: appended([[5, 5, 5], [-5, 2, 1]]), "ok"),
    "inconsistent_winding": (flipped_half, "ok"),
    "open_boundary": (lambda: (V, T, UV), "ok"),
    "size_1e9": (lambda: scaled(1e10), "ok"),
    "offset_1e9_float64": (lambda: scaled(10.0, np.float64, 1e9), "ok"),
    "offset_1e9_float32_collapses": (lambda: scaled(1.0, np.float32, 1e9),
                                     {"fields": "ok", "bake": "ok", "seawater": "no area|no extent",
                                      "atmospheric": "no area|covers no texel|no texel"}),
    "size_1e-9": (lambda: scaled(1e-8), "ok"),
    "float64_beyond_float32": (lambda: scaled(1e300, np.float64), "vertex 0 has a coordinate beyond 1e\\+15 m"),
    "size_1e15": (lambda: scaled(1e16), "ok"),
    "size_1e20": (lambda: scaled(1e21), "coordinate beyond 1e\\+15 m"),
    "float32_size_1e36": (lambda: scaled(1e36), "coordinate beyond 1e\\+15 m"),
}


def expected_for(expected, entry):
    if isinstance(expected, dict):
        return expected.get(entry, expected.get("*", "ok"))
    return expected


@pytest.mark.parametrize("entry", list(ENTRY_POINTS))
@pytest.mark.parametrize("case", list(GEOMETRY))
def test_geometry(case, entry, tmp_path):
    builder, expected = GEOMETRY[case]
    vertices, triangles, uvs = builder()
    if entry in ("atmospheric", "bake") and isinstance(triangles, np.ndarray) and triangles.ndim == 2 \
            and triangles.shape[1] == 3 and len(uvs) != len(triangles):
        uvs = planar_uvs(vertices, triangles)
    want = expected_for(expected, entry)
    if want == "ok":
        call(entry, vertices, triangles, uvs, tmp_path)
    else:
        with pytest.raises(ValueError, match=want):
            call(entry, vertices, triangles, uvs, tmp_path)


def test_isolated_vertices_stay_clean_and_finite():
    v, t, uv = appended([[5, 5, 5], [-5, 2, 1]])
    r = run_atmospheric(v, t, uv, years=20)
    assert r["loss"][N:].tolist() == [0, 0] and r["age"][N:].tolist() == [-1, -1]
    s = run_seawater(v, t)
    assert s["age"][N:].tolist() == [-1, -1]
    f = run_fields(v, t)
    assert f["curvature_mean"][N:].tolist() == [0, 0]


def test_duplicate_triangles_are_surface_twice_and_reported_as_overlap():
    # Each face is surface the air reaches: a doubled face doubles the area (and the mass the law
    # removes), and its texels are reported as overlapping, the warning a host shows.
    single = run_atmospheric(V, T, UV)["report"]
    double = run_atmospheric(V, np.concatenate([T, T]), np.concatenate([UV, UV]))["report"]
    assert double["area_m2"] == pytest.approx(2 * single["area_m2"], rel=1e-6)
    assert double["overlapping_texels"] > double["texels"] / 2  # all but centres on edges
    assert single["overlapping_texels"] == 0


def test_scale_does_not_change_the_walk():
    small = run_atmospheric(*scaled(1e-8), corrosivity=(100.0, 0.5), thickness=1)["report"]
    large = run_atmospheric(*scaled(1e10), corrosivity=(100.0, 0.5), thickness=1)["report"]
    assert small["area_m2"] == pytest.approx((SIZE * 1e-8) ** 2, rel=0.02)
    assert large["area_m2"] == pytest.approx((SIZE * 1e10) ** 2, rel=0.02)
    assert small["corroded_area_m2"] / small["area_m2"] == pytest.approx(
        large["corroded_area_m2"] / large["area_m2"], abs=0.02)


# --- UVs (simulate_atmospheric, bake_maps) ----------------------------------------------------

def uv_with(value, triangle=5, corner=1, axis=0):
    uv = UV.copy()
    uv[triangle, corner, axis] = value
    return uv


UV_CASES = {
    "missing": (None, {"atmospheric": "no uvs|UV layout", "bake": "uvs"}),
    "nan": (uv_with(np.nan), {"atmospheric": "triangle 5 has a non-finite UV", "bake": "non-finite"}),
    "inf": (uv_with(np.inf), {"atmospheric": "non-finite UV", "bake": "non-finite"}),
    "all_zero": (np.zeros_like(UV), {"atmospheric": "covers no texel|no texel", "bake": "ok"}),
    "degenerate_lines": (np.repeat(UV[:, :1], 3, axis=1).copy(), {"atmospheric": "covers no texel|no texel",
                                                                 "bake": "ok"}),
    "overlapping": (np.broadcast_to(UV[:1], UV.shape).copy(), {"atmospheric": "ok", "bake": "ok"}),
    "outside_unit_square": (UV + np.float32(3.0), {"atmospheric": "covers no texel|no texel", "bake": "ok"}),
    "half_outside": (UV * np.float32(2.0) - np.float32(0.5), {"atmospheric": "ok", "bake": "ok"}),
    "far_outside": (uv_with(1e27), {"atmospheric": "beyond", "bake": "ok"}),
    "per_vertex_shape": (np.ascontiguousarray(V[:, :2]), {"atmospheric": r"shape \(M, 3, 2\)", "bake": "shape"}),
    "flat": (UV.reshape(-1).copy(), {"atmospheric": r"shape \(M, 3, 2\)", "bake": "shape"}),
    "too_few_triangles": (UV[:-1].copy(), {"atmospheric": "triangles, the mesh", "bake": "shape"}),
    "int_dtype": (UV.astype(np.int32), {"atmospheric": "float32 or float64", "bake": "float"}),
    "object_dtype": (UV.astype(object), {"atmospheric": "float32 or float64", "bake": "float"}),
    "string": ("uvs", {"atmospheric": "float32 or float64", "bake": "float"}),
}


@pytest.mark.parametrize("entry", ["atmospheric", "bake"])
@pytest.mark.parametrize("case", list(UV_CASES))
def test_uvs(case, entry, tmp_path):
    uvs, expected = UV_CASES[case]
    want = expected[entry]
    if want == "ok":
        call(entry, V, T, uvs, tmp_path)
    else:
        with pytest.raises(ValueError, match=want):
            call(entry, V, T, uvs, tmp_path)


def test_overlapping_uvs_are_reported():
    r = run_atmospheric(V, T, np.broadcast_to(UV[:1], UV.shape).copy())
    assert r["report"]["overlapping_texels"] > 0


# --- painted masks (simulate_atmospheric) and layers (bake_maps) ------------------------------

MASKS = {
    "scratch_too_short": ("scratch", np.ones(N - 1, np.float32), "one value per vertex"),
    "scratch_too_long": ("scratch", np.ones(N + 1, np.float32), "one value per vertex"),
    "scratch_2d": ("scratch", np.ones((N, 1), np.float32), "one value per vertex"),
    "scratch_scalar": ("scratch", np.float32(2), "one value per vertex"),
    "scratch_nan": ("scratch", np.r_[np.ones(N - 1), np.nan], "vertex 24 has nan"),
    "scratch_below_one": ("scratch", np.full(N, 0.5), ">= 1"),
    "scratch_strings": ("scratch", np.array(["a"] * N), "array of numbers"),
    "scratch_ints_ok": ("scratch", np.full(N, 2, np.int64), "ok"),
    "scratch_huge": ("scratch", np.r_[np.ones(N - 1), 1e30], r"k_str must be in \[1, 1e6\]"),
    "scratch_largest_ok": ("scratch", np.r_[np.ones(N - 1), 1e6], "ok"),
    "grease_zero": ("grease", np.zeros(N), "> 0"),
    "grease_above_one": ("grease", np.full(N, 1.5), "<= 1"),
    "grease_inf": ("grease", np.r_[np.ones(N - 1), np.inf], "finite"),
    "grease_wrong_length": ("grease", np.ones(2 * N), "one value per vertex"),
    "grease_list_ok": ("grease", [0.5] * N, "ok"),
}


@pytest.mark.parametrize("case", list(MASKS))
def test_masks(case):
    key, mask, want = MASKS[case]
    if want == "ok":
        run_atmospheric(V, T, UV, **{key: mask})
    else:
        with pytest.raises(ValueError, match=want):
            run_atmospheric(V, T, UV, **{key: mask})


LAYERS = {
    "too_short": ({"rust_loss": np.zeros(N - 1, np.float32)}, "shape"),
    "too_long": ({"rust_loss": np.zeros(N + 1, np.float32)}, "shape"),
    "two_dimensional": ({"rust_loss": np.zeros((N, 1), np.float32)}, "shape"),
    "nan": ({"rust_loss": np.r_[np.zeros(N - 1), np.nan]}, "non-finite"),
    "int_values": ({"rust_loss": np.zeros(N, np.int32)}, "float"),
    "strings": ({"rust_loss": np.array(["x"] * N)}, "float"),
    "empty_dict": ({}, "non-empty"),
    "not_a_dict": ([np.zeros(N)], "non-empty dict"),
    "bad_name": ({"rust loss!": np.zeros(N, np.float32)}, "letters, digits"),
    "float64_ok": ({"rust_loss": np.linspace(-5, 5, N)}, "ok"),
    "huge_values_ok": ({"rust_loss": np.full(N, 3e38, np.float32)}, "ok"),
}


@pytest.mark.parametrize("case", list(LAYERS))
def test_bake_layers(case, tmp_path):
    layers, want = LAYERS[case]
    if want == "ok":
        run_bake(V, T, UV, tmp_path, layers=layers)
    else:
        with pytest.raises(ValueError, match=want):
            run_bake(V, T, UV, tmp_path, layers=layers)


# --- absurd parameters --------------------------------------------------------------------------

PARAMETERS = [
    # (entry, keyword arguments, expected)
    ("fields", dict(accessibility_rays=0), r"accessibility_rays must be in \[1"),
    ("fields", dict(accessibility_rays=-5), r"accessibility_rays must be in \[1"),
    ("fields", dict(accessibility_rays=2.5), "must be an integer"),
    ("fields", dict(current_samples=0), r"current_samples must be in \[1"),
    ("fields", dict(current_samples=10**12), r"current_samples must be in \[1"),
    ("fields", dict(salt_scale=0), "salt_scale must be >"),
    ("fields", dict(salt_scale=-1), "salt_scale must be >"),
    ("fields", dict(salt_scale=float("nan")), "salt_scale must be finite"),
    ("fields", dict(salt_scale=1e-30), "ok"),
    ("fields", dict(salt_scale=1e30), "ok"),
    ("fields", dict(curvature_radius=-1), "curvature_radius must be >="),
    ("fields", dict(curvature_radius=float("inf")), "curvature_radius must be finite"),
    ("fields", dict(curvature_radius=1e6), "ok"),
    ("fields", dict(max_accessibility=0), "max_accessibility must be >"),
    ("fields", dict(max_accessibility=float("nan")), "max_accessibility must be finite"),
    ("fields", dict(up=(0, 0, 0)), "zero vector"),
    ("fields", dict(up=(float("nan"), 0, 1)), "three finite numbers"),
    ("fields", dict(up="up"), "three"),
    ("fields", dict(up=(1e-300, 0, 0)), "ok"),
    ("fields", dict(up=(1e300, 0, 1e300)), "ok"),
    ("fields", dict(currents=[{"direction": (0, 1e-300, 0)}]), "ok"),
    ("fields", dict(seed=-1), r"seed must be in \[0"),
    ("fields", dict(seed=2**64), r"seed must be in \[0"),
    ("fields", dict(seed=2**64 - 1), "ok"),
    ("fields", dict(seed=1.5), "seed must be an integer"),
    ("fields", dict(seed=True), "seed must be an integer"),
    ("fields", dict(threads=0), r"threads must be in \[1"),
    ("fields", dict(progress="yes"), "progress must be callable"),
    ("fields", dict(currents=[{"direction": (0, 0, 0)}]), "zero vector"),
    ("fields", dict(currents=[{"direction": (1, 0, 0), "spread": 90}]), "spread"),
    ("fields", dict(currents=[{"direction": (1, 0, 0), "intensity": -1}]), "intensity"),
    ("fields", dict(currents=[{"direction": (1, 0, 0), "intensity": float("nan")}]), "intensity"),
    ("fields", dict(currents=[{"direction": (1, 0, 0), "speed": 1}]), "unknown keys"),
    ("fields", dict(currents=[(1, 0, 0)]), "must be a dict"),
    ("fields", dict(currents="north"), "must be a sequence"),
    ("fields", dict(occluders=[(V, T[:, :2])]), r"occluders\[0\] triangles must have shape"),
    ("fields", dict(occluders=[V]), r"occluders\[0\]"),
    ("seawater", dict(iterations=-1), r"iterations must be in \[0"),
    ("seawater", dict(iterations=10**9), r"iterations must be in \[0"),
    ("seawater", dict(iterations=2.0), "iterations must be an integer"),
    ("seawater", dict(iterations=0), "ok"),
    ("seawater", dict(seed=2**64), r"seed must be in \[0"),
    ("seawater", dict(seed=2**64 - 1), "ok"),
    ("seawater", dict(seeds=0), r"seeds must be in \[1"),
    ("seawater", dict(seeds=10**6), "ok"),
    ("seawater", dict(frequency=0), "frequency must be >"),
    ("seawater", dict(frequency=0.3), "frequency must be 1/q"),
    ("seawater", dict(frequency=float("nan")), "frequency must be finite"),
    ("seawater", dict(steady=3), r"steady must be in \[0"),
    ("seawater", dict(steady=0, currents=()), "steady"),
    ("seawater", dict(spacing=-1), "spacing must be >"),
    ("seawater", dict(spacing=float("inf")), "spacing must be finite"),
    ("seawater", dict(spacing=1e-9), "too small"),
    ("seawater", dict(spacing=1e9), "too coarse for this mesh"),
    ("seawater", dict(spacing=SIZE / 5), "ok"),
    ("seawater", dict(feedback=float("nan")), "feedback must be finite"),
    ("seawater", dict(feedback=-0.1), "feedback must be >="),
    ("seawater", dict(feedback_radius=0), "feedback_radius must be >"),
    ("seawater", dict(lifespan=0), r"lifespan must be in \[1"),
    ("seawater", dict(seed_quantile=1.5), "seed_quantile must be <="),
    ("seawater", dict(seed_quantile=1.0), "ok"),
    ("seawater", dict(torpid_steps=0), r"torpid_steps must be in \[1"),
    ("seawater", dict(bud_steps=0), r"bud_steps must be in \[1"),
    ("seawater", dict(blister_lifespan=-1), r"blister_lifespan must be in \[1"),
    ("seawater", dict(crack_lifespan=-1), r"crack_lifespan must be in \[0"),
    ("seawater", dict(torpid_episodes=-1), r"torpid_episodes must be in \[0"),
    ("seawater", dict(trigger_deviations=float("nan")), "trigger_deviations must be finite"),
    ("seawater", dict(pit_trigger_deviations=-1), "pit_trigger_deviations must be >="),
    ("seawater", dict(weights=[[float("nan")] * 6] * 6), "weights|finite"),
    ("seawater", dict(weights=[[1] * 6] * 5), "weights|rows"),
    ("seawater", dict(blister_scale=float("inf")), "blister_scale must be finite"),
    ("atmospheric", dict(years=-1), "years must be >"),
    ("atmospheric", dict(years=0), "years must be >"),
    ("atmospheric", dict(years=float("nan")), "years must be finite"),
    ("atmospheric", dict(years=1e6), "years must be <="),
    ("atmospheric", dict(years=1000), "ok"),
    ("atmospheric", dict(resolution=65536), r"resolution must be in \[8"),
    ("atmospheric", dict(resolution=0), r"resolution must be in \[8"),
    ("atmospheric", dict(resolution=-32), r"resolution must be in \[8"),
    ("atmospheric", dict(resolution=32.0), "resolution must be an integer"),
    ("atmospheric", dict(resolution=8), "ok"),
    ("atmospheric", dict(thickness=0), "thickness must be >"),
    ("atmospheric", dict(thickness=-1e-3), "thickness must be >"),
    ("atmospheric", dict(thickness=float("nan")), "thickness must be finite"),
    ("atmospheric", dict(thickness=1e-9, years=20), "ok"),
    ("atmospheric", dict(start_points=0), r"start_points must be in \[1"),
    ("atmospheric", dict(start_points=-3), r"start_points must be in \[1"),
    ("atmospheric", dict(start_points=10**6), "ok"),
    ("atmospheric", dict(seed=2**64), r"seed must be in \[0"),
    ("atmospheric", dict(seed=-1), r"seed must be in \[0"),
    ("atmospheric", dict(seed=2**64 - 1), "ok"),
    ("atmospheric", dict(time_step=0), "time_step must be >"),
    ("atmospheric", dict(time_step=float("nan")), "time_step must be finite"),
    ("atmospheric", dict(time_step=1e-3, years=1), "ok"),
    ("atmospheric", dict(corrosivity="C9"), "unknown class"),
    ("atmospheric", dict(corrosivity=""), "unknown class"),
    ("atmospheric", dict(corrosivity=(float("nan"), 0.5)), "corrosivity k"),
    ("atmospheric", dict(corrosivity=(100, 0)), "corrosivity n"),
    ("atmospheric", dict(corrosivity=(100, 0.5, 1)), "class name, a"),
    ("atmospheric", dict(corrosivity=None), "class name, a"),
    ("atmospheric", dict(corrosivity={"temperature": 10}), "climate needs"),
    ("atmospheric", dict(corrosivity={"temperature": 10, "humidity": 200, "so2": 1, "chloride": 1}),
     "humidity"),
    ("atmospheric", dict(corrosivity={"temperature": 100, "humidity": 50, "so2": 1, "chloride": 1}),
     "temperature"),
    ("atmospheric", dict(mode="rusty"), "mode must be one of"),
    ("atmospheric", dict(mode="pitting", pitting_factor=0.5), "pitting_factor must be >="),
    ("atmospheric", dict(pit_share=float("nan")), "pit_share must be finite"),
    ("atmospheric", dict(mode="pitting", pitting_factor=1e4), "pitting_factor must be <= 1000"),
    ("atmospheric", dict(mode="pitting", pit_share=1.0, pitting_factor=1000, years=20), "ok"),
    ("atmospheric", dict(thickness=5), "thickness must be <= 1"),
    ("atmospheric", dict(max_galvanic_factor=1e6), "max_galvanic_factor must be <="),
    ("atmospheric", dict(nobility="unobtainium"), "unknown metal"),
    ("atmospheric", dict(nobility=float("nan")), "nobility must be finite"),
    ("atmospheric", dict(k_ext=0), "k_ext must be >="),
    ("atmospheric", dict(k_ext=float("inf")), "k_ext must be finite"),
    ("atmospheric", dict(max_galvanic_factor=0.5), "max_galvanic_factor must be >="),
    ("atmospheric", dict(contact_tolerance=-1), "contact_tolerance must be >"),
    ("atmospheric", dict(aeration=True, aeration_jump=0), "aeration_jump must be >"),
    ("atmospheric", dict(aeration=True, aeration_distance=float("nan")), "aeration_distance must be finite"),
    ("atmospheric", dict(partners=[(V, T)]), r"partners\[0\]"),
    ("atmospheric", dict(partners=[{"vertices": V, "triangles": T}]), r"partners\[0\] needs"),
    ("atmospheric", dict(partners=[(V, T, "copper")]), "ok"),
    ("atmospheric", dict(partners=[(V, -T, "copper")]), r"partners\[0\] triangles: negative"),
    ("atmospheric", dict(threads=-1), r"threads must be in \[1"),
    ("bake", dict(resolution=65536), r"resolution must be in \[1"),
    ("bake", dict(resolution=0), r"resolution must be in \[1"),
    ("bake", dict(resolution=(16, 0)), r"resolution must be in \[1"),
    ("bake", dict(resolution=16.0), "resolution must be an integer"),
    ("bake", dict(resolution=(1, 1)), "ok"),
    ("bake", dict(margin=-1), r"margin must be in \[0"),
    ("bake", dict(margin=10**6), r"margin must be in \[0"),
    ("bake", dict(margin=4096), "ok"),
    ("bake", dict(formats=("png", "jpeg")), "formats must be"),
    ("bake", dict(directory="/nonexistent/corrode"), "not an existing folder"),
    ("bake", dict(name="../../escape"), "ok"),
    ("bake", dict(threads=0), r"threads must be in \[1"),
]


@pytest.mark.parametrize("entry, kwargs, want", PARAMETERS,
                         ids=[f"{e}-{'-'.join(f'{k}={v!r}'[:40] for k, v in kw.items())}" for e, kw, _ in PARAMETERS])
def test_parameters(entry, kwargs, want, tmp_path):
    if want == "ok":
        out = call(entry, V, T, UV, tmp_path, **kwargs)
        if entry == "bake":
            assert out["exr"].startswith(str(tmp_path))
    else:
        with pytest.raises(ValueError, match=want):
            call(entry, V, T, UV, tmp_path, **kwargs)


def test_thin_sheet_is_eaten_through_without_losing_mass():
    r = run_atmospheric(V, T, UV, thickness=1e-9, years=20)
    assert r["report"]["exhausted"]
    assert r["report"]["holes"] == r["report"]["texels"]
    assert r["report"]["lost_mass_g"] <= r["report"]["target_mass_g"] * (1 + 1e-9)


# --- the look ---------------------------------------------------------------------------------------

ONES = np.ones(N, np.float32)
POSITIONS = np.random.default_rng(3).uniform(-0.1, 0.1, (N, 3)).astype(np.float32)
LOOK_CASES = {
    "nan": ({"front": np.r_[ONES[:-1], np.nan]}, {}, "non-finite"),
    "inf": ({"pit": np.r_[ONES[:-1], -np.inf]}, {}, "non-finite"),
    "wrong_length": ({"thickness": ONES[:-1]}, {}, "values"),
    "colour_not_rgb": ({"color": np.ones((N, 2), np.float32)}, {}, "values"),
    "unknown_layer": ({"rust_magnetite": ONES}, {}, "unknown layer"),
    "unknown_setting": ({}, dict(look={"shine": 1}), "unknown keys"),
    "relief_negative": ({}, dict(look={"relief": -1}), "relief"),
    "tone_beyond_one": ({}, dict(look={"tone": 2}), "tone"),
    "feature_scale_zero": ({}, dict(look={"feature_scale": 0}), "feature_scale"),
    "steel_unknown": ({}, dict(look={"steel": "chrome"}), "steel"),
    "look_not_a_dict": ({}, dict(look="rusty"), "dict"),
    "numbers_for_all": ({"front": 0.01, "thickness": 1e-4, "color": (0.1, 0.05, 0.02)}, {}, "ok"),
    "float64_ok": ({"front": np.linspace(-0.02, 0.02, N)}, {}, "ok"),
    "every_layer": ({name: ONES * 1e-3 for name in ("front", "thickness", "loss", "hole", "pit", "crack", "blister",
                                                    "deposit", "onset")}, {}, "ok"),
}


@pytest.mark.parametrize("case", list(LOOK_CASES))
def test_evaluate_look(case):
    state, kwargs, want = LOOK_CASES[case]
    if want == "ok":
        out = sim.evaluate_look(POSITIONS, state, **kwargs)
        assert out["base_color"].shape == (N, 3) and finite(out["base_color"])
        for name in ("roughness", "metallic", "alpha", "rust"):
            assert ((out[name] >= 0) & (out[name] <= 1)).all(), name
    else:
        with pytest.raises(ValueError, match=want):
            sim.evaluate_look(POSITIONS, state, **kwargs)
