"""batch.py, the headless command line, on a saved .blend (run as a separate Blender process):
fields, both models and their flags, the look flags, bad arguments and failed runs."""

import json
import math
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import corrode_testing as ct  # noqa: E402

import bpy  # noqa: E402


def _batch_script():
    return os.path.join(os.path.dirname(ct.package().__file__), "batch.py")


def _saved_scene(name):
    ct.torus(name="Torus")
    ct.cube(name="Rock", size=0.5, location=(3, 0, 0))
    path = os.path.join(ct.outdir(), name)
    bpy.ops.wm.save_as_mainfile(filepath=path, check_existing=False)
    return path


def _batch(blend, *args):
    command = [bpy.app.binary_path, "-b", blend, "--addons", ct.module_name(),
               "-P", _batch_script(), "--", *args]
    proc = subprocess.run(command, capture_output=True, text=True, timeout=300)
    log = os.path.join(ct.outdir(), "batch_last.log")
    with open(log, "w") as f:
        f.write(" ".join(command) + "\n" + proc.stdout + "\n--- stderr ---\n" + proc.stderr)
    return proc


def test_batch_writes_attributes_into_saved_file():
    source = _saved_scene("batch_in.blend")
    out = os.path.join(ct.outdir(), "batch_out.blend")
    if os.path.exists(out):
        os.remove(out)
    proc = _batch(source, "--objects", "Torus", "--fields", "--seed", "7",
                  "--current", "1", "0", "0", "1.5", "20", "--current", "0", "0", "-1", "1", "10",
                  "--no-share-rays", "--preview", "pit", "--save", out)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    assert "saved" in proc.stdout, proc.stdout[-1000:]
    bpy.ops.wm.open_mainfile(filepath=out)
    obj = bpy.data.objects["Torus"]
    assert obj.corrode.share_rays is False
    names = ct.rust_attributes(obj.data)
    assert "rust_field_current_2" in names and len(names) == 6 + 2 + 6, names
    assert obj.corrode.seed == 7 and len(obj.corrode.currents) == 2
    assert abs(obj.corrode.currents[0].intensity - 1.5) < 1e-6
    assert obj.corrode.preview == "rust_tendency_pit"
    assert obj.corrode.preview_material is not None
    assert ct.rust_attributes(bpy.data.objects["Rock"].data) == [], "only the named objects"


def test_batch_saves_in_place_without_save_option():
    source = _saved_scene("batch_inplace.blend")
    proc = _batch(source, "--objects", "Torus", "Rock", "--fields")
    assert proc.returncode == 0, proc.stderr[-2000:]
    bpy.ops.wm.open_mainfile(filepath=source)
    for name in ("Torus", "Rock"):
        assert len(ct.rust_attributes(bpy.data.objects[name].data)) == 12, name


