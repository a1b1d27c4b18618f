"""corrode.simulate (the seawater model) through the operator's execute path on a generated
torus: every attribute in range, one undo step, nothing written on cancel or failure, reruns
replace, the Table 2 presets and trigger thresholds, arrow empties steering currents, the
Corrode Rust material."""

import inspect
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import corrode_testing as ct  # noqa: E402

import bpy  # noqa: E402
import numpy as np  # noqa: E402

LAYERS = ("rust_magnetite", "rust_hematite", "rust_deposit", "rust_pit", "rust_crack")
FLOATS = LAYERS + ("rust_blister", "rust_age", "rust_roughness", "rust_metallic", "rust_loss", "rust_thickness",
                   "rust_front")
KEY = "Corrode Blisters"


def _listeners():
    return ct.submodule("blender.fields_run").progress_listeners


def _torus(iterations=30, blisters=True):
    obj = ct.torus(segments=48, rings=16)
    ct.add_current(obj, direction=(1, 0, 0))
    ct.add_current(obj, direction=(0, 1, -0.5), intensity=0.7)
    obj.corrode.iterations = iterations
    obj.corrode.blister_displacement = blisters
    return obj


def _simulate(obj, **kwargs):
    ct.make_active(obj)
    return bpy.ops.corrode.simulate(**kwargs)


def _seawater_attributes(mesh):
    naming = ct.submodule("blender.naming")
    return sorted(n for n in mesh.attributes.keys() if n in naming.SEAWATER_ATTRIBUTES)


def _colors(mesh):
    return ct.submodule("blender.mesh_io").read_point_colors(mesh, "rust_color")


def _key_names(obj):
    keys = obj.data.shape_keys
    return [] if keys is None else list(keys.key_blocks.keys())


def _history_images():
    return [i.name for i in bpy.data.images if i.name.startswith("Corrode History")]


def test_writes_every_attribute_in_range():
    obj = _torus()
    assert _simulate(obj) == {'FINISHED'}
    mesh = obj.data
    naming = ct.submodule("blender.naming")
    assert _seawater_attributes(mesh) == sorted(naming.SEAWATER_ATTRIBUTES), mesh.attributes.keys()
    for name in FLOATS:
        v = ct.values(mesh, name)
        assert np.isfinite(v).all(), name
    for name in LAYERS + ("rust_roughness", "rust_metallic"):
        v = ct.values(mesh, name)
        assert v.min() >= 0.0 and v.max() <= 1.0 + 1e-6, (name, v.min(), v.max())
    oxide = np.maximum(ct.values(mesh, "rust_magnetite"), ct.values(mesh, "rust_hematite"))
    assert 0.0 < (oxide > 0).mean() < 1.0, "some but not all of the torus rusts in 30 iterations"
    age = ct.values(mesh, "rust_age")
    assert set(np.unique(age[age < 0])) <= {-1.0} and age.max() <= 30, (age.min(), age.max())
    assert (age >= 0).any() and ((age >= 0) == (age != -1)).all(), "rusted vertices have an age"
    blister = ct.values(mesh, "rust_blister")
    assert blister.min() >= 0.0 and blister.max() < 0.1, "blister heights are metres, small"
    for upper in ("rust_deposit", "rust_pit", "rust_crack"):
        assert (ct.values(mesh, upper)[oxide == 0] == 0).all(), f"{upper} without oxide below"
    attribute = mesh.attributes["rust_color"]
    assert attribute.domain == 'POINT' and attribute.data_type == 'FLOAT_COLOR'
    rgba = _colors(mesh)
    assert rgba[:, :3].min() >= 0.0 and rgba[:, :3].max() <= 1.0
    assert np.array_equal(rgba[:, 3], (age >= 0).astype(np.float32)), "alpha: the material's coverage"
    assert rgba[oxide > 0.5, :3].std(axis=0).max() >= 0.0
    assert not np.allclose(rgba[oxide > 0.5, :3].mean(0), rgba[oxide == 0, :3].mean(0)), \
        "rust and bare metal must differ in colour"
    assert _key_names(obj) == ["Basis", KEY]
    assert len(mesh.vertices) == 48 * 16


