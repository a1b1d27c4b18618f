"""simulate_atmospheric: the atmospheric model of seed 001 end to end (sect. 2.3, 3.1, 3.2)."""

import math

import numpy as np
import pytest

from corrode import _native, sim
from corrode.sim import validation as check

import shapes

RHO = 7.87e6  # g/m^3, iron (ATMOSPHERIC-WALK.md)
TABLE3 = {"very low": (5.5, 0.565), "low": (100.4, 0.441), "medium": (274.6, 0.516),
          "high": (477.4, 0.638), "very high": (954.8, 0.789)}  # seed 001 Table 3
# ISO 9223 first-year loss of carbon steel per class, g/(m^2 a) (physics.md).
ISO_BANDS = {"C1": (0, 10), "C2": (10, 200), "C3": (200, 400), "C4": (400, 650), "C5": (650, 1500),
             "CX": (1500, 5500)}
B_STEEL = 0.523
PLANE_SIZE = 0.1
PLANE = shapes.uv_plane(PLANE_SIZE, 8)
FAST = dict(resolution=128, aeration=False)


def iso9224_mass(first_year_g, years, b=B_STEEL):
    """ISO 9224: D = r t^b up to 20 a, then linear with the slope at 20 a (physics.md)."""
    if years <= 20:
        return first_year_g * years ** b
    return first_year_g * (20 ** b + b * 20 ** (b - 1) * (years - 20))


def run(mesh=PLANE, **kwargs):
    options = dict(FAST)
    options.update(kwargs)
    return sim.simulate_atmospheric(*mesh, **options)


def surface(maps):
    return maps["coverage"] > 0


# --- the law and the mass balance (sect. 2.3, 3.2) -------------------------------------------

@pytest.mark.parametrize("years", [1, 5, 10, 30])
@pytest.mark.parametrize("name", list(TABLE3))
def test_table3_classes_remove_exactly_w_of_t_times_area(name, years):
    k, n = TABLE3[name]
    w = k * years ** n
    r = run(years=years, corrosivity=name, thickness=0.05)["report"]
    assert r["area_m2"] == pytest.approx(PLANE_SIZE ** 2, rel=0.02)
    assert r["target_mass_g"] == pytest.approx(w * r["area_m2"], rel=1e-6)
    assert r["lost_mass_g"] == pytest.approx(w * r["area_m2"], rel=0.02)
    assert r["lost_mass_g"] == pytest.approx(w * PLANE_SIZE ** 2, rel=0.02)
    assert not r["exhausted"]
    assert r["galvanic_factor"] == 1 and not r["is_protected"]


@pytest.mark.parametrize("years", [1, 5, 10, 30])
@pytest.mark.parametrize("name", list(ISO_BANDS))
def test_iso9223_classes_follow_iso9224_with_a_first_year_loss_inside_the_class(name, years):
    first_year = sim.expected_loss(name, 1)["mass_g_per_m2"]
    low, high = ISO_BANDS[name]
    assert low < first_year <= high
    w = iso9224_mass(first_year, years)
    r = run(years=years, corrosivity=name, thickness=0.05)["report"]
    assert r["target_mass_g"] == pytest.approx(w * r["area_m2"], rel=1e-6)
    assert r["lost_mass_g"] == pytest.approx(w * PLANE_SIZE ** 2, rel=0.02)
    assert not r["exhausted"]


def test_a_custom_power_law_and_a_climate_drive_the_run():
    r = run(years=4, corrosivity=(200.0, 0.5), thickness=0.05)["report"]
    assert r["lost_mass_g"] == pytest.approx(200.0 * 2 * PLANE_SIZE ** 2, rel=0.02)
    climate = {"temperature": 12.0, "humidity": 75.0, "so2": 10.0, "chloride": 20.0}
    f_st = -0.054 * (12 - 10)
    rate_um = (1.77 * 10 ** 0.52 * math.exp(0.020 * 75 + f_st)
               + 0.102 * 20 ** 0.62 * math.exp(0.033 * 75 + 0.040 * 12))  # ISO 9223 dose-response
    assert _native.dose_response_um_per_year(12.0, 75.0, 10.0, 20.0) == pytest.approx(rate_um, rel=1e-9)
    r = run(years=25, corrosivity=climate, thickness=0.05)["report"]
    w = iso9224_mass(rate_um * 1e-6 * RHO, 25)
    assert r["lost_mass_g"] == pytest.approx(w * PLANE_SIZE ** 2, rel=0.02)