def test_batch_simulate_writes_attributes_and_plot():
    source = _saved_scene("batch_sw_in.blend")
    out = os.path.join(ct.outdir(), "batch_sw_out.blend")
    plot = os.path.join(ct.outdir(), "batch_sw_history.png")
    for path in (out, plot):
        if os.path.exists(path):
            os.remove(path)
    proc = _batch(source, "--objects", "Torus", "--simulate", "seawater", "--iterations", "25",
                  "--frequency", "1/2", "--seeds", "5", "--seed", "3",
                  "--current", "1", "0", "0", "1", "15", "--current", "0", "1", "0", "0.8", "15",
                  "--blisters", "--show-rust", "--plot", plot, "--save", out)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    assert "history plot" in proc.stdout and "coverage" in proc.stdout, proc.stdout[-1000:]
    assert os.path.isfile(plot)
    with open(plot, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"
    bpy.ops.wm.open_mainfile(filepath=out)
    obj = bpy.data.objects["Torus"]
    naming = ct.submodule("blender.naming")
    missing = [n for n in naming.SEAWATER_ATTRIBUTES if n not in obj.data.attributes]
    assert missing == [], missing
    assert obj.data.attributes["rust_color"].data_type == 'FLOAT_COLOR'
    settings = obj.corrode
    assert (settings.iterations, settings.frequency, settings.seeds, settings.seed) == (25, '1/2', 5, 3)
    assert settings.history_image is not None and settings.history_image.packed_file is not None
    assert settings.history_image["corrode_iterations"] == 25
    assert "Corrode Blisters" in obj.data.shape_keys.key_blocks
    assert obj.material_slots[0].material.name == "Corrode Rust"
    assert "rust_magnetite" not in bpy.data.objects["Rock"].data.attributes


def test_batch_simulate_steady_current():
    source = _saved_scene("batch_sw_steady.blend")
    out = os.path.join(ct.outdir(), "batch_sw_steady_out.blend")
    proc = _batch(source, "--objects", "Torus", "--simulate", "seawater", "--iterations", "10",
                  "--current", "1", "0", "0", "1", "15", "--current", "0", "1", "0", "1", "15",
                  "--steady", "2", "--save", out)
    assert proc.returncode == 0, proc.stderr[-2000:]
    bpy.ops.wm.open_mainfile(filepath=out)
    settings = bpy.data.objects["Torus"].corrode
    assert settings.steady and settings.steady_current == 2
    assert settings.to_seawater_kwargs()["steady"] == 1


def test_batch_simulate_bad_arguments_fail_clearly():
    source = _saved_scene("batch_sw_badargs.blend")
    before = os.path.getmtime(source)
    cases = [
        (("--objects", "Torus", "--iterations", "5", "--fields"), "--simulate"),
        (("--objects", "Torus", "--simulate", "seawater", "--frequency", "1/4"), "--frequency"),
        (("--objects", "Torus", "--simulate", "atmospheric"), "--simulate"),
        (("--objects", "Torus", "--simulate", "seawater", "--current", "1", "0", "0", "1", "10",
          "--steady", "2"), "--steady"),
        (("--objects", "Torus", "--simulate", "seawater", "--seeds", "0"), "--seeds"),
        (("--objects", "Torus", "--simulate", "seawater", "--iterations", "-1"), "--iterations"),
    ]
    for args, needle in cases:
        proc = _batch(source, *args)
        assert proc.returncode == 2, (args, proc.returncode, proc.stderr[-800:])
        assert needle in proc.stderr, (args, proc.stderr[-800:])
    assert os.path.getmtime(source) == before, "nothing may be saved on error"


def test_batch_bad_object_name_fails_clearly():
    source = _saved_scene("batch_badname.blend")
    before = os.path.getmtime(source)
    proc = _batch(source, "--objects", "Torus", "NoSuchThing", "--fields")
    assert proc.returncode == 2, (proc.returncode, proc.stderr[-1000:])
    assert "no object named 'NoSuchThing'" in proc.stderr, proc.stderr[-1000:]
    assert os.path.getmtime(source) == before, "nothing may be saved on error"


def test_batch_bad_arguments_fail_clearly():
    source = _saved_scene("batch_badargs.blend")
    cases = [
        (("--objects", "Torus", "--fields", "--current", "1", "0"), "--current"),
        (("--objects", "Torus"), "nothing to do"),
        (("--fields",), "--objects"),
        (("--objects", "Torus", "--fields", "--current", "0", "0", "0", "1", "10"), "direction"),
        (("--objects", "Torus", "--preview", "rainbow"), "rainbow"),
        (("--objects", "Torus", "--fields", "--seed", "x"), "--seed"),
    ]
    for args, needle in cases:
        proc = _batch(source, *args)
        assert proc.returncode == 2, (args, proc.returncode, proc.stderr[-800:])
        assert needle in proc.stderr, (args, proc.stderr[-800:])


def test_batch_failed_run_exits_1():
    # A mesh without faces cannot be simulated: exit status 1, file not saved.
    mesh = bpy.data.meshes.new("Dots")
    mesh.from_pydata([(0, 0, 0), (1, 0, 0)], [], [])
    obj = bpy.data.objects.new("Dots", mesh)
    bpy.context.scene.collection.objects.link(obj)
    path = os.path.join(ct.outdir(), "batch_fail.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path, check_existing=False)
    before = os.path.getmtime(path)
    proc = _batch(path, "--objects", "Dots", "--fields")
    assert proc.returncode == 1, (proc.returncode, proc.stderr[-800:])
    assert "no faces" in proc.stderr, proc.stderr[-800:]
    assert os.path.getmtime(path) == before



# --- atmospheric settings -------------------------------------------------------------------

def _contact_scene(name, **torus_settings):
    """A small torus (0.39 m²) lying on a 2 m block (24 m²): a zinc torus there is accelerated by
    the area ratio, about 60, unless the clamp is lower. Its Object.corrode starts from
    torus_settings."""
    torus = ct.torus(name="Torus", major=0.2, minor=0.05, segments=24, rings=8)
    ct.cube(name="Block", size=2.0, location=(0.0, 0.0, -1.05))  # top face at the torus's bottom
    for key, value in torus_settings.items():
        setattr(torus.corrode, key, value)
    path = os.path.join(ct.outdir(), name)
    bpy.ops.wm.save_as_mainfile(filepath=path, check_existing=False)
    return path


def _fresh(path):
    if os.path.exists(path):
        os.remove(path)
    return path


CLIMATE = {"temperature": 18.0, "humidity": 85.0, "so2": 25.0, "chloride": 60.0}


def test_batch_atmospheric_settings_land_and_show_in_the_report():
    source = _contact_scene("batch_atm_flags_in.blend")
    bpy.ops.wm.open_mainfile(filepath=source)
    torus = bpy.data.objects["Torus"]
    group = torus.vertex_groups.new(name="corrode_scratch")  # painted scratches, no grease
    group.add(range(0, len(torus.data.vertices), 3), 1.0, 'REPLACE')
    bpy.ops.wm.save_mainfile()
    out = _fresh(os.path.join(ct.outdir(), "batch_atm_flags_out.blend"))
    proc = _batch(source, "--objects", "Torus", "--uv-create", "--simulate", "atmospheric",
                  "--years", "2", "--corrosivity", "climate",
                  "--climate-temperature", str(CLIMATE["temperature"]),
                  "--climate-humidity", str(CLIMATE["humidity"]), "--climate-so2", str(CLIMATE["so2"]),
                  "--climate-chloride", str(CLIMATE["chloride"]),
                  "--start-points", "4", "--no-new-start-points", "--mode", "pitting", "--pit-share", "0.2",
                  "--resolution", "32", "--nobility", "zinc", "--partners", "Block", "--k-ext", "80",
                  "--contact-tolerance", "0.01", "--max-galvanic-factor", "3", "--no-aeration",
                  "--aeration-distance", "0.05", "--scratch-strength", "40", "--grease-factor", "0.05",
                  "--no-occluders", "--save", out)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    assert "galvanic factor 3," in proc.stdout, proc.stdout[-1500:]
    assert "no vertex group corrode_grease; --grease-factor" in proc.stderr, proc.stderr[-1500:]
    assert "corrode_scratch" not in proc.stderr, "the scratch group is painted"
    bpy.ops.wm.open_mainfile(filepath=out)
    settings = bpy.data.objects["Torus"].corrode
    assert settings.corrosivity == 'CLIMATE'
    for key, value in CLIMATE.items():
        assert math.isclose(getattr(settings, "climate_" + key), value, rel_tol=1e-6), key
    assert settings.add_start_points is False and settings.aeration is False
    assert settings.nobility == 'ZINC' and settings.atmospheric_mode == 'PITTING'
    for key, value in (("pit_share", 0.2), ("k_ext", 80.0), ("contact_tolerance", 0.01),
                       ("max_galvanic_factor", 3.0), ("aeration_distance", 0.05),
                       ("scratch_strength", 40.0), ("grease_factor", 0.05)):
        assert math.isclose(getattr(settings, key), value, rel_tol=1e-6), (key, getattr(settings, key))
    report = _atmospheric_report(bpy.data.objects["Torus"])
    # The clamp, not the area ratio (about 60), sets the acceleration.
    assert report["galvanic_factor"] == 3.0 and report["contact_faces"] > 0, report
    assert not report["is_protected"], report
    assert report["aeration_faces"] == 0, report
    assert report["initial_start_points"] == 4 and report["start_points"] == 4, report
    # The climate's dose-response law, at 2 years, times the area and the clamped factor.
    expected = ct.submodule("sim").expected_loss(dict(CLIMATE), 2.0)
    assert report["law"] == expected["law"], (report["law"], expected["law"])
    assert math.isclose(report["target_mass_g"], expected["mass_g_per_m2"] * report["area_m2"] * 3.0,
                        rel_tol=1e-6), (report, expected)


def _atmospheric_report(obj):
    report = obj.corrode.get(ct.submodule("blender.naming").REPORT_KEY)
    return report.to_dict() if hasattr(report, "to_dict") else dict(report)


def test_batch_atmospheric_switches_on_and_reads_the_climate_of_the_object():
    # The artist left New Start Points and aeration off and chose Climate: the batch turns them
    # back on and changes one climate value without repeating --corrosivity climate.
    source = _contact_scene("batch_atm_on_in.blend", add_start_points=False, aeration=False,
                            corrosivity='CLIMATE', climate_so2=40.0)
    out = _fresh(os.path.join(ct.outdir(), "batch_atm_on_out.blend"))
    proc = _batch(source, "--objects", "Torus", "--uv-create", "--simulate", "atmospheric",
                  "--years", "1", "--resolution", "16", "--new-start-points", "--aeration",
                  "--climate-humidity", "60", "--nobility", "Stainless Steel", "--no-occluders",
                  "--save", out)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    bpy.ops.wm.open_mainfile(filepath=out)
    settings = bpy.data.objects["Torus"].corrode
    assert settings.add_start_points is True and settings.aeration is True
    assert settings.corrosivity == 'CLIMATE' and settings.nobility == 'STAINLESS_STEEL'
    assert math.isclose(settings.climate_humidity, 60.0) and math.isclose(settings.climate_so2, 40.0)
    law = ct.submodule("sim").expected_loss(settings.corrosivity_value(), 1.0)["law"]
    assert _atmospheric_report(bpy.data.objects["Torus"])["law"] == law


def test_batch_atmospheric_ranges_are_the_settings_own():
    # Each numeric flag takes its setting's hard minimum (float limits are float32 in RNA) and
    # refuses the value just below it, naming the flag; the same for the maximum where there is one.
    batch = ct.submodule("batch")
    base = ["--objects", "A", "--simulate", "atmospheric"]
    for flag, (setting, _) in batch.ATMOSPHERIC_NUMBERS.items():
        prop = bpy.types.Object.bl_rna.properties["corrode"].fixed_type.properties[setting]
        low, high = batch._setting_range(setting)
        assert low is not None and math.isclose(low, prop.hard_min, rel_tol=1e-6), (flag, low)
        assert high is None or math.isclose(high, prop.hard_max, rel_tol=1e-6), (flag, high)
        integer = prop.type == 'INT'
        step = 1 if integer else max(abs(low) * 1e-3, 1e-3)
        for value in (low,) + (() if high is None else (high,)):
            args = batch.parse(base + [flag, str(value)])
            assert getattr(args, flag[2:].replace("-", "_")) == value, flag
        outside = [low - step] + ([] if high is None else [high + step])
        for value in outside:
            exc = ct.raises(batch.BatchError, batch.parse, base + [flag, str(value)])
            assert str(exc).startswith(f"{flag} must be"), (flag, value, str(exc))
            assert f"{low:g}" in str(exc), (flag, str(exc))
        if not integer:
            exc = ct.raises(batch.BatchError, batch.parse, base + [flag, "nan"])
            assert flag in str(exc), (flag, str(exc))


def test_batch_atmospheric_choices():
    batch = ct.submodule("batch")
    base = ["--objects", "A", "--simulate", "atmospheric"]
    metals = batch.nobility_choices()
    assert list(metals)[0] == "magnesium" and metals["carbon-steel"] == 'CARBON_STEEL', metals
    assert batch.parse(base + ["--nobility", "cast_iron"]).nobility_setting == 'CAST_IRON'
    exc = ct.raises(batch.BatchError, batch.parse, base + ["--nobility", "unobtainium"])
    assert "--nobility 'unobtainium'" in str(exc) and "carbon-steel" in str(exc), exc
    assert batch.parse(base + ["--corrosivity", "Climate"]).corrosivity_setting == ('CLIMATE', None)
    exc = ct.raises(batch.BatchError, batch.parse, base + ["--corrosivity", "100,5"])
    assert "N between 0.01 and 2" in str(exc), exc
    exc = ct.raises(batch.BatchError, batch.parse, base + ["--corrosivity", "C9"])
    assert "climate" in str(exc) and "K,N" in str(exc), exc
    exc = ct.raises(batch.BatchError, batch.parse, base + ["--corrosivity", "c4", "--climate-so2", "5"])
    assert "--climate-so2 need --corrosivity climate" in str(exc), exc
    args = batch.parse(base + ["--no-aeration", "--new-start-points"])
    assert args.aeration is False and args.new_start_points is True
    args = batch.parse(base)
    assert args.aeration is None and args.new_start_points is None, "unset flags leave the object's"


def test_batch_atmospheric_bad_values_exit_2_and_save_nothing():
    source = _contact_scene("batch_atm_bad.blend")
    before = os.path.getmtime(source)
    run = ("--objects", "Torus", "--uv-create", "--simulate", "atmospheric")
    cases = [
        (run + ("--climate-humidity", "120"), "--climate-humidity must be between 0 and 100"),
        (run + ("--climate-temperature", "-80"), "--climate-temperature must be between -50 and 60"),
        (run + ("--grease-factor", "0"), "--grease-factor must be between 0.001 and 1"),
        (run + ("--max-galvanic-factor", "0.5"), "--max-galvanic-factor must be >= 1"),
        (run + ("--contact-tolerance", "-1"), "--contact-tolerance must be >= 0 (metres)"),
        (run + ("--k-ext", "lots"), "--k-ext"),
        (run + ("--nobility", "mithril"), "--nobility"),
        (run + ("--aeration", "--pit-share", "2"), "--pit-share must be between 0 and 1"),
        # The torus's corrosivity is C3: the climate values would change nothing.
        (run + ("--climate-chloride", "30"), "--climate-chloride need --corrosivity climate"),
        (("--objects", "Torus", "--simulate", "seawater", "--no-aeration", "--scratch-strength", "5"),
         "--scratch-strength, --aeration need --simulate atmospheric"),
    ]
    for args, needle in cases:
        proc = _batch(source, *args)
        assert proc.returncode == 2, (args, proc.returncode, proc.stderr[-800:])
        assert needle in proc.stderr, (args, proc.stderr[-800:])
    assert os.path.getmtime(source) == before, "nothing may be saved on error"


# --- the look ----------------------------------------------------------------------------------

def test_batch_look_reaches_the_objects_and_the_bake():
    source = _saved_scene("batch_look_in.blend")
    out = _fresh(os.path.join(ct.outdir(), "batch_look_out.blend"))
    folder = os.path.join(ct.outdir(), "batch_look_maps")
    shutil.rmtree(folder, ignore_errors=True)
    proc = _batch(source, "--objects", "Torus", "--simulate", "seawater", "--iterations", "10", "--no-occluders",
                  "--look-preset", "heavy SCALE", "--tone", "-0.3", "--uv-create", "--bake", folder,
                  "--bake-resolution", "64", "--bake-formats", "png", "--save", out)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    assert "'Torus': look: mill scale steel, relief 2, feature size 1.6×, tone -0.3" in proc.stdout, \
        proc.stdout[-1500:]
    expected = {"steel": "mill_scale", "relief": 2.0, "feature_scale": 1.6, "tone": -0.3}
    with open(os.path.join(folder, "Torus_bake.json"), encoding="utf-8") as f:
        baked = json.load(f)["settings"]["look"]
    assert {k: baked[k] for k in expected} == expected, baked
    bpy.ops.wm.open_mainfile(filepath=out)
    torus, rock = bpy.data.objects["Torus"], bpy.data.objects["Rock"]
    rust = ct.submodule("materials.rust")
    assert rust.object_look(torus) == expected, rust.object_look(torus)
    assert torus.corrode.look_steel == 'MILL_SCALE' and math.isclose(torus.corrode.look_tone, -0.3, rel_tol=1e-6)
    assert torus[rust.STEEL_PROPERTY] == "mill_scale" and math.isclose(torus[rust.LOOK_PROPERTIES["relief"]], 2.0)
    assert not rock.corrode.is_property_set("look_steel") and rust.STEEL_PROPERTY not in rock, "only the named objects"


def test_batch_look_alone_keeps_the_settings_not_given():
    source = _saved_scene("batch_look_only.blend")
    bpy.ops.wm.open_mainfile(filepath=source)
    bpy.data.objects["Torus"].corrode.look_tone = 0.4  # the artist's tone, left as it is
    bpy.ops.wm.save_mainfile()
    proc = _batch(source, "--objects", "Torus", "--steel", "machined", "--relief", "0", "--feature-scale", "20")
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    bpy.ops.wm.open_mainfile(filepath=source)
    look = ct.submodule("materials.rust").object_look(bpy.data.objects["Torus"])
    assert look == {"steel": "machined", "relief": 0.0, "feature_scale": 20.0, "tone": 0.4}, look


def test_batch_look_flags_parse():
    batch = ct.submodule("batch")
    args = batch.parse(["--objects", "A", "--look-preset", "Fresh rust"])
    assert args.look == {"preset": "Fresh rust", "settings": {}}, args.look
    assert batch.parse(["--objects", "A", "--look-preset", "weathered-steel"]).look["preset"] == "Weathered steel"
    args = batch.parse(["--objects", "A", "--show-rust", "--steel", "mill_scale", "--tone", "1"])
    assert args.look == {"preset": None, "settings": {"steel": "mill_scale", "tone": 1.0}}, args.look
    assert batch.parse(["--objects", "A", "--show-rust"]).look is None
    # The ranges are the Look panel's own, which are corrode.sim.look's.
    for flag, (key, setting, _) in batch.LOOK_NUMBERS.items():
        assert batch._setting_range(setting) == ct.submodule("sim.look")._RANGES[key], flag


def test_batch_bad_look_exits_2_and_saves_nothing():
    source = _saved_scene("batch_look_bad.blend")
    before = os.path.getmtime(source)
    cases = [
        (("--relief", "5"), "--relief must be between 0 and 4"),
        (("--feature-scale", "0"), "--feature-scale must be between 0.05 and 20 (times the measured feature lengths)"),
        (("--tone", "-2"), "--tone must be between -1 and 1"),
        (("--tone", "nan"), "--tone must be between -1 and 1"),
        (("--tone", "old"), "--tone"),
        (("--steel", "chrome"), "--steel: invalid choice: 'chrome'"),
        (("--look-preset", "Rusty"), "--look-preset 'Rusty': choose one of 'Fresh rust', 'Weathered steel'"),
    ]
    for args, needle in cases:
        proc = _batch(source, "--objects", "Torus", "--show-rust", *args)
        assert proc.returncode == 2, (args, proc.returncode, proc.stderr[-800:])
        assert needle in proc.stderr, (args, proc.stderr[-800:])
    assert os.path.getmtime(source) == before, "nothing may be saved on error"


ct.main(globals())
