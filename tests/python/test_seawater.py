"""simulate_seawater: the seawater model end to end (seed 000 sect. 3-5)."""

import numpy as np
import pytest

from corrode import sim

import shapes

CURRENTS = [{"direction": (1, 0, 0), "spread": 15}, {"direction": (0, 1, -0.3), "spread": 15, "intensity": 0.8},
            {"direction": (-1, 0.5, 0), "spread": 15}]
FAST = dict(accessibility_rays=16, current_samples=9)


def oxide_share(history, nodes, step):
    rusted = history["rusted_nodes"][step - 1]
    return (rusted[0] + rusted[1]) / nodes


@pytest.fixture(scope="module")
def torus():
    v, t, _ = shapes.torus(R=1.0, r=0.3, major=144, minor=48)
    return v, t


@pytest.fixture(scope="module")
def default_run(torus):
    return sim.simulate_seawater(*torus, currents=CURRENTS, seed=1, **FAST)


def test_outputs_have_the_documented_shapes_and_ranges(torus, default_run):
    n = len(torus[0])
    for name in sim.RUST_TYPES:
        layer = default_run[name]
        assert layer.shape == (n,) and layer.dtype == np.float32
        assert layer.min() >= 0 and layer.max() <= 1
    assert default_run["age"].min() >= -1 and default_run["age"].max() <= 69
    assert (default_run["blister_height"] >= 0).all()
    assert default_run["history"]["rusted_nodes"].shape == (69, 6)


def test_coverage_grows_and_is_still_growing_at_iteration_30_without_coating_everything(default_run):
    h, nodes = default_run["history"], default_run["graph_nodes"]
    shares = [oxide_share(h, nodes, s) for s in (1, 5, 15, 30, 40, 69)]
    assert shares == sorted(shares)
    assert shares[4] > shares[3] > shares[2] > shares[1]  # still growing at 30
    assert shares[-1] < 0.9  # patches, not a full coat
    assert shares[1] < 0.05  # starts at a few seeds


def test_upper_layers_never_appear_without_oxide_below(default_run):
    oxide = (default_run["magnetite"] > 0) | (default_run["hematite"] > 0)
    for name in ("blister", "deposit", "pit", "crack"):
        assert not (default_run[name][~oxide] > 0).any(), name
    assert not (default_run["blister_height"][~oxide] > 0).any()
    # Rusted vertices have an age, clean ones none (ages come from the nearest node, layers are
    # smooth: a thin rim of vertices at the patches' edges shows oxide next to a clean node).
    assert (default_run["age"][oxide] >= 1).mean() > 0.9


def test_the_current_schedule_is_the_swing_of_table_1(default_run):
    assert list(default_run["history"]["current"][:9]) == [0, 1, 2, 1, 0, 1, 2, 1, 0]


def test_stronger_feedback_reduction_spreads_faster(torus):
    """Seed 000 Fig. 14: rust with a higher reduction of tendency propagates faster."""
    weak = sim.simulate_seawater(*torus, currents=CURRENTS, seed=1, iterations=30, feedback=0.002, **FAST)
    strong = sim.simulate_seawater(*torus, currents=CURRENTS, seed=1, iterations=30, feedback=0.02, **FAST)
    assert oxide_share(strong["history"], strong["graph_nodes"], 30) > 1.3 * oxide_share(
        weak["history"], weak["graph_nodes"], 30)


def torus_normals(vertices, R=1.0):
    v = np.asarray(vertices, float)
    ring = v.copy()
    ring[:, 2] = 0
    ring *= R / np.linalg.norm(ring, axis=1)[:, None]
    n = v - ring
    return n / np.linalg.norm(n, axis=1)[:, None]