def test_expected_loss_is_the_law_in_mass_and_thickness():
    e = sim.expected_loss("medium", 10)
    assert e["mass_g_per_m2"] == pytest.approx(274.6 * 10 ** 0.516, rel=1e-9)
    assert e["thickness_m"] == pytest.approx(e["mass_g_per_m2"] / RHO, rel=1e-9)
    assert "274.6" in e["law"]
    assert sim.expected_loss("Very High", 0)["mass_g_per_m2"] == 0
    assert sim.corrosion_law("c4") == ("named", "C4")
    assert sim.corrosion_law((3, 0.5)) == ("power", 3.0, 0.5)
    law = sim.corrosion_law("low")
    years = _native.corrosion_law_years(law, _native.corrosion_law_mass(law, 7.5))
    assert years == pytest.approx(7.5, rel=1e-9)


def test_the_galvanic_series_runs_from_magnesium_to_gold():
    series = sim.galvanic_series()
    assert series[0] == "magnesium" and series[-1] == "gold"
    assert _native.metal_nobility("steel") == series.index("carbon steel")
    assert _native.metal_nobility("Stainless Steel") > _native.metal_nobility("zinc")


# --- what the walk leaves (sect. 3.2) --------------------------------------------------------

@pytest.fixture(scope="module")
def uniform_run():
    return run(years=10, corrosivity="C4", thickness=0.05, seed=3)


def test_outputs_have_the_documented_shapes_names_and_ranges(uniform_run):
    n = len(PLANE[0])
    for name in sim.atmospheric.VERTEX_LAYERS:
        values = uniform_run[name]
        assert values.shape == ((n, 3) if name == "color" else (n,)) and values.dtype == np.float32, name
    maps = uniform_run["maps"]
    assert set(maps) == set(sim.atmospheric.VERTEX_LAYERS) - {"color", "thickness"} | {"through", "coverage"}
    # The look's state: rust stands thicker than the steel it ate; the front is positive on rust.
    rusted_vertices = uniform_run["age"] >= 0
    assert (uniform_run["thickness"][rusted_vertices] > 2 * uniform_run["loss"][rusted_vertices]).all()
    assert (uniform_run["front"][rusted_vertices] > 0).all() and (uniform_run["front"][~rusted_vertices] < 0).all()
    assert (maps["through"] >= 0.45 * maps["loss"] / 0.05 - 1e-6).all() and (maps["through"] <= 1).all()
    for name, image in maps.items():
        assert image.shape == (128, 128) and image.dtype == np.float32, name
    rusted = maps["loss"] > 0
    oxides = sum(maps[o] for o in ("magnetite", "hematite", "goethite", "lepidocrocite", "maghemite"))
    np.testing.assert_allclose(oxides[rusted], 1.0, atol=1e-4)
    assert (oxides[~rusted] == 0).all()
    assert (maps["age"][rusted] >= 0).all() and (maps["age"][rusted] <= 10 + 1e-6).all()
    assert (maps["age"][~rusted] == -1).all()
    assert (maps["front"][rusted] > 0).all() and (maps["front"][surface(maps) & ~rusted] < 0).all()
    report = uniform_run["report"]
    assert set(report) == {
        "target_mass_g", "lost_mass_g", "area_m2", "corroded_area_m2", "hole_area_m2", "galvanic_factor",
        "is_protected", "start_points", "initial_start_points", "holes", "steps", "texels", "seam_links",
        "overlapping_texels", "contact_faces", "aeration_faces", "max_loss_m", "mean_loss_m", "exhausted", "law"}
    assert report["holes"] == 0
    texel_area = report["area_m2"] / report["texels"]
    assert maps["loss"].sum() * texel_area * RHO == pytest.approx(report["lost_mass_g"], rel=0.02)
    assert report["initial_start_points"] >= 1 and report["start_points"] >= report["initial_start_points"]


def test_pitting_concentrates_the_same_mass_in_deep_pits():
    kwargs = dict(years=5, corrosivity="C3", thickness=0.05, seed=1)
    uniform = run(mode="uniform", **kwargs)["report"]
    pitting = run(mode="pitting", **kwargs)["report"]
    assert pitting["lost_mass_g"] == pytest.approx(uniform["lost_mass_g"], rel=0.02)
    uniform_ratio = uniform["max_loss_m"] / uniform["mean_loss_m"]
    pitting_ratio = pitting["max_loss_m"] / pitting["mean_loss_m"]
    # Pits dig the pitting factor (10) deeper than their neighbours: the deepest stand several
    # times further below the mean than anything in uniform mode.
    assert pitting_ratio > 5 * uniform_ratio, (uniform_ratio, pitting_ratio)


