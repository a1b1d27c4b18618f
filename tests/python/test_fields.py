"""compute_fields through corrode.sim: shapes, physics, determinism, progress and cancel."""

import threading

import numpy as np
import pytest

from corrode import sim

import shapes


@pytest.fixture(scope="module")
def torus_fields():
    vertices, triangles, v = shapes.torus()
    fields = sim.compute_fields(vertices, triangles, currents=[{"direction": (1, 0, 0), "spread": 10}])
    return vertices, triangles, v, fields


def test_fields_have_the_documented_keys_shapes_and_dtypes(torus_fields):
    vertices, _, _, fields = torus_fields
    n = len(vertices)
    assert tuple(fields) == sim.FIELD_NAMES
    for name, array in fields.items():
        assert array.dtype == np.float32, name
        assert np.isfinite(array).all(), name
        assert array.shape == ((1, n) if name == "current" else (n,)), name


def test_torus_curvature_matches_the_analytic_surface(torus_fields):
    _, _, v, fields = torus_fields
    R, r = 2.0, 0.5
    gaussian = np.cos(v) / (r * (R + r * np.cos(v)))
    mean = 0.5 * (1 / r + np.cos(v) / (R + r * np.cos(v)))
    # physics.md: on a 48x16 grid max |dK| r^2 ~ 3e-3 and |dH| r ~ 1e-3; float32 output.
    assert np.max(np.abs(fields["curvature_gaussian"] - gaussian)) * r * r < 1e-2
    assert np.max(np.abs(fields["curvature_mean"] - mean)) * r < 5e-3
    assert np.allclose(fields["curvature_max"], mean + np.sqrt(np.maximum(mean**2 - gaussian, 0)), atol=0.05)


def test_orientation_is_normal_dot_up(torus_fields):
    vertices, _, v, fields = torus_fields
    assert np.allclose(fields["orientation"], np.sin(v), atol=0.02)


def test_current_lights_the_upstream_side_and_leaves_still_water_behind(torus_fields):
    vertices, _, _, fields = torus_fields
    f = fields["current"][0]
    # Water flows to +x: it comes from -x, so the outer wall at x < 0 faces it.
    outer_upstream = (vertices[:, 0] < -2.3)
    outer_downstream = (vertices[:, 0] > 2.3)
    assert f[outer_upstream].mean() > 0.5
    assert (f[outer_downstream] < 0).all()


def test_salt_is_in_unit_range_and_depends_on_the_seed():
    vertices, triangles, _ = shapes.torus()
    a = sim.compute_fields(vertices, triangles, seed=1)["salt"]
    b = sim.compute_fields(vertices, triangles, seed=1)["salt"]
    c = sim.compute_fields(vertices, triangles, seed=2)["salt"]
    assert a.min() >= 0 and a.max() <= 1
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)


def test_same_seed_same_fields_on_one_and_two_threads():
    vertices, triangles, _ = shapes.torus(major=32, minor=12)
    kwargs = dict(currents=[{"direction": (0, 1, 0), "spread": 20}, {"direction": (1, 1, 0)}], seed=7)
    one = sim.compute_fields(vertices, triangles, threads=1, **kwargs)
    two = sim.compute_fields(vertices, triangles, threads=2, **kwargs)
    for name in sim.FIELD_NAMES:
        assert np.array_equal(one[name], two[name]), name


def test_float64_and_int64_inputs_give_the_same_result():
    vertices, triangles, _ = shapes.torus(major=24, minor=8)
    a = sim.compute_fields(vertices, triangles)
    b = sim.compute_fields(vertices.astype(np.float64), triangles.astype(np.int64))
    for name in sim.FIELD_NAMES:
        assert np.array_equal(a[name], b[name]), name