def torus_cell(vertices, major, minor, R=1.0):
    """Index of the (major x minor) parameter cell of each torus vertex, for comparing meshes."""
    v = np.asarray(vertices, float)
    u = np.arctan2(v[:, 1], v[:, 0]) % (2 * np.pi)
    w = np.arctan2(v[:, 2], np.hypot(v[:, 0], v[:, 1]) - R) % (2 * np.pi)
    i = np.round(u / (2 * np.pi) * major).astype(int) % major
    j = np.round(w / (2 * np.pi) * minor).astype(int) % minor
    return i * minor + j


def test_two_tessellations_of_one_shape_rust_alike():
    """Seeds are drawn by position, so one torus at two tessellations rusts in the same places."""
    coarse = shapes.torus(R=1.0, r=0.3, major=96, minor=32)[:2]
    fine = shapes.torus(R=1.0, r=0.3, major=288, minor=96)[:2]
    cells_coarse, cells_fine = torus_cell(coarse[0], 96, 32), torus_cell(fine[0], 96, 32)
    shares = []
    for seed in (1, 2, 3, 4):
        a = sim.simulate_seawater(*coarse, currents=CURRENTS, seed=seed, iterations=40, spacing=0.03, **FAST)
        b = sim.simulate_seawater(*fine, currents=CURRENTS, seed=seed, iterations=40, spacing=0.03, **FAST)
        assert abs(a["graph_nodes"] - b["graph_nodes"]) < 0.03 * a["graph_nodes"]
        share_a = oxide_share(a["history"], a["graph_nodes"], 40)
        share_b = oxide_share(b["history"], b["graph_nodes"], 40)
        assert share_a > 0.3
        assert abs(share_a - share_b) < 0.12 * share_a, seed  # measured: 1.5-9.7%
        shares.append((share_a, share_b))
        # The same places: the coarse result carried to the fine vertices by torus parameter.
        grid = np.zeros(96 * 32, bool)
        grid[cells_coarse] = (a["magnetite"] > 0) | (a["hematite"] > 0)
        rusted_a = grid[cells_fine]
        rusted_b = (b["magnetite"] > 0) | (b["hematite"] > 0)
        iou = (rusted_a & rusted_b).sum() / (rusted_a | rusted_b).sum()
        assert iou > 0.8, (seed, iou)  # measured: 0.83-0.90
    mean_a, mean_b = np.mean(shares, axis=0)
    assert abs(mean_a - mean_b) < 0.05 * mean_a  # measured: 1.4%


def test_pits_and_cracks_are_sparse_features(default_run):
    h, nodes = default_run["history"], default_run["graph_nodes"]
    final = h["rusted_nodes"][-1] / nodes
    oxide = final[0] + final[1]
    assert 0 < final[4] < 0.05 * oxide  # pits: measured 1.9% of the nodes, 3.1% of the oxide
    assert 0 < final[5] < 0.12 * oxide  # cracks: measured 3.7% of the nodes, 6.1% of the oxide


def test_crack_lifespan_caps_how_far_cracks_run(torus, default_run):
    """p20 gives a crack its bud's l - 1; crack_lifespan caps that life (0 keeps the paper's rule,
    the default): with a cap of 1 each crack claims its own node and at most one more."""
    capped = sim.simulate_seawater(*torus, currents=CURRENTS, seed=1, crack_lifespan=1, **FAST)
    free = default_run["history"]["rusted_nodes"][-1][5]
    short = capped["history"]["rusted_nodes"][-1][5]
    assert 0 < short < 0.7 * free  # measured: 397 and 764 crack nodes of 20,529
    # Everything below the cracks is unchanged until the first crack germinates.
    first = int(np.argmax(default_run["history"]["rusted_nodes"][:, 5] > 0))
    assert np.array_equal(capped["history"]["rusted_nodes"][:first], default_run["history"]["rusted_nodes"][:first])