@pytest.mark.parametrize("mode", ["uniform", "pitting"])
def test_thinner_sheets_hole_sooner_and_only_where_the_loss_reaches_the_thickness(mode):
    holes = []
    for thickness in (0.2e-3, 0.5e-3, 1.2e-3):
        result = run(years=10, corrosivity="C5", thickness=thickness, mode=mode, seed=2)
        maps, report = result["maps"], result["report"]
        through = maps["loss"] >= np.float32(thickness) * (1 - 1e-6)
        np.testing.assert_array_equal(maps["hole"] == 1, through & surface(maps))
        assert (maps["loss"] <= np.float32(thickness) * (1 + 1e-6)).all()
        assert report["holes"] == int((maps["hole"] == 1).sum())
        if report["exhausted"]:  # eaten through everywhere before w(T): all the metal there was
            assert report["holes"] == report["texels"]
            assert report["lost_mass_g"] == pytest.approx(thickness * report["area_m2"] * RHO, rel=1e-6)
            assert report["lost_mass_g"] < report["target_mass_g"]
        holes.append(report["holes"])
    assert holes[0] > 0
    assert holes[0] > holes[1] >= holes[2], holes


def test_a_thin_sheet_is_holed_after_fewer_years_than_a_thick_one():
    def first_hole_year(thickness):  # the first year a hole shows (the maps' through above 1/2)
        for years in (1, 2, 4, 8, 16, 32):
            if (run(years=years, corrosivity="C5", thickness=thickness, seed=4)["maps"]["through"] > 0.5).any():
                return years
        return math.inf
    assert first_hole_year(0.1e-3) < first_hole_year(1.0e-3)


# --- starting points (sect. 3.1) -------------------------------------------------------------

def corroded_share(maps, region):
    rusted = (maps["loss"] > 0) & region
    return rusted.sum() / max(1, (surface(maps) & region).sum())


def u_of_texels(shape):
    return (np.arange(shape[1]) + 0.5)[None, :].repeat(shape[0], axis=0) / shape[1]


SHORT = dict(years=0.2, corrosivity="C3", thickness=0.05, start_points=3, add_start_points=False)


def test_painted_scratches_attract_starting_points():
    v = PLANE[0]
    scratch = np.where(v[:, 0] < -PLANE_SIZE / 4, 100.0, 1.0)  # the strip u < 0.25
    inside = outside = 0.0
    for seed in range(4):
        maps = run(scratch=scratch, seed=seed, **SHORT)["maps"]
        u = u_of_texels(maps["loss"].shape)
        inside += corroded_share(maps, u < 0.2)
        outside += corroded_share(maps, u > 0.4)
    assert inside > 5 * outside, (inside, outside)


def test_grease_repels_starting_points():
    v = PLANE[0]
    grease = np.where(v[:, 0] < 0, 0.01, 1.0)  # the half u < 0.5
    inside = outside = 0.0
    for seed in range(4):
        maps = run(grease=grease, seed=seed, **SHORT)["maps"]
        u = u_of_texels(maps["loss"].shape)
        inside += corroded_share(maps, u < 0.4)
        outside += corroded_share(maps, u > 0.6)
    assert outside > 3 * inside, (inside, outside)


@pytest.fixture(scope="module")
def plate_and_bolt():
    return shapes.plate_and_bolt()


def test_a_bolt_on_a_nobler_plate_corrodes_faster_at_the_contact(plate_and_bolt):
    (pv, pt, _), (bv, bt, buv, _) = plate_and_bolt
    plate = {"vertices": pv, "triangles": pt, "nobility": "stainless steel"}
    options = dict(years=0.2, corrosivity="C3", thickness=0.05, start_points=5, add_start_points=False,
                   resolution=256, aeration=False)
    lone = sim.simulate_atmospheric(bv, bt, buv, seed=1, **options)
    result = sim.simulate_atmospheric(bv, bt, buv, partners=[plate], seed=1, **options)
    report = result["report"]
    assert report["contact_faces"] > 0
    assert report["galvanic_factor"] == pytest.approx(20)  # plate/bolt area 40, clamped at 20
    assert report["lost_mass_g"] == pytest.approx(20 * lone["report"]["lost_mass_g"], rel=0.02)
    near, far = bv[:, 2] <= 0.005, bv[:, 2] >= 0.015
    assert result["loss"][near].mean() > 3 * result["loss"][far].mean(), (
        result["loss"][near].mean(), result["loss"][far].mean())
    unclamped = sim.simulate_atmospheric(bv, bt, buv, partners=[(pv, pt, 10)], max_galvanic_factor=1000,
                                         seed=1, **options)
    plate_area, bolt_area = PLATE_AREA, BOLT_AREA
    assert unclamped["report"]["galvanic_factor"] == pytest.approx(plate_area / bolt_area, rel=0.01)