def test_blister_shape_key_moves_along_normals():
    obj = _torus()
    _simulate(obj)
    mesh = obj.data
    blister = ct.values(mesh, "rust_blister")
    assert blister.max() > 0, "no blisters grew"
    n = len(mesh.vertices)
    basis, raised = (np.empty(n * 3, dtype=np.float32) for _ in range(2))
    mesh.shape_keys.key_blocks["Basis"].data.foreach_get("co", basis)
    key = mesh.shape_keys.key_blocks[KEY]
    key.data.foreach_get("co", raised)
    offset = np.linalg.norm((raised - basis).reshape(n, 3), axis=1)
    assert np.allclose(offset, blister, atol=1e-6), np.abs(offset - blister).max()
    assert key.value == 1.0 and key.slider_min == 0.0 and key.slider_max == 1.0
    key.value = 0.0  # the user can turn it off
    bpy.context.view_layer.update()


def test_history_plot_image():
    obj = _torus()
    plot = os.path.join(ct.outdir(), "seawater_history_test.png")
    if os.path.exists(plot):
        os.remove(plot)
    assert _simulate(obj, plot_path=plot) == {'FINISHED'}
    assert os.path.isfile(plot)
    with open(plot, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"
    image = obj.corrode.history_image
    assert image is not None and image.name == "Corrode History Torus"
    assert image.packed_file is not None, "the plot is packed into the .blend"
    assert tuple(image.size) == (800, 400), tuple(image.size)
    assert image["corrode_iterations"] == 30 and image["corrode_nodes"] > 0
    assert 0.0 < image["corrode_coverage_magnetite"] <= 1.0


def test_one_undo_step():
    obj = _torus()
    name = obj.name
    bpy.ops.ed.undo_push(message="before corrode")
    ct.make_active(obj)
    assert bpy.ops.corrode.simulate('EXEC_DEFAULT', True) == {'FINISHED'}
    assert len(_seawater_attributes(bpy.data.objects[name].data)) == 13
    bpy.ops.ed.undo()
    obj = bpy.data.objects[name]
    assert _seawater_attributes(obj.data) == [], "one undo must remove every attribute of the run"
    assert _key_names(obj) == [], "one undo must remove the shape key"
    assert obj.corrode.history_image is None
    assert len(obj.corrode.currents) == 2
    bpy.ops.ed.redo()
    obj = bpy.data.objects[name]
    assert len(_seawater_attributes(obj.data)) == 13 and KEY in _key_names(obj)


def test_cancel_writes_nothing():
    obj = _torus()
    calls = []

    def cancel(fraction, stage):
        calls.append(stage)
        return len(calls) < 3

    _listeners().append(cancel)
    try:
        result = _simulate(obj)
    finally:
        _listeners().remove(cancel)
    assert calls and result == {'CANCELLED'}, (calls, result)
    assert _seawater_attributes(obj.data) == [] and _key_names(obj) == []
    assert _history_images() == [] and obj.corrode.history_image is None


def test_cancel_on_a_worker_thread():
    seawater_run = ct.submodule("blender.seawater_run")
    obj = _torus(iterations=200)
    run = seawater_run.SeawaterRun.prepare(bpy.context, obj, obj.corrode.to_seawater_kwargs())
    seen = []

    def cancel_in_steps(fraction, stage):
        seen.append(stage)
        return stage != "seawater steps"

    _listeners().append(cancel_in_steps)
    try:
        run.start_thread().join(120)
    finally:
        _listeners().remove(cancel_in_steps)
    assert run.done and run.cancelled and run.error is None, (run.done, run.cancelled, run.error)
    assert run.result is None and "seawater steps" in seen
    assert _seawater_attributes(obj.data) == []


def test_failure_writes_nothing_and_keeps_earlier_run():
    obj = _torus()
    _simulate(obj)
    before = {n: ct.values(obj.data, n).copy() for n in FLOATS}
    colors = _colors(obj.data).copy()
    obj.corrode.currents[0].direction = (0, 0, 0)
    obj.corrode.seed = 42
    exc = ct.raises(RuntimeError, _simulate, obj)
    assert "direction" in str(exc), exc
    for name, v in before.items():
        assert np.array_equal(v, ct.values(obj.data, name)), f"{name} changed by a failed run"
    assert np.array_equal(colors, _colors(obj.data))
    assert _key_names(obj) == ["Basis", KEY] and _history_images() == ["Corrode History Torus"]


def test_topology_changing_modifier_is_refused():
    obj = _torus()
    obj.modifiers.new("Subdivision", 'SUBSURF')
    exc = ct.raises(RuntimeError, _simulate, obj)
    assert "vertex count" in str(exc), exc
    assert _seawater_attributes(obj.data) == [] and _key_names(obj) == []


def test_rerun_replaces():
    obj = _torus()
    ct.submodule("materials.rust").show(obj)
    for seed in (1, 2, 3):
        obj.corrode.seed = seed
        assert _simulate(obj) == {'FINISHED'}
        ct.submodule("materials.rust").show(obj)
    names = [a.name for a in obj.data.attributes]
    assert len(names) == len(set(names)) and not [n for n in names if n.startswith("rust_") and "." in n]
    assert len(_seawater_attributes(obj.data)) == 13
    assert _key_names(obj) == ["Basis", KEY], _key_names(obj)
    assert _history_images() == ["Corrode History Torus"], _history_images()
    assert [m.name for m in bpy.data.materials] == ["Corrode Rust"]
    assert sorted(g.name for g in bpy.data.node_groups) == [
        "Corrode Rust Look", "Corrode Rust Surface", "Corrode Rust Time"]
    # The rerun starts from the bare shape, not from the raised blisters of the run before.
    obj.corrode.seed = 3
    first = ct.values(obj.data, "rust_magnetite").copy()
    _simulate(obj)
    assert np.array_equal(first, ct.values(obj.data, "rust_magnetite"))


def test_rerun_without_blisters_removes_the_key():
    obj = _torus()
    _simulate(obj)
    obj.corrode.blister_displacement = False
    _simulate(obj)
    assert KEY not in _key_names(obj)


def test_same_name_other_type_is_replaced():
    obj = _torus(blisters=False)
    obj.data.attributes.new("rust_color", 'FLOAT', 'CORNER')
    obj.data.attributes.new("rust_pit", 'INT', 'POINT')
    _simulate(obj)
    assert obj.data.attributes["rust_color"].data_type == 'FLOAT_COLOR'
    assert obj.data.attributes["rust_pit"].data_type == 'FLOAT'


def test_table2_preset_restores_weights():
    sim = ct.submodule("sim")
    naming = ct.submodule("blender.naming")
    assert naming.TABLE2_WEIGHTS == {k: tuple(v) for k, v in sim.TABLE2_WEIGHTS.items()}
    obj = ct.torus()
    settings = obj.corrode
    table2 = [list(sim.TABLE2_WEIGHTS[name]) for name in sim.RUST_TYPES]
    assert np.allclose(settings.weight_rows(), table2), "the default grid is Table 2"
    settings.weights_pit = (1, 1, 1, 1, 1, 1)
    settings.weights_magnetite[4] = -0.9
    assert bpy.ops.corrode.weights_preset(preset='NO_CURRENT') == {'FINISHED'}
    assert all(row[4] == 0.0 for row in settings.weight_rows())
    assert bpy.ops.corrode.weights_preset(preset='EQUAL') == {'FINISHED'}
    assert np.allclose(settings.weight_rows(), 1.0 / 6.0)
    assert bpy.ops.corrode.weights_preset(preset='TABLE2') == {'FINISHED'}
    assert np.allclose(settings.weight_rows(), table2)
    assert np.allclose(settings.to_seawater_kwargs()["weights"], table2)


def test_weights_reach_the_simulation():
    obj = _torus(blisters=False)
    _simulate(obj)
    table2 = ct.values(obj.data, "rust_hematite").copy()
    obj.corrode.weights_hematite = (0, 0, 0, 1, 0, 0)
    _simulate(obj)
    assert not np.array_equal(table2, ct.values(obj.data, "rust_hematite"))


def test_settings_defaults_match_the_model():
    sim = ct.submodule("sim")
    defaults = {k: p.default for k, p in inspect.signature(sim.simulate_seawater).parameters.items()}
    obj = ct.torus()
    kwargs = obj.corrode.to_seawater_kwargs()
    for name in ("iterations", "frequency", "steady", "seeds", "lifespan", "spacing", "feedback",
                 "blister_scale"):
        assert kwargs[name] == defaults[name] or (
            isinstance(defaults[name], float) and math.isclose(kwargs[name], defaults[name], rel_tol=1e-6)), \
            (name, kwargs[name], defaults[name])
    assert obj.corrode.model == 'SEAWATER'


def test_trigger_settings_reach_the_run():
    """The Triggers sub-panel's settings arrive as simulate_seawater's keyword arguments, and
    drawing seeds by index instead of by position changes where the rust grows."""
    sim = ct.submodule("sim")
    defaults = {k: p.default for k, p in inspect.signature(sim.simulate_seawater).parameters.items()}
    obj = _torus(iterations=25, blisters=False)
    kwargs = obj.corrode.to_seawater_kwargs()
    for name in ("trigger_deviations", "pit_trigger_deviations", "crack_trigger_deviations",
                 "seeds_by_position"):
        assert math.isclose(kwargs[name], defaults[name], rel_tol=1e-6), (name, kwargs[name])
    assert _simulate(obj) == {'FINISHED'}
    by_position = ct.values(obj.data, "rust_magnetite").copy()

    seen = []
    real = sim.simulate_seawater

    def spy(*args, **kw):
        seen.append(kw)
        return real(*args, **kw)

    sim.simulate_seawater = spy
    try:
        obj.corrode.seeds_by_position = False
        assert _simulate(obj) == {'FINISHED'}
        by_index = ct.values(obj.data, "rust_magnetite").copy()
        obj.corrode.trigger_deviations = 0.75
        obj.corrode.pit_trigger_deviations = 3.25
        obj.corrode.crack_trigger_deviations = 1.25
        assert _simulate(obj) == {'FINISHED'}
    finally:
        sim.simulate_seawater = real
    assert len(seen) == 2 and seen[0]["seeds_by_position"] is False
    assert not np.array_equal(by_position, by_index), "seeds by index must start elsewhere"
    passed = seen[1]
    assert (passed["trigger_deviations"], passed["pit_trigger_deviations"],
            passed["crack_trigger_deviations"], passed["seeds_by_position"]) == (0.75, 3.25, 1.25, False), passed


def test_batch_trigger_flags_set_the_settings():
    batch = ct.submodule("batch")
    obj = ct.torus()
    args = batch.parse(["--objects", obj.name, "--simulate", "seawater", "--trigger-deviations", "1.25",
                        "--pit-trigger-deviations", "3", "--crack-trigger-deviations", "2.75",
                        "--seeds-by-index"])
    batch._apply_settings(obj, args)
    kwargs = obj.corrode.to_seawater_kwargs()
    assert (kwargs["trigger_deviations"], kwargs["pit_trigger_deviations"],
            kwargs["crack_trigger_deviations"], kwargs["seeds_by_position"]) == (1.25, 3.0, 2.75, False)
    exc = ct.raises(batch.BatchError, batch.parse, ["--objects", "A", "--fields",
                                                    "--pit-trigger-deviations", "2"])
    assert "--simulate seawater" in str(exc), exc
    exc = ct.raises(batch.BatchError, batch.parse, ["--objects", "A", "--simulate", "seawater",
                                                    "--trigger-deviations", "-1"])
    assert ">= 0" in str(exc), exc


def test_frequency_and_steady():
    obj = ct.torus()
    settings = obj.corrode
    for choice, value in (('1', 1.0), ('1/2', 0.5), ('1/3', 1.0 / 3.0)):
        settings.frequency = choice
        assert math.isclose(settings.to_seawater_kwargs()["frequency"], value)
    settings.frequency = 'CUSTOM'
    settings.frequency_q = 5
    assert math.isclose(settings.to_seawater_kwargs()["frequency"], 0.2)
    assert settings.to_seawater_kwargs()["steady"] is None
    ct.add_current(obj)
    ct.add_current(obj, direction=(0, 1, 0))
    settings.steady = True
    settings.steady_current = 2
    assert settings.to_seawater_kwargs()["steady"] == 1
    settings.steady_current = 9  # clamped to the last current
    assert settings.to_seawater_kwargs()["steady"] == 1


def test_arrow_empty_gives_the_direction():
    obj = ct.torus(segments=48, rings=16)
    current = ct.add_current(obj, direction=(1, 0, 0))
    obj.corrode.iterations = 20
    ct.make_active(obj)
    assert bpy.ops.corrode.current_arrow_add() == {'FINISHED'}
    arrow = current.arrow
    assert arrow is not None and arrow.type == 'EMPTY' and arrow.empty_display_type == 'SINGLE_ARROW'
    axis = np.array(arrow.matrix_world.to_3x3().col[2])
    assert np.allclose(axis, (1, 0, 0), atol=1e-6), axis
    assert arrow.name in bpy.context.view_layer.objects
    # Turn the arrow to flow along -Y, as an artist would in the viewport.
    arrow.rotation_mode = 'XYZ'
    arrow.rotation_euler = (math.radians(90), 0, 0)
    bpy.context.view_layer.update()
    assert np.allclose(current.world_direction(), (0, -1, 0), atol=1e-6), current.world_direction()
    assert np.allclose(obj.corrode.to_seawater_kwargs()["currents"][0]["direction"], (0, -1, 0), atol=1e-6)
    _simulate(obj)
    with_arrow = ct.values(obj.data, "rust_hematite").copy()
    axis = current.world_direction()
    current.arrow = None
    current.direction = axis
    _simulate(obj)
    assert np.array_equal(with_arrow, ct.values(obj.data, "rust_hematite")), \
        "a run with the arrow equals a run with its direction typed in"
    current.direction = (1, 0, 0)
    _simulate(obj)
    assert not np.array_equal(with_arrow, ct.values(obj.data, "rust_hematite"))


def test_rust_material_builds():
    obj = _torus(blisters=False)
    _simulate(obj)
    assert bpy.ops.corrode.rust_material(action='SHOW') == {'FINISHED'}
    material = bpy.data.materials["Corrode Rust"]
    assert all(s.link == 'OBJECT' and s.material == material for s in obj.material_slots)
    nodes = material.node_tree.nodes
    names = {n.attribute_name for n in nodes if n.bl_idname == "ShaderNodeAttribute"}
    assert {"rust_color", "rust_front", "rust_thickness", "rust_loss", "rust_age"} <= names, names
    group = bpy.data.node_groups["Corrode Rust Surface"]
    linked = {l.to_socket.name for l in group.links if l.to_node.bl_idname == "ShaderNodeBsdfPrincipled"}
    assert {"Base Color", "Roughness", "Metallic", "Normal", "Alpha"} <= linked, linked
    out = [(l.to_node.target, l.to_socket.name) for l in material.node_tree.links
           if l.to_node.bl_idname == "ShaderNodeOutputMaterial"]
    assert sorted(out) == [("CYCLES", "Displacement"), ("CYCLES", "Surface"), ("EEVEE", "Surface")], out
    assert bpy.ops.corrode.rust_material(action='SHOW') == {'FINISHED'}
    assert [m.name for m in bpy.data.materials] == ["Corrode Rust"]
    assert bpy.ops.corrode.rust_material(action='HIDE') == {'FINISHED'}
    assert len(obj.data.materials) == 0, "the slot added for the material must go again"


def test_rust_renders_with_cycles():
    obj = _torus(iterations=40, blisters=False)
    _simulate(obj)
    bpy.ops.corrode.rust_material(action='SHOW')
    scene = bpy.context.scene
    camera = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    scene.collection.objects.link(camera)
    camera.location = (0, -3.5, 2.5)
    camera.rotation_euler = (math.radians(55), 0, 0)
    scene.camera = camera
    light = bpy.data.objects.new("Sun", bpy.data.lights.new("Sun", 'SUN'))
    scene.collection.objects.link(light)
    scene.render.engine = 'CYCLES'
    scene.cycles.samples = 4
    scene.cycles.use_denoising = False
    scene.render.resolution_x, scene.render.resolution_y = 160, 100
    scene.render.resolution_percentage = 100
    path = os.path.join(ct.outdir(), "seawater_render_test.png")
    scene.render.filepath = path
    bpy.ops.render.render(write_still=True)
    assert os.path.isfile(path)


def test_worker_thread_run_commits_in_main_thread():
    seawater_run = ct.submodule("blender.seawater_run")
    obj = _torus()
    run = seawater_run.SeawaterRun.prepare(bpy.context, obj, obj.corrode.to_seawater_kwargs(),
                                           blister_displacement=True)
    run.start_thread().join(120)
    assert run.done and not run.cancelled and run.error is None, run.error
    assert _seawater_attributes(obj.data) == [] and _key_names(obj) == []
    written = run.commit(bpy.data.objects)
    assert sorted(written) == _seawater_attributes(obj.data)
    assert KEY in _key_names(obj)


ct.main(globals())