def test_faces_facing_a_steady_current_get_few_pits_a_swinging_current_gives_them_more(torus):
    """Seed 000 Fig. 12: pitting is promoted by stagnant water. Under a steady current the pits
    lie on the faces sheltered from it and the faces it strikes get hardly any; when the current
    swings those faces are sheltered part of the time and collect more."""
    normal = torus_normals(torus[0])
    along = normal @ np.array(CURRENTS[0]["direction"], float)
    sheltered, facing = along > 0.5, along < -0.5  # the current flows along its direction
    counts = {}
    for name, kwargs in (("steady", dict(steady=0)), ("swing", {})):
        on_sheltered = on_facing = 0
        for seed in (1, 2, 3):
            r = sim.simulate_seawater(*torus, currents=CURRENTS, seed=seed, iterations=40, **FAST, **kwargs)
            pit = r["pit"] > 0
            on_sheltered += pit[sheltered].sum()
            on_facing += pit[facing].sum()
        counts[name] = (on_sheltered, on_facing)
    steady_sheltered, steady_facing = counts["steady"]
    swing_sheltered, swing_facing = counts["swing"]
    assert steady_sheltered > 0
    assert steady_facing <= 0.1 * steady_sheltered  # measured: none
    assert swing_facing > max(1, 3 * steady_facing)
    # The share of the pits on the sheltered faces is larger under the steady current.
    assert steady_sheltered / (steady_sheltered + steady_facing) > swing_sheltered / (swing_sheltered + swing_facing)


def test_the_frequency_of_the_current_changes_the_result_only_slightly(torus):
    """Seed 000 Fig. 16: frequencies 1/3 and 1 differ only slightly in rate and distribution."""
    fast = sim.simulate_seawater(*torus, currents=CURRENTS, seed=1, iterations=48, frequency=1.0, **FAST)
    slow = sim.simulate_seawater(*torus, currents=CURRENTS, seed=1, iterations=48, frequency=1 / 3, **FAST)
    for step in (15, 30, 48):
        a = oxide_share(fast["history"], fast["graph_nodes"], step)
        b = oxide_share(slow["history"], slow["graph_nodes"], step)
        assert abs(a - b) < 0.1 * a, step  # measured: 4%, 4%, 8%
    rusted_fast = (fast["magnetite"] > 0) | (fast["hematite"] > 0)
    rusted_slow = (slow["magnetite"] > 0) | (slow["hematite"] > 0)
    assert (rusted_fast & rusted_slow).sum() / (rusted_fast | rusted_slow).sum() > 0.7


def test_same_seed_same_rust_on_any_thread_count(torus):
    one = sim.simulate_seawater(*torus, currents=CURRENTS, seed=5, iterations=25, threads=1, **FAST)
    two = sim.simulate_seawater(*torus, currents=CURRENTS, seed=5, iterations=25, threads=2, **FAST)
    for name in (*sim.RUST_TYPES, "age", "blister_height"):
        assert np.array_equal(one[name], two[name]), name
    other = sim.simulate_seawater(*torus, currents=CURRENTS, seed=6, iterations=25, **FAST)
    assert not np.array_equal(one["hematite"], other["hematite"])


def test_cancel_raises_and_returns_nothing(torus):
    calls = []

    def stop(fraction, stage):
        calls.append(stage)
        return stage != "seawater steps"

    with pytest.raises(sim.Cancelled):
        sim.simulate_seawater(*torus, currents=CURRENTS, progress=stop, **FAST)
    assert calls[-1] == "seawater steps"


def test_share_rays_reaches_the_fields_of_the_run():
    # Edges of 0.01 m under a cap of 0.2 m: the fields' rays are shared unless share_rays is off,
    # and the L-system grows on the fields (its seeds and spread follow them).
    plane = shapes.plane(size=1.0, cells=100)
    roof = shapes.flipped(shapes.plane(size=0.6, cells=6, z=0.15))
    kwargs = dict(currents=CURRENTS, seed=2, iterations=6, max_accessibility=0.2, occluders=[roof], **FAST)
    shared = sim.simulate_seawater(*plane, **kwargs)
    own = sim.simulate_seawater(*plane, share_rays=False, **kwargs)
    again = sim.simulate_seawater(*plane, share_rays=False, **kwargs)
    assert any(not np.array_equal(shared[k], own[k]) for k in sim.RUST_TYPES)
    assert all(np.array_equal(own[k], again[k]) for k in sim.RUST_TYPES)