PLATE_AREA = 0.2 * 0.2
BOLT_AREA = 2 * 0.01 * 0.01 + 4 * 0.01 * 0.02


def test_a_plate_touching_only_a_less_noble_bolt_is_protected(plate_and_bolt):
    (pv, pt, puv), (bv, bt, _, _) = plate_and_bolt
    result = sim.simulate_atmospheric(pv, pt, puv, years=10, corrosivity="C4", nobility="stainless steel",
                                      partners=[{"vertices": bv, "triangles": bt, "nobility": "steel"}],
                                      resolution=128)
    report = result["report"]
    assert report["is_protected"]
    assert report["lost_mass_g"] == 0 and report["corroded_area_m2"] == 0
    assert not result["maps"]["loss"].any() and not result["loss"].any()


def test_a_pipe_coming_out_of_a_wall_rusts_first_where_it_enters():
    """Seed 001 sect. 3.1, Fig. 3: the faces near the wall see a sharp change of aeration."""
    pv, pt, puv = shapes.pipe(x0=0.0)
    options = dict(years=0.3, corrosivity="C3", thickness=0.05, start_points=4, add_start_points=False,
                   aeration_distance=0.02, resolution=128)
    alone = sim.simulate_atmospheric(pv, pt, puv, seed=5, **options)
    assert alone["report"]["aeration_faces"] == 0
    x = pv[:, 0]
    near, far = x < 0.03, x > 0.15
    near_loss = far_loss = 0.0
    for seed in (5, 6, 7):
        result = sim.simulate_atmospheric(pv, pt, puv, occluders=[shapes.wall(hole=0)], seed=seed, **options)
        uneven = result["report"]["aeration_faces"]
        assert 0 < uneven <= 2 * 2 * 32, uneven  # within the two rings of triangles by the wall
        near_loss += result["loss"][near].mean()
        far_loss += result["loss"][far].mean()
    assert near_loss > 2 * far_loss, (near_loss, far_loss)


def test_a_layout_without_overlaps_reports_none():
    """overlapping_texels warns of UV islands on top of each other; two triangles of one island
    that only share an edge (a texel centre on a quad's diagonal) do not overlap."""
    overlaps = {}
    for name, mesh in (("plane", PLANE), ("box", shapes.uv_box()[:3]), ("pipe", shapes.pipe())):
        for resolution in (100, 128):
            overlaps[name, resolution] = run(mesh, years=1, resolution=resolution)["report"]["overlapping_texels"]
    assert not any(overlaps.values()), overlaps


def seam_length_in_uv(triangles, uvs):
    """Total UV length of the seams: mesh edges whose two triangles give them different UVs
    (the longer of the two sides)."""
    first, total = {}, 0.0
    for t, tri in enumerate(np.asarray(triangles)):
        for e in range(3):
            a, b = int(tri[e]), int(tri[(e + 1) % 3])
            key = (min(a, b), max(a, b))
            if key not in first:
                first[key] = (t, {a: e, b: (e + 1) % 3})
                continue
            other, corners = first[key]
            mine = {a: uvs[t, e], b: uvs[t, (e + 1) % 3]}
            theirs = {v: uvs[other, k] for v, k in corners.items()}
            if all(np.allclose(mine[v], theirs[v], atol=1e-6) for v in (a, b)):
                continue
            total += max(np.linalg.norm(mine[a] - mine[b]), np.linalg.norm(theirs[a] - theirs[b]))
    return total


def test_corrosion_crosses_uv_seams_at_every_resolution():
    """ATMOSPHERIC-WALK.md: texels on both sides of a seam are neighbours across the mesh edge, so
    each texel row along a seam has at least one link over it, whatever the resolution."""
    pv, pt, puv = shapes.pipe()
    bv, bt, buv, _ = shapes.uv_box()
    found, wanted = {}, {}
    for name, (v, t, uv) in (("pipe", (pv, pt, puv)), ("box", (bv, bt, buv))):
        length = seam_length_in_uv(t, uv)
        for resolution in (64, 128, 256, 512):
            found[name, resolution] = run((v, t, uv), years=1, resolution=resolution)["report"]["seam_links"]
            wanted[name, resolution] = round(0.9 * length * resolution)
    short = {key: (found[key], wanted[key]) for key in found if found[key] < wanted[key]}
    assert not short, f"(links found, at least expected) per mesh and resolution: {short}"


