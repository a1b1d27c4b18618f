"""The look's settings on Object.corrode (ui/look_properties.py): they mirror corrode.sim.look, a
change writes the object properties the Corrode Rust material reads, materials.rust.object_look
takes them (and the properties of files saved before them), the preset operator, a run keeping
the look, the bake drawing it (its <name>_bake.json) and the Look panel noticing maps baked with
another look; Live Preview does not rerun for a look change."""

import json
import os
import shutil
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import corrode_testing as ct  # noqa: E402

import bpy  # noqa: E402


def _rust():
    return ct.submodule("materials.rust")


def _look():
    return ct.submodule("sim.look")


def _setting(name):
    return bpy.types.Object.bl_rna.properties["corrode"].fixed_type.properties[name]


def _seawater_torus(iterations=15):
    obj = ct.torus(segments=32, rings=12)
    ct.add_current(obj, direction=(1, 0, 0))
    obj.corrode.iterations = iterations
    obj.corrode.blister_displacement = False
    obj.corrode.use_occluders = False
    ct.make_active(obj)
    assert bpy.ops.corrode.simulate() == {'FINISHED'}
    return obj


def _material_look(obj):
    """The look as the material reads it: the object's custom properties."""
    rust = _rust()
    return {"steel": obj[rust.STEEL_PROPERTY], "relief": obj[rust.LOOK_PROPERTIES["relief"]],
            "feature_scale": obj[rust.LOOK_PROPERTIES["feature_scale"]], "tone": obj[rust.LOOK_PROPERTIES["tone"]]}


def _close(a, b):
    return a.keys() == b.keys() and all(a[k] == b[k] if isinstance(a[k], str) else abs(a[k] - b[k]) < 1e-6
                                        for k in a)


def test_settings_mirror_corrode_sim_look():
    look = _look()
    steel = _setting("look_steel")
    assert [item.identifier.lower() for item in steel.enum_items] == list(look.STEEL_CONDITIONS)
    assert steel.default.lower() == look.LOOK_DEFAULTS["steel"]
    for key, (low, high) in look._RANGES.items():
        prop = _setting("look_" + key)
        assert (round(prop.hard_min, 6), round(prop.hard_max, 6)) == (low, high), (key, prop.hard_min, prop.hard_max)
        assert prop.default == look.LOOK_DEFAULTS[key], key
    items = ct.submodule("ui.look_properties").preset_items()
    assert [name for _, name, _ in items] == list(look.LOOK_PRESETS), items
    labels = {name: _setting(name).name for name in ("look_steel", "look_relief", "look_feature_scale", "look_tone")}
    assert labels == {"look_steel": "Bare Steel", "look_relief": "Relief", "look_feature_scale": "Feature Size",
                      "look_tone": "Rust Tone"}, labels


def test_a_change_writes_what_the_material_reads():
    rust, look = _rust(), _look()
    obj = ct.torus()
    material = rust.show(obj)
    assert _close(_material_look(obj), look.LOOK_DEFAULTS)
    settings = obj.corrode
    settings.look_relief = 2.5
    settings.look_feature_scale = 0.4
    settings.look_tone = -0.5
    settings.look_steel = 'MILL_SCALE'
    expected = {"steel": "mill_scale", "relief": 2.5, "feature_scale": 0.4, "tone": -0.5}
    assert _close(_material_look(obj), expected), _material_look(obj)
    assert rust.object_look(obj) == expected, rust.object_look(obj)  # as typed, not as float32
    color, roughness, metallic = look.steel_appearance("mill_scale")
    assert [round(c, 6) for c in obj[rust.STEEL_COLOR_PROPERTY]] == [round(c, 6) for c in color]
    assert (obj[rust.STEEL_ROUGHNESS_PROPERTY], obj[rust.STEEL_METALLIC_PROPERTY]) == (roughness, metallic)
    # The material reads them where it is: nothing rebuilt, nothing duplicated.
    assert [m.name for m in bpy.data.materials] == [material.name]
    assert obj.material_slots[0].material == material


def test_scripts_setting_the_properties_move_the_panel():
    rust = _rust()
    obj = ct.torus()
    rust.set_look_properties(obj, {"steel": "machined", "relief": 3.0, "tone": 0.25})
    settings = obj.corrode
    assert settings.look_steel == 'MACHINED' and abs(settings.look_relief - 3.0) < 1e-6
    assert abs(settings.look_tone - 0.25) < 1e-6 and settings.look_feature_scale == 1.0
    assert rust.object_look(obj) == {"steel": "machined", "relief": 3.0, "feature_scale": 1.0, "tone": 0.25}