@pytest.mark.parametrize("kwargs, message", [
    (dict(iterations=-1), "iterations"),
    (dict(frequency=0.4), "1/q"),
    (dict(frequency=0), "frequency"),
    (dict(steady=3), "steady"),
    (dict(seeds=0), "seeds"),
    (dict(feedback=-0.1), "feedback"),
    (dict(spacing=0), "spacing"),
    (dict(torpid_steps=0), "torpid_steps"),
    (dict(pit_trigger_deviations=-1), "pit_trigger_deviations"),
    (dict(weights={"rust": (0,) * 6}), "unknown rust types"),
    (dict(share_rays="no"), "share_rays must be True or False"),
])
def test_bad_parameters(torus, kwargs, message):
    with pytest.raises(ValueError, match=message):
        sim.simulate_seawater(*torus, currents=CURRENTS, **kwargs)


def test_the_papers_one_deviation_trigger_breeds_far_more_pits(torus):
    """The trigger thresholds reach the model: at the paper's 1 sd pits are common, at the
    default 2.5 sd they are sparse (docs/seawater.md)."""
    paper = sim.simulate_seawater(*torus, currents=CURRENTS, seed=1, iterations=40, trigger_deviations=1,
                                  pit_trigger_deviations=1, crack_trigger_deviations=1, **FAST)
    default = sim.simulate_seawater(*torus, currents=CURRENTS, seed=1, iterations=40, **FAST)
    assert paper["history"]["rusted_nodes"][-1][4] > 3 * max(1, default["history"]["rusted_nodes"][-1][4])


def torus_corner_uvs(major, minor):
    """(u, v) per triangle corner of shapes.torus's grid: i / major, j / minor, the seam's
    corners at 1 rather than 0 so no triangle spans the layout."""
    _, triangles, _ = shapes.torus(R=1.0, r=0.3, major=major, minor=minor)
    i, j = triangles // minor, triangles % minor
    i = np.where((i == 0) & (i.max(axis=1, keepdims=True) == major - 1), major, i)
    j = np.where((j == 0) & (j.max(axis=1, keepdims=True) == minor - 1), minor, j)
    return np.stack([i / major, j / minor], axis=-1).astype(np.float32)


def test_the_maps_show_a_pit_node_at_its_full_density():
    """On a mesh coarser than the graph, a one-node pit carried to the vertices is averaged over
    its neighbours; the maps read the graph's own nodes, so a pit stands at full strength there."""
    mesh = shapes.torus(R=1.0, r=0.3, major=48, minor=16)[:2]
    vertex_run = sim.simulate_seawater(*mesh, currents=CURRENTS, seed=1, **FAST)
    run = sim.simulate_seawater(*mesh, currents=CURRENTS, seed=1, uvs=torus_corner_uvs(48, 16), map_resolution=512,
                                **FAST)
    maps = run["maps"]
    assert maps["pit"].shape == (512, 512) and maps["pit"].dtype == np.float32
    np.testing.assert_array_equal(run["pit"], vertex_run["pit"])  # the maps change nothing else
    assert maps["pit"].max() > 0.9 and vertex_run["pit"].max() < maps["pit"].max() - 0.15, \
        (maps["pit"].max(), vertex_run["pit"].max())
    # The rust in the maps is the rust on the vertices: the same share of the surface, near enough.
    covered, rusted = maps["age"] >= 0, vertex_run["age"] >= 0
    assert abs(covered.mean() - rusted.mean()) < 0.1, (covered.mean(), rusted.mean())
    assert 0 < (maps["pit"] > 0.5).mean() < 0.05