# --- determinism, cancellation ---------------------------------------------------------------

def test_same_seed_same_arrays_on_one_or_two_threads_and_other_seeds_differ():
    kwargs = dict(years=3, corrosivity="C4", mode="pitting", thickness=0.5e-3)
    one = run(seed=7, threads=1, **kwargs)
    two = run(seed=7, threads=2, **kwargs)
    other = run(seed=8, threads=2, **kwargs)
    for name in sim.atmospheric.VERTEX_LAYERS:
        np.testing.assert_array_equal(one[name], two[name], err_msg=name)
    for name in one["maps"]:
        np.testing.assert_array_equal(one["maps"][name], two["maps"][name], err_msg=name)
    assert one["report"] == two["report"]
    assert not np.array_equal(one["maps"]["loss"], other["maps"]["loss"])


def test_a_progress_callback_returning_false_cancels():
    stages = []

    def stop(fraction, stage):
        stages.append((fraction, stage))
        return False

    with pytest.raises(sim.Cancelled):
        run(years=5, progress=stop)
    assert stages


def test_progress_reaches_one_when_allowed_to_finish():
    fractions = []
    run(years=5, progress=lambda f, s: fractions.append(f))
    assert fractions and max(fractions) == pytest.approx(1.0)
    assert fractions == sorted(fractions)


# --- bad input: always a ValueError with a clear message -------------------------------------

V, T, UV = PLANE


@pytest.mark.parametrize("kwargs, message", [
    (dict(uvs=UV[:, :, :1].copy()), r"shape \(M, 3, 2\)"),
    (dict(uvs=UV.reshape(-1, 6)), r"shape \(M, 3, 2\)"),
    (dict(uvs=UV[:-1]), "triangles, the mesh"),
    (dict(uvs=UV.astype(np.int32)), "float32 or float64"),
    (dict(uvs=np.where(np.arange(UV.size).reshape(UV.shape) == 9, np.nan, UV)), "triangle 1 has a non-finite UV"),
    (dict(uvs=None), "unwrap the mesh first"),
    (dict(years=-1), "years"),
    (dict(years=0), "years"),
    (dict(years=float("nan")), "finite"),
    (dict(corrosivity="C7"), "unknown class 'C7'"),
    (dict(corrosivity="average"), "choose one of"),
    (dict(corrosivity=(0, 0.5)), "corrosivity k"),
    (dict(corrosivity=(100, -1)), "corrosivity n"),
    (dict(corrosivity=(100, 0.5, 3)), "class name, a \\(k, n\\) pair or a climate dict"),
    (dict(corrosivity={"temperature": 10, "humidity": 70, "so2": 5, "salt": 3}), "unknown keys \\['salt'\\]"),
    (dict(corrosivity={"temperature": 10, "humidity": 70, "so2": 5}), "needs \\['chloride'\\]"),
    (dict(corrosivity={"temperature": 10, "humidity": 20, "so2": 5, "chloride": 3}), "relative humidity"),
    (dict(corrosivity={"temperature": 10, "humidity": 70, "so2": "lots", "chloride": 3}), "so2"),
    (dict(nobility="unobtainium"), "unknown metal 'unobtainium'"),
    (dict(nobility=float("inf")), "nobility must be finite"),
    (dict(partners=[(V, T, "kryptonite")]), "partners\\[0\\] nobility: unknown metal"),
    (dict(partners=[(V, T)]), "partners\\[0\\] must be a dict or"),
    (dict(partners=[{"vertices": V, "triangles": T}]), "needs \\['nobility'\\]"),
    (dict(partners=[{"vertices": V, "triangles": T, "nobility": 3, "mass": 1}]), "unknown keys"),
    (dict(partners=[(V[:, :2].copy(), T, 3)]), "partners\\[0\\] vertices"),
    (dict(occluders=[(V, T[:, :2].copy())]), "occluders\\[0\\] triangles"),
    (dict(scratch=np.full(len(V), 0.5)), "scratch must be finite and >= 1: vertex 0"),
    (dict(scratch=np.ones(len(V) - 1)), "scratch must have one value per vertex"),
    (dict(scratch=np.where(np.arange(len(V)) == 4, np.nan, 1.0)), "vertex 4 has nan"),
    (dict(grease=np.zeros(len(V))), "grease must be finite and > 0 and <= 1"),
    (dict(grease=np.full(len(V), 1.5)), "grease must be finite and > 0 and <= 1"),
    (dict(grease=np.ones((len(V), 2))), "grease must have one value per vertex"),
    (dict(mode="rusty"), "mode must be one of"),
    (dict(thickness=0), "thickness"),
    (dict(start_points=0), "start_points"),
    (dict(start_points=2.5), "integer"),
    (dict(resolution=4), "resolution"),
    (dict(pit_share=1.5), "pit_share"),
    (dict(pitting_factor=0.5), "pitting_factor"),
    (dict(k_ext=0.5), "k_ext"),
    (dict(max_galvanic_factor=0.5), "max_galvanic_factor"),
    (dict(aeration_jump=0), "aeration_jump"),
    (dict(contact_tolerance=-1), "contact_tolerance"),
    (dict(time_step=0), "time_step"),
    (dict(seed=-1), "seed"),
    (dict(threads=0), "threads"),
    (dict(progress=3), "callable"),
])
def test_bad_arguments_are_value_errors(kwargs, message):
    args = dict(uvs=UV, years=1, resolution=32)
    args.update(kwargs)
    uvs = args.pop("uvs")
    with pytest.raises(ValueError, match=message):
        sim.simulate_atmospheric(V, T, uvs, **args)