def test_files_from_before_keep_their_look():
    """An object whose look is only in its custom properties (saved before Object.corrode had the
    settings): the material and the bake keep it, and the first change in the panel brings the
    panel's other settings to it rather than back to the defaults."""
    rust = _rust()
    obj = ct.torus()
    obj[rust.LOOK_PROPERTIES["relief"]] = 2.0
    obj[rust.STEEL_PROPERTY] = "machined"
    assert not obj.corrode.is_property_set("look_relief")
    assert rust.object_look(obj) == {"steel": "machined", "relief": 2.0, "feature_scale": 1.0, "tone": 0.0}
    rust.show(obj)
    assert obj[rust.LOOK_PROPERTIES["relief"]] == 2.0
    obj.corrode.look_tone = 0.5
    assert _close(_material_look(obj), {"steel": "machined", "relief": 2.0, "feature_scale": 1.0, "tone": 0.5})
    assert obj.corrode.look_steel == 'MACHINED' and abs(obj.corrode.look_relief - 2.0) < 1e-6


def test_preset_sets_every_setting():
    look = _look()
    obj = ct.torus()
    obj.corrode.look_tone = -0.9
    ct.make_active(obj)
    assert bpy.ops.corrode.look_preset(preset='MARINE') == {'FINISHED'}
    assert _rust().object_look(obj) == look.LOOK_PRESETS["Marine"]
    assert _close(_material_look(obj), look.LOOK_PRESETS["Marine"])
    assert bpy.ops.corrode.look_preset(preset='HEAVY_SCALE') == {'FINISHED'}
    assert obj.corrode.look_steel == 'MILL_SCALE'
    assert bpy.ops.corrode.look_preset(preset='WEATHERED_STEEL') == {'FINISHED'}
    assert _close(_material_look(obj), look.LOOK_DEFAULTS)


def test_a_run_keeps_the_look():
    obj = ct.torus(segments=32, rings=12)
    obj.corrode.look_relief = 1.8
    obj.corrode.look_steel = 'MACHINED'
    ct.add_current(obj, direction=(1, 0, 0))
    obj.corrode.iterations = 10
    ct.make_active(obj)
    assert bpy.ops.corrode.simulate() == {'FINISHED'}
    assert obj[_rust().STEEL_PROPERTY] == "machined"
    assert abs(obj[_rust().LOOK_PROPERTIES["relief"]] - 1.8) < 1e-6
    assert obj.corrode.look_steel == 'MACHINED'


def test_look_changes_do_not_rerun_live_preview():
    preview_mode = ct.submodule("ui.preview_mode")
    obj = ct.torus()
    before = preview_mode.fingerprint(obj)
    obj.corrode.look_relief = 3.0
    obj.corrode.look_steel = 'MILL_SCALE'
    assert preview_mode.fingerprint(obj) == before


def test_the_bake_draws_the_objects_look():
    look = _look()
    obj = _seawater_torus()
    assert bpy.ops.corrode.uv_create() == {'FINISHED'}
    assert bpy.ops.corrode.look_preset(preset='HEAVY_SCALE') == {'FINISHED'}
    obj.corrode.look_tone = -0.2
    folder = os.path.join(ct.outdir(), "look_bake")
    shutil.rmtree(folder, ignore_errors=True)
    assert bpy.ops.corrode.bake(directory=folder, resolution=64, formats={'PNG'}) == {'FINISHED'}
    with open(os.path.join(folder, "Torus_bake.json"), encoding="utf-8") as f:
        baked = json.load(f)["settings"]["look"]
    expected = dict(look.LOOK_PRESETS["Heavy scale"], tone=-0.2)
    assert {k: baked[k] for k in expected} == expected, baked
    # The Look panel says when the maps were baked with another look than the object's.
    look_panels = ct.submodule("ui.look_panels")
    assert obj.corrode["bake_report"]["look"].to_dict() == expected
    assert not look_panels.baked_look_differs(obj)
    obj.corrode.look_relief = 0.5
    assert look_panels.baked_look_differs(obj)
    ct.make_active(obj)
    assert bpy.ops.corrode.rust_material(action='SHOW') == {'FINISHED'}  # the attributes: live
    assert not look_panels.baked_look_differs(obj)


def test_feature_size_hint_shows_lengths():
    look_panels = ct.submodule("ui.look_panels")
    assert look_panels.feature_sizes(bpy.context, 1.0) == ["specks 1.4 mm", "blotches 2.2 cm"]
    assert look_panels.feature_sizes(bpy.context, 0.5) == ["specks 0.7 mm", "blotches 1.1 cm"]
    units = bpy.context.scene.unit_settings
    units.system = 'IMPERIAL'  # the scene's own units
    try:
        imperial = look_panels.feature_sizes(bpy.context, 10.0)
    finally:
        units.system = 'METRIC'
    inches = [bpy.utils.units.to_string('IMPERIAL', 'LENGTH', metres, precision=2) for metres in (0.014, 0.22)]
    assert imperial == [f"specks {inches[0]}", f"blotches {inches[1]}"] and "mm" not in imperial[0], imperial
    assert [look_panels.factor_text(v) for v in (0.05, 1.3, 20.0)] == ["0.05×", "1.3×", "20.0×"]


if __name__ == "__main__":
    ct.main(globals())