def test_an_occluder_shadows_the_current_and_bounds_accessibility():
    floor = shapes.plane(size=2.0, cells=20)
    roof = shapes.flipped(shapes.plane(size=0.8, cells=4, z=0.3))  # faces down, 0.3 m up
    current = [{"direction": (0, 0, -1), "spread": 2}]  # water falls from above
    free = sim.compute_fields(*floor, currents=current, max_accessibility=1.0)
    covered = sim.compute_fields(*floor, currents=current, max_accessibility=1.0, occluders=[roof])
    under = (np.abs(floor[0][:, 0]) < 0.3) & (np.abs(floor[0][:, 1]) < 0.3)
    assert np.allclose(free["current"][0], 1.0, atol=0.01)
    assert np.all(covered["current"][0][under] < 0.05)
    assert np.allclose(covered["current"][0][np.abs(floor[0][:, 0]) > 0.8], 1.0, atol=0.01)
    assert np.allclose(free["accessibility"], 1.0)
    # The tangent sphere under a roof at height h has radius about h/2.
    assert np.all(np.abs(covered["accessibility"][under] - 0.15) < 0.03)


def test_share_rays_off_gives_each_vertex_its_own_estimate_on_dense_meshes():
    # Edges of 0.01 m under a cap of 0.2 m: dense enough for neighbours to share their rays.
    floor = shapes.plane(size=1.0, cells=100)
    roof = shapes.flipped(shapes.plane(size=0.6, cells=6, z=0.15))
    kwargs = dict(currents=[{"direction": (0.3, 0.2, -1), "spread": 20}], max_accessibility=0.2,
                  accessibility_rays=16, occluders=[roof], seed=3)
    shared = sim.compute_fields(*floor, **kwargs)
    own = sim.compute_fields(*floor, share_rays=False, **kwargs)
    other_seed = sim.compute_fields(*floor, share_rays=False, **{**kwargs, "seed": 4})
    for name in ("accessibility", "current"):
        assert not np.array_equal(shared[name], own[name]), name
        # The same field to within the noise of another seed.
        sharing = np.mean(np.abs(shared[name] - own[name]))
        noise = np.mean(np.abs(other_seed[name] - own[name]))
        assert 0 < sharing < 1.25 * noise, name
    assert np.array_equal(shared["salt"], own["salt"])
    # A coarse mesh shares nothing: the flag changes no bit there.
    coarse = shapes.plane(size=1.0, cells=10)
    assert all(np.array_equal(a, b) for a, b in zip(
        sim.compute_fields(*coarse, **kwargs).values(),
        sim.compute_fields(*coarse, share_rays=False, **kwargs).values()))


@pytest.mark.parametrize("value", ["no", 0, 1, None])
def test_share_rays_takes_only_true_or_false(value):
    with pytest.raises(ValueError, match="share_rays must be True or False"):
        sim.compute_fields(*shapes.plane(cells=2), share_rays=value)


def test_progress_reports_stages_in_order_and_reaches_one():
    vertices, triangles, _ = shapes.torus(major=24, minor=8)
    seen = []
    sim.compute_fields(vertices, triangles, currents=[{"direction": (1, 0, 0)}],
                       progress=lambda f, stage: seen.append((f, stage)))
    fractions = [f for f, _ in seen]
    assert fractions == sorted(fractions)
    assert fractions[-1] == pytest.approx(1.0)
    stages = [s for _, s in seen]
    for stage in ("curvature", "accessibility", "currents", "salt"):
        assert stage in stages


def test_returning_false_cancels_and_an_exception_propagates():
    vertices, triangles, _ = shapes.torus(major=24, minor=8)
    calls = []

    def stop_early(fraction, stage):
        calls.append(fraction)
        return len(calls) < 3

    with pytest.raises(sim.Cancelled):
        sim.compute_fields(vertices, triangles, progress=stop_early)
    assert len(calls) == 3

    def broken(fraction, stage):
        raise KeyError("from the callback")

    with pytest.raises(KeyError, match="from the callback"):
        sim.compute_fields(vertices, triangles, progress=broken)


def test_the_gil_is_released_while_the_core_works():
    vertices, triangles, _ = shapes.torus(major=96, minor=48)
    ticks = []
    done = threading.Event()

    def ticker():
        while not done.is_set():
            ticks.append(1)
            done.wait(0.001)

    thread = threading.Thread(target=ticker)
    thread.start()
    try:
        sim.compute_fields(vertices, triangles, accessibility_rays=256)
    finally:
        done.set()
        thread.join()
    assert len(ticks) > 5