def test_bad_vertices_and_triangles_are_value_errors():
    with pytest.raises(ValueError, match="non-finite coordinate"):
        bad = V.copy()
        bad[3, 0] = np.nan
        sim.simulate_atmospheric(bad, T, UV, years=1)
    with pytest.raises(ValueError, match="out of range"):
        sim.simulate_atmospheric(V, T + len(V), UV, years=1)


def native_options(**kwargs):
    options = {"years": 1.0, "resolution": 32}
    options.update(kwargs)
    return options


@pytest.mark.parametrize("call, message", [
    (lambda: _native.simulate_atmospheric(V, T, UV.reshape(-1)[:-1], native_options(), ("named", "C3"), None, None,
                                          [], [], 1, None), "uvs must hold one"),
    (lambda: _native.simulate_atmospheric(V, T, UV.reshape(-1), native_options(), ("named", "C9"), None, None,
                                          [], [], 1, None), "unknown corrosivity"),
    (lambda: _native.simulate_atmospheric(V, T, UV.reshape(-1), native_options(), ("power", 1.0), None, None,
                                          [], [], 1, None), "law must be"),
    (lambda: _native.simulate_atmospheric(V, T, UV.reshape(-1), native_options(), ("named", "C3"),
                                          np.ones(3, np.float32), None, [], [], 1, None), "scratch must have"),
    (lambda: _native.simulate_atmospheric(V, T, UV.reshape(-1), native_options(years=-2.0), ("named", "C3"), None,
                                          None, [], [], 1, None), "years"),
    (lambda: _native.simulate_atmospheric(V, T, UV.reshape(-1), native_options(resolution=2), ("named", "C3"),
                                          None, None, [], [], 1, None), "resolution"),
    (lambda: _native.simulate_atmospheric(V, T, UV.reshape(-1), native_options(), ("named", "C3"), None, None,
                                          [(V, T, float("nan"))], [], 1, None), "nobility"),
    (lambda: _native.simulate_atmospheric(V, T, None, native_options(), ("named", "C3"), None, None,
                                          [], [], 1, None), "uvs must hold one"),
    (lambda: _native.simulate_atmospheric(V, T, np.array(["u"] * UV.size), native_options(), ("named", "C3"),
                                          None, None, [], [], 1, None), "uvs must be an array of numbers"),
    (lambda: _native.simulate_atmospheric(V, T, UV.reshape(-1), native_options(), ("named", "C3"), None,
                                          np.array(["x"] * len(V)), [], [], 1, None), "grease must be an array"),
    (lambda: _native.simulate_atmospheric(V, T, UV.reshape(-1), native_options(), ("named", "C3"), None,
                                          np.zeros(len(V), np.float32), [], [], 1, None), "grease"),
    (lambda: _native.simulate_atmospheric(V, T, UV.reshape(-1), native_options(), ("named", "C3"),
                                          np.full(len(V), np.nan, np.float32), None, [], [], 1, None), "scratch"),
    (lambda: _native.simulate_atmospheric(V, T, np.full(UV.size, np.nan, np.float32), native_options(),
                                          ("named", "C3"), None, None, [], [], 1, None), "uv"),
    (lambda: _native.simulate_atmospheric(V, T, UV.reshape(-1), native_options(), ("named", "C3"), None, None,
                                          [(V[:, :2].copy(), T, 3.0)], [], 1, None), "partner 0 vertices"),
    (lambda: _native.simulate_atmospheric(V, T, UV.reshape(-1), native_options(years="ten"), ("named", "C3"),
                                          None, None, [], [], 1, None), "option 'years' has the wrong type"),
    (lambda: _native.corrosion_law_mass(("iso9224", -1.0, 0.5), 1.0), "first-year rate"),
    (lambda: _native.corrosion_law_mass(("named", "C3"), -1.0), "years"),
    (lambda: _native.corrosion_law_years(("named", "C3"), float("nan")), "mass per area"),
    (lambda: _native.corrosion_law_describe(("cubic", 1.0, 2.0)), "law must be"),
    (lambda: _native.dose_response_um_per_year(40.0, 70.0, 5.0, 5.0), "temperature"),
    (lambda: _native.metal_nobility("unobtainium"), "galvanic series"),
])
def test_the_native_module_refuses_bad_input_on_its_own(call, message):
    with pytest.raises(ValueError, match=message):
        call()


