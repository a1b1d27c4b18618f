"""The look (docs/look.md): its settings and presets, the look's node graph evaluated at points
(colours of the phases' rust by age, matte rust over weathered steel, thin rust a tint, relief
that stands proud), and the shaders/ definitions the generators under shaders/source/ write."""

import importlib.util
import json
import os

import numpy as np
import pytest

from corrode import _native, sim

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
N = 4000


def srgb8(linear):
    linear = np.clip(np.asarray(linear, np.float64), 0, 1)
    return 255 * np.where(linear <= 0.0031308, 12.92 * linear, 1.055 * linear ** (1 / 2.4) - 0.055)


def generator(name):
    spec = importlib.util.spec_from_file_location(name, os.path.join(ROOT, "shaders", "source", f"{name}.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def plate(n=N, size=0.1, seed=1):
    """Points scattered over a size x size plate at z = 0."""
    rng = np.random.default_rng(seed)
    return np.c_[rng.uniform(0, size, (n, 2)), np.zeros(n)].astype(np.float32)


def rust_state(color, thickness, loss, n=N):
    return {"color": np.tile(np.asarray(color, np.float32), (n, 1)), "front": np.full(n, 0.02),
            "thickness": np.full(n, thickness), "loss": np.full(n, loss)}


@pytest.mark.parametrize("name", ["rust_look", "rust_time", "rust_reveal"])
def test_the_shaders_json_is_what_its_generator_writes(name):
    with open(os.path.join(ROOT, "shaders", f"{name}.json"), encoding="utf-8") as f:
        committed = json.load(f)
    assert committed == json.loads(json.dumps(generator(name).definition())), \
        f"run /usr/bin/python3 shaders/source/{name}.py > shaders/{name}.json"


def test_the_noise_deviations_the_look_standardises_by_are_the_noises_own():
    look = generator("rust_look")
    points = np.random.default_rng(5).uniform(0, 60, (200000, 3))
    for detail, deviation in look.NOISE_DEVIATION.items():
        fac = _native.noise_texture_fac(points, 1.0, detail, 0.5)
        assert fac.std() == pytest.approx(deviation, rel=0.03), detail
    assert _native.noise_texture_fac(points, 1.0, 5, 0.6).std() == pytest.approx(look.FRONT_DEVIATION, rel=0.03)


def test_settings_presets_and_steel():
    assert sim.look_settings() == sim.LOOK_DEFAULTS
    marine = sim.look_settings(preset="Marine")
    assert marine["relief"] > 1 and marine["tone"] > 0
    assert sim.look_settings({"tone": -0.5}, preset="Heavy scale")["tone"] == -0.5
    assert set(sim.LOOK_PRESETS) == {"Fresh rust", "Weathered steel", "Marine", "Heavy scale"}
    for preset in sim.LOOK_PRESETS:
        sim.look_settings(preset=preset)
    with pytest.raises(ValueError, match="preset"):
        sim.look_settings(preset="Shiny")
    weathered, machined, mill = (sim.steel_appearance(s) for s in ("weathered", "machined", "mill_scale"))
    assert 0.35 <= weathered[1] <= 0.6 and weathered[2] == 1.0  # outdoors, never a mirror
    assert machined[1] < weathered[1] and np.mean(machined[0]) > np.mean(weathered[0])
    assert np.mean(srgb8(mill[0])) < 80 and 0.5 <= mill[1] <= 0.7  # blue-black, 50-75
    assert mill[0][2] > mill[0][0]


def test_ten_year_old_rust_is_a_dark_brown_matte_crust_standing_proud():
    # The colour a run gives ten-year-old goethite-rich rust (rust_state.h), 0.15 mm lost.
    result = sim.simulate_atmospheric  # noqa: F841 (the model is not needed: the state is given)
    color = (0.054, 0.031, 0.016)
    out = sim.evaluate_look(plate(), rust_state(color, 0.15e-3 * 3 / 0.7, 0.15e-3))
    assert (out["rust"] == 1).all()
    mean = srgb8(out["base_color"]).mean(axis=0)
    assert 55 <= mean[0] <= 110 and mean[0] > mean[1] > mean[2], mean  # sRGB (60-100, 35-55, 25-40)
    assert 0.78 <= out["roughness"].mean() <= 0.92 and out["roughness"].std() > 0.02
    assert out["metallic"].max() < 0.05
    assert out["specular"].mean() < 0.3  # porous: little gloss
    assert out["height"].mean() > 0.2e-3  # the layer's top above the original surface
    lightness = out["base_color"] @ np.array([0.2126, 0.7152, 0.0722])
    assert lightness.std() / lightness.mean() > 0.08  # varied, not one flat colour


def test_a_thin_young_layer_is_a_tint_that_lets_the_steel_show():
    thin = sim.evaluate_look(plate(), rust_state((0.3, 0.1, 0.03), 3e-6, 1e-6))
    thick = sim.evaluate_look(plate(), rust_state((0.3, 0.1, 0.03), 3e-4, 1e-4))
    assert 0.2 < thin["metallic"].mean() < 0.9
    assert thick["metallic"].mean() < 0.02
    assert thin["roughness"].mean() < thick["roughness"].mean()


def test_clean_steel_is_weathered_steel_and_varies_a_little():
    out = sim.evaluate_look(plate(), {"front": np.full(N, -sim.look.FRONT_CAP)})  # as far as a run tells
    assert (out["rust"] == 0).all() and np.abs(out["height"]).max() < 2e-5  # micrometres of grain
    assert (out["metallic"] == 1).all()
    assert 0.4 <= out["roughness"].mean() <= 0.6 and 0.005 < out["roughness"].std() < 0.08


def test_the_front_has_satellite_spots_ahead_of_it():
    points = plate(20000)
    front = 0.05 - points[:, 0]  # rust where x < 0.05 m
    out = sim.evaluate_look(points, {"front": front, "thickness": np.full(len(points), 1e-4)})
    ahead = (front < -0.0035) & (front > -0.008)  # beyond the front's own wandering
    far = front < -0.012
    assert 0.002 < out["rust"][ahead].mean() < 0.2
    assert out["rust"][far].mean() == 0


def test_time_plays_the_layer_back_young_and_thin_first():
    state = rust_state((0.06, 0.03, 0.015), 5e-4, 1.5e-4)
    state["onset"] = np.zeros(N)
    early = sim.evaluate_look(plate(), state, time=0.5, end=10.0)
    late = sim.evaluate_look(plate(), state, time=10.0, end=10.0)
    before = sim.evaluate_look(plate(), state, time=-1.0, end=10.0)
    assert before["rust"].mean() == 0
    assert early["height"].mean() < late["height"].mean()
    e, l = srgb8(early["base_color"]).mean(axis=0), srgb8(late["base_color"]).mean(axis=0)
    assert e[0] - e[2] > l[0] - l[2]  # young rust is orange; it darkens and browns


def test_tone_and_relief():
    state = rust_state((0.1, 0.045, 0.02), 4e-4, 1e-4)
    fresh = sim.evaluate_look(plate(), state, look={"tone": -1})
    old = sim.evaluate_look(plate(), state, look={"tone": 1})
    assert fresh["base_color"].mean() > old["base_color"].mean()
    flat = sim.evaluate_look(plate(), state, look={"relief": 0})
    rough = sim.evaluate_look(plate(), state, look={"relief": 2})
    assert flat["height"].std() < 1e-9 < rough["height"].std()