# --- the validators themselves ---------------------------------------------------------------

def test_uvs_validator_returns_a_flat_float32_copy_and_names_the_problem():
    flat = check.uvs(UV.astype(np.float64), len(T))
    assert flat.dtype == np.float32 and flat.shape == (len(T) * 6,) and flat.flags.c_contiguous
    np.testing.assert_array_equal(flat, UV.reshape(-1))
    with pytest.raises(ValueError, match="unwrap the mesh first"):
        check.uvs(None, len(T))
    with pytest.raises(ValueError, match=r"shape \(M, 3, 2\)"):
        check.uvs(UV.reshape(-1), len(T))
    with pytest.raises(ValueError, match="has 10 triangles, the mesh"):
        check.uvs(UV[:10], len(T))
    bad = UV.copy()
    bad[5, 2, 1] = np.inf
    with pytest.raises(ValueError, match="triangle 5 has a non-finite UV"):
        check.uvs(bad, len(T))
    with pytest.raises(ValueError, match="float32 or float64"):
        check.uvs("uv", len(T))


def test_vertex_factor_validator():
    assert check.vertex_factor(None, 4, "scratch", low=1) is None
    out = check.vertex_factor([1, 2, 3, 4], 4, "scratch", low=1)
    assert out.dtype == np.float32 and out.tolist() == [1, 2, 3, 4]
    with pytest.raises(ValueError, match="vertex 2 has 0.5"):
        check.vertex_factor([1, 1, 0.5, 1], 4, "scratch", low=1)
    with pytest.raises(ValueError, match="> 0 and <= 1: vertex 0"):
        check.vertex_factor([0, 1, 1, 1], 4, "grease", low=0, low_open=True, high=1)
    with pytest.raises(ValueError, match="shape \\(4,\\)"):
        check.vertex_factor([1, 1, 1], 4, "grease")
    with pytest.raises(ValueError, match="array of numbers"):
        check.vertex_factor(["a", "b", "c", "d"], 4, "grease")
    with pytest.raises(ValueError, match="finite"):
        check.vertex_factor([1, np.inf, 1, 1], 4, "grease")


def lookup(name):
    table = {"zinc": 1, "steel": 3}
    if name not in table:
        raise ValueError(f"unknown metal {name!r}")
    return table[name]


def test_metal_validator():
    assert check.metal("zinc", lookup) == 1.0
    assert check.metal(4.5, lookup) == 4.5
    with pytest.raises(ValueError, match="nobility: unknown metal 'lead'"):
        check.metal("lead", lookup)
    with pytest.raises(ValueError, match="bolt nobility must be a number"):
        check.metal(None, lookup, "bolt nobility")
    with pytest.raises(ValueError, match="finite"):
        check.metal(float("nan"), lookup)


def test_partners_validator():
    out = check.partners([(V, T, "zinc"), {"vertices": V, "triangles": T, "nobility": 7}], lookup)
    assert [p[2] for p in out] == [1.0, 7.0]
    assert out[0][0].shape == V.shape and out[0][1].shape == T.shape
    assert check.partners(None, lookup) == []
    with pytest.raises(ValueError, match="partners must be a sequence"):
        check.partners({"vertices": V}, lookup)
    with pytest.raises(ValueError, match="partners\\[1\\] must be a dict or"):
        check.partners([(V, T, 1), 5], lookup)
    with pytest.raises(ValueError, match="partners\\[0\\] triangles: vertex index"):
        check.partners([(V, T + len(V), 1)], lookup)


def test_climate_validator():
    assert check.climate({"temperature": 5, "humidity": 80, "so2": 1, "chloride": 2}) == (5.0, 80.0, 1.0, 2.0)
    with pytest.raises(ValueError, match="humidity"):
        check.climate({"temperature": 5, "humidity": 180, "so2": 1, "chloride": 2})
    with pytest.raises(ValueError, match="chloride"):
        check.climate({"temperature": 5, "humidity": 80, "so2": 1, "chloride": -2})
    with pytest.raises(ValueError, match="unknown keys"):
        check.climate({"temperature": 5, "humidity": 80, "so2": 1, "chloride": 2, "wind": 3})


def test_triangles_finer_than_a_texel_keep_their_metal():
    # 160 x 160 quads on 64^2 texels: most triangles hold no texel centre, yet all the metal counts.
    vertices, triangles, uvs = shapes.uv_plane(0.3, 160)
    result = sim.simulate_atmospheric(vertices, triangles, uvs, years=3, corrosivity="C4", resolution=64, seed=2)
    report = result["report"]
    assert report["area_m2"] == pytest.approx(0.09, rel=1e-6)
    assert report["lost_mass_g"] == pytest.approx(sim.expected_loss("C4", 3)["mass_g_per_m2"] * 0.09, rel=1e-6)
    assert np.all(result["age"][result["loss"] > 0] >= 0)


def test_the_largest_map_is_refused_by_the_memory_check_not_by_a_lower_limit(monkeypatch):
    # The panel, the core and the API all allow 16384 texels a side; whether it fits is the
    # memory check's call (here with a 64 MiB limit, as a farm job would set).
    monkeypatch.setenv("CORRODE_MEMORY_LIMIT_MIB", "64")
    with pytest.raises(ValueError, match="MiB"):
        run(years=1.0, resolution=16384)
    with pytest.raises(ValueError, match="resolution"):
        run(years=1.0, resolution=16385)


def _hole_sizes(through, texel_area):
    """Areas (m^2) of the holes the look opens (through above 1/2), 4-connected."""
    mask = through > 0.5
    seen = np.zeros_like(mask)
    sizes = []
    for y0, x0 in zip(*np.nonzero(mask)):
        if seen[y0, x0]:
            continue
        stack, count = [(y0, x0)], 0
        seen[y0, x0] = True
        while stack:
            y, x = stack.pop()
            count += 1
            for yy, xx in ((y + 1, x), (y - 1, x), (y, x + 1), (y, x - 1)):
                if 0 <= yy < mask.shape[0] and 0 <= xx < mask.shape[1] and mask[yy, xx] and not seen[yy, xx]:
                    seen[yy, xx] = True
                    stack.append((yy, xx))
        sizes.append(count * texel_area)
    return np.array(sizes)


def test_holes_have_their_size_in_millimetres_at_any_resolution():
    """A 0.5 mm sheet pitted through: the holes the look opens are a millimetre and more across
    and as many and as large at 256^2 as at 512^2 texels (the walk's own one-texel holes are not)."""
    vertices, triangles, uvs = shapes.uv_plane(size=0.15, cells=15)
    found = {}
    for resolution in (256, 512):
        r = sim.simulate_atmospheric(vertices, triangles, uvs, years=12, corrosivity="high", thickness=0.5e-3,
                                     mode="pitting", resolution=resolution, seed=3, aeration=False)
        sizes = _hole_sizes(r["maps"]["through"], (0.15 / resolution) ** 2)
        found[resolution] = sizes
        assert len(sizes) > 20, len(sizes)
        assert np.median(sizes) > 0.5e-6  # half a square millimetre and more: not single texels
    coarse, fine = found[256], found[512]
    assert abs(len(fine) - len(coarse)) < 0.3 * len(coarse), (len(coarse), len(fine))
    assert abs(fine.sum() - coarse.sum()) < 0.3 * coarse.sum(), (coarse.sum(), fine.sum())
    assert abs(np.median(fine) - np.median(coarse)) < 0.35 * np.median(coarse)
