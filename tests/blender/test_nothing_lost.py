"""Nothing lost in Blender, for every operator that writes results (corrode.compute_fields,
corrode.simulate with the Seawater and the Atmospheric model, corrode.bake), each on an object
an artist has already worked on (UV map, own material, own attributes, vertex group, shape key,
a deforming modifier, the results and material of an earlier run):

- a failed run (bad settings, or an error raised in the middle of the run) and a cancelled one
  (at the first progress report and near the end) leave a full fingerprint of the object and of
  the file's materials, images and node groups (scene_fingerprint.py) exactly as it was, and a
  re-bake cancelled into the folder of an earlier bake leaves those files' bytes alone;
- a finished run is one undo step: one undo brings back the whole fingerprint, redo the run's;
- a second run with the same settings gives the same fingerprint (replaced, not duplicated),
  a third with another seed the same attributes, images, materials and node groups;
- a saved and reopened .blend has the same fingerprint (results and Object.corrode settings);
- the original mesh data stays as it was under a deforming modifier, the run measures the
  evaluated mesh (its result is the model's on the evaluated positions, bit for bit), and
  topology-changing modifiers (Array, Bevel) are refused with nothing changed.
"""

import os
import shutil
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import corrode_testing as ct  # noqa: E402
import scene_fingerprint as sf  # noqa: E402

import bpy  # noqa: E402
import numpy as np  # noqa: E402

OPERATORS = ("fields", "seawater", "atmospheric", "bake")


def _listeners():
    return ct.submodule("blender.fields_run").progress_listeners


def _folder(name):
    path = os.path.join(ct.outdir(), "nothing_lost", name)
    shutil.rmtree(path, ignore_errors=True)
    os.makedirs(path)
    return path


def worked_on_torus(name="Torus"):
    """A torus an artist has worked on: UV map, own material, own point and corner attributes,
    a vertex group, a shape key half applied, a Displace modifier and two currents."""
    obj = ct.torus(name=name, segments=32, rings=12)
    ct.make_active(obj)
    assert bpy.ops.corrode.uv_create() == {'FINISHED'}
    paint = bpy.data.materials.new("Paint")
    paint.use_nodes = True
    obj.data.materials.append(paint)
    mesh = obj.data
    n = len(mesh.vertices)
    user = mesh.attributes.new("user_paint", 'FLOAT', 'POINT')
    user.data.foreach_set("value", np.linspace(0, 1, n, dtype=np.float32))
    corner = mesh.attributes.new("user_tint", 'FLOAT_COLOR', 'CORNER')
    corner.data.foreach_set("color", np.tile([0.2, 0.4, 0.6, 1.0], len(mesh.loops)).astype(np.float32))
    group = obj.vertex_groups.new(name="user_group")
    group.add(list(range(0, n, 3)), 0.5, 'REPLACE')
    obj.shape_key_add(name="Basis")
    key = obj.shape_key_add(name="user_key")
    co = np.empty(n * 3, dtype=np.float32)
    key.data.foreach_get("co", co)
    key.data.foreach_set("co", (co.reshape(-1, 3) * [1.0, 1.0, 1.3]).astype(np.float32).reshape(-1))
    key.value = 0.4
    mod = obj.modifiers.new("Displace", 'DISPLACE')
    mod.strength = 0.03
    ct.add_current(obj, direction=(1, 0, 0))
    ct.add_current(obj, direction=(0, 1, -0.5), intensity=0.7)
    s = obj.corrode
    s.use_occluders = False
    s.seed = 3
    s.iterations = 12
    s.blister_displacement = True
    s.atmospheric_years = 2.0
    s.resolution = 64
    s.bake_resolution = '512'
    s.bake_margin = 4
    s.bake_exr = False
    bpy.context.view_layer.update()
    return obj


def prepared(op, name="Torus", earlier=True):
    """A worked-on torus set up for `op`; with `earlier`, the results of an earlier run of it
    (and its material shown) are on the object already."""
    obj = worked_on_torus(name)
    s = obj.corrode
    if op == "atmospheric":
        s.model = 'ATMOSPHERIC'
    if op == "bake":
        s.bake_directory = _folder(f"{name}_maps")
        assert run(obj, "seawater") == {'FINISHED'}
    if earlier:
        assert run(obj, op) == {'FINISHED'}
        ct.make_active(obj)
        if op == "fields":
            assert bpy.ops.corrode.preview(action='SHOW') == {'FINISHED'}
        elif op != "bake":
            assert bpy.ops.corrode.rust_material(action='SHOW') == {'FINISHED'}
    return obj


def run(obj, op, undo=False):
    ct.make_active(obj)
    args = ('EXEC_DEFAULT', True) if undo else ()
    if op == "fields":
        return bpy.ops.corrode.compute_fields(*args)
    if op == "bake":
        return bpy.ops.corrode.bake(*args)
    obj.corrode.model = 'ATMOSPHERIC' if op == "atmospheric" else 'SEAWATER'
    return bpy.ops.corrode.simulate(*args)


def break_settings(obj, op):
    """Settings the model refuses once it runs (not before: prepare accepts them)."""
    s = obj.corrode
    if op in ("fields", "seawater"):
        s.currents[0].direction = (0, 0, 0)
    elif op == "atmospheric":
        s.corrosivity = 'CUSTOM'
        s.custom_k = 0.0
    elif s.maps_oxides is not None:  # a layer the baker refuses: non-finite texels in the run's maps
        pixels = np.empty(len(s.maps_oxides.pixels), dtype=np.float32)
        s.maps_oxides.pixels.foreach_get(pixels)
        pixels[::7] = np.nan
        s.maps_oxides.pixels.foreach_set(pixels)
    else:  # ... or non-finite values in an attribute
        values = ct.values(obj.data, "rust_hematite").copy()
        values[::7] = np.nan
        obj.data.attributes["rust_hematite"].data.foreach_set("value", values)


def folder_bytes(folder):
    out = {}
    for name in sorted(os.listdir(folder)):
        with open(os.path.join(folder, name), "rb") as f:
            out[name] = sf.digest(np.frombuffer(f.read(), dtype=np.uint8))
    return out


def _expect_refused(obj, op, listener=None):
    """Run op; it must end without writing: CANCELLED, or an error report (RuntimeError)."""
    if listener is not None:
        _listeners().append(listener)
    try:
        try:
            result = run(obj, op)
        except RuntimeError as exc:
            return str(exc)
    finally:
        if listener is not None:
            _listeners().remove(listener)
    assert result == {'CANCELLED'}, f"{op} ended with {result}, expected CANCELLED"
    return "cancelled"


def _failure_case(op, how):
    def case():
        obj = prepared(op)
        if how == "settings":
            break_settings(obj, op)
        bpy.context.view_layer.update()
        folder = obj.corrode.bake_directory if op == "bake" else None
        files = folder_bytes(folder) if folder else None
        before = sf.of_object(obj)
        calls = []

        def listener(fraction, stage):
            calls.append((fraction, stage))
            if how == "raise" and len(calls) == 2:
                raise RuntimeError("failure injected by the test")
            if how == "cancel_first":
                return False
            if how == "cancel_late" and fraction >= 0.9:
                return False
            return None

        message = _expect_refused(obj, op, listener)
        assert calls or how == "settings", f"{op} never reported progress"
        if how == "raise":
            assert "injected" in message, message
        elif how == "settings":
            assert message != "cancelled", f"{op} with broken settings was not reported as failed"
        else:
            assert message == "cancelled", message
        if how == "cancel_late":
            assert max(f for f, _ in calls) >= 0.9, f"{op} never got near the end: {calls[-3:]}"
        obj = bpy.data.objects["Torus"]
        sf.assert_same(before, sf.of_object(obj), f"{op} after a {how} run")
        if folder:
            assert folder_bytes(folder) == files, "the earlier bake's files changed"
    case.__name__ = f"test_{op}_{how}_leaves_everything"
    return case


for _op in OPERATORS:
    for _how in ("settings", "raise", "cancel_first", "cancel_late"):
        _case = _failure_case(_op, _how)
        globals()[_case.__name__] = _case


def _refused_modifier_case(op, kind):
    def case():
        obj = prepared(op)
        mod = obj.modifiers.new(kind.title(), kind)
        if kind == 'ARRAY':
            mod.count = 2
        else:
            mod.width = 0.01
        bpy.context.view_layer.update()
        before = sf.of_object(obj)
        calls = []
        message = _expect_refused(obj, op, lambda f, s: calls.append(s))
        assert "vertex count" in message, message
        assert calls == [], f"{op} ran although its mesh was refused"
        sf.assert_same(before, sf.of_object(obj), f"{op} refused for a {kind} modifier")
    case.__name__ = f"test_{op}_refuses_{kind.lower()}_and_keeps_everything"
    return case


for _op in OPERATORS:
    for _kind in ('ARRAY', 'BEVEL'):
        _case = _refused_modifier_case(_op, _kind)
        globals()[_case.__name__] = _case


def _undo_case(op):
    def case():
        obj = prepared(op, earlier=False)  # for the bake: after the seawater run, its own step
        bpy.ops.ed.undo_push(message="before corrode")
        before = sf.of_object(obj)
        assert run(obj, op, undo=True) == {'FINISHED'}
        after = sf.of_object(bpy.data.objects["Torus"])
        assert sf.differences(before, after), f"{op} changed nothing"
        bpy.ops.ed.undo()
        sf.assert_same(before, sf.of_object(bpy.data.objects["Torus"]), f"one undo of {op}")
        bpy.ops.ed.redo()
        sf.assert_same(after, sf.of_object(bpy.data.objects["Torus"]), f"redo of {op}")
    case.__name__ = f"test_{op}_is_one_undo_step"
    return case


def _rerun_case(op):
    def case():
        obj = prepared(op)
        first = sf.of_object(obj)
        files = sorted(os.listdir(obj.corrode.bake_directory)) if op == "bake" else None
        assert run(obj, op) == {'FINISHED'}
        if op == "fields":
            assert bpy.ops.corrode.preview(action='SHOW') == {'FINISHED'}
        elif op != "bake":
            assert bpy.ops.corrode.rust_material(action='SHOW') == {'FINISHED'}
        obj = bpy.data.objects["Torus"]
        sf.assert_same(first, sf.of_object(obj), f"a second {op} run with the same settings")
        obj.corrode.seed = 11
        if op == "bake":  # another seed for the rust under the bake, then bake again
            assert run(obj, "seawater") == {'FINISHED'}
            obj.corrode.bake_margin = 2
        assert run(obj, op) == {'FINISHED'}
        third = sf.of_object(obj)
        assert sf.counts(third) == sf.counts(first), (sf.counts(first), sf.counts(third))
        assert sf.differences(first["mesh"]["attributes"], third["mesh"]["attributes"]), \
            "another seed must give other rust"
        if op == "bake":
            assert sorted(os.listdir(obj.corrode.bake_directory)) == files
            assert sf.differences(first["images"], third["images"]), "the re-bake must reload the maps"
    case.__name__ = f"test_{op}_rerun_replaces"
    return case


def _reload_case(op):
    def case():
        obj = prepared(op)
        obj.corrode.salt_scale = 0.37  # settings off their defaults survive too
        obj.corrode.currents[1].spread = 0.2
        before = sf.of_object(obj)
        path = os.path.join(ct.outdir(), "nothing_lost", f"reload_{op}.blend")
        bpy.ops.wm.save_as_mainfile(filepath=path, check_existing=False)
        bpy.ops.wm.open_mainfile(filepath=path)
        obj = bpy.data.objects["Torus"]
        sf.assert_same(before, sf.of_object(obj), f"the results of {op} saved and reopened")
        assert obj.corrode.salt_scale == np.float32(0.37) and len(obj.corrode.currents) == 2
    case.__name__ = f"test_{op}_survives_save_and_reopen"
    return case


for _op in OPERATORS:
    for _make in (_undo_case, _rerun_case, _reload_case):
        _case = _make(_op)
        globals()[_case.__name__] = _case


def _long_name_case(op):
    # Blender cuts data-block names to 63 bytes: "Corrode Maps <object> oxides" of a long object
    # name is cut, so a rerun must find the images of the run before by more than their name.
    def case():
        name = "Steel_plate_from_the_north_yard_after_the_storm_of_2026_no_0042"
        assert len(name) == 63
        obj = prepared(op, name=name)
        assert obj.name == name
        first = sf.counts(sf.of_object(obj))
        for seed in (5, 6):
            obj.corrode.seed = seed
            if op == "bake":
                assert run(obj, "seawater") == {'FINISHED'}
            assert run(obj, op) == {'FINISHED'}
            again = sf.counts(sf.of_object(obj))
            assert again == first, f"{op} rerun on '{name}': " + "; ".join(sf.differences(first, again))
        if op == "atmospheric":
            maps = [getattr(obj.corrode, "maps_" + kind) for kind, _ in ct.submodule("blender.naming").MAP_IMAGES]
            assert all(maps) and len({m.name for m in maps}) == 3, maps
        if op == "seawater":
            assert obj.corrode.history_image is not None
    case.__name__ = f"test_{op}_rerun_replaces_for_a_63_character_name"
    return case


for _op in OPERATORS:
    _case = _long_name_case(_op)
    globals()[_case.__name__] = _case


# --- modifiers: the original mesh stays, the evaluated one is measured ---------------------------

def _evaluated_world(obj):
    depsgraph = bpy.context.evaluated_depsgraph_get()
    obj_eval = obj.evaluated_get(depsgraph)
    mesh = obj_eval.to_mesh()
    try:
        co = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
        mesh.vertices.foreach_get("co", co)
        m = np.array(obj_eval.matrix_world, dtype=np.float32)
        return co.reshape(-1, 3) @ m[:3, :3].T + m[:3, 3]
    finally:
        obj_eval.to_mesh_clear()


def _original_mesh(fp):
    """The mesh fingerprint without what a run may write (rust_* attributes, its blister key)."""
    out = dict(fp["mesh"])
    out["attributes"] = {k: v for k, v in out["attributes"].items() if not k.startswith("rust_")}
    out["shape_keys"] = [k for k in out["shape_keys"] or [] if k[0] != "Corrode Blisters"]
    return out


def _twisted(op):
    obj = prepared(op, earlier=False)
    twist = obj.modifiers.new("Twist", 'SIMPLE_DEFORM')
    twist.deform_method = 'TWIST'
    twist.angle = 0.6
    twist.deform_axis = 'X'
    bpy.context.view_layer.update()
    return obj


def _measured_case(op):
    def case():
        sim = ct.submodule("sim")
        obj = _twisted(op)
        before = sf.of_object(obj)
        evaluated = _evaluated_world(obj)
        original = ct.world_positions(obj)
        assert np.abs(evaluated - original).max() > 0.01, "the modifiers must move the surface"
        s = obj.corrode
        if op == "fields":
            run_module = ct.submodule("blender.fields_run")
            r = run_module.FieldsRun.prepare(bpy.context, obj, s.to_sim_kwargs(), use_occluders=False)
        elif op == "seawater":
            r = ct.submodule("blender.seawater_run").SeawaterRun.prepare(
                bpy.context, obj, s.to_seawater_kwargs(), use_occluders=False)
        elif op == "atmospheric":
            r = ct.submodule("blender.atmospheric_run").AtmosphericRun.prepare(
                bpy.context, obj, s.to_atmospheric_kwargs(), use_occluders=False)
        else:
            r = ct.submodule("blender.bake_run").BakeRun.prepare(
                bpy.context, obj, s.bake_directory, resolution=64, formats=("png",))
        if op == "bake":  # object space
            m = np.linalg.inv(np.array(obj.matrix_world, dtype=np.float64))
            evaluated = (evaluated @ m[:3, :3].T + m[:3, 3]).astype(np.float32)
        assert np.allclose(r.vertices, evaluated, atol=1e-5), f"{op} did not read the evaluated mesh"
        assert run(obj, op) == {'FINISHED'}
        obj = bpy.data.objects["Torus"]
        after = sf.of_object(obj)
        sf.assert_same(_original_mesh(before), _original_mesh(after), f"the original mesh under {op}")
        sf.assert_same(before["modifiers"], after["modifiers"], f"the modifiers under {op}")
        mesh = obj.data
        if op == "fields":
            fields = sim.compute_fields(r.vertices, r.triangles, **s.to_sim_kwargs())
            tendencies = sim.tendencies(fields, current=r.tendency_current)
            naming = ct.submodule("blender.naming")
            for name, values in naming.run_attributes(fields, tendencies).items():
                assert np.array_equal(ct.values(mesh, name), np.asarray(values, np.float32)), name
        elif op == "seawater":
            result = sim.simulate_seawater(r.vertices, r.triangles, **s.to_seawater_kwargs())
            for name, layer in ct.submodule("blender.naming").SEAWATER_LAYERS.items():
                assert np.array_equal(ct.values(mesh, name), np.asarray(result[layer], np.float32)), name
        elif op == "atmospheric":
            result = sim.simulate_atmospheric(r.vertices, r.triangles, r.uvs, scratch=r.scratch,
                                              grease=r.grease, **s.to_atmospheric_kwargs())
            for name, key in ct.submodule("blender.naming").ATMOSPHERIC_LAYERS.items():
                assert np.array_equal(ct.values(mesh, name), np.asarray(result[key], np.float32)), name
        else:
            assert after["slots"] != before["slots"] and obj.corrode.get("bake_report") is not None
    case.__name__ = f"test_{op}_measures_the_evaluated_mesh_and_keeps_the_original"
    return case


for _op in OPERATORS:
    _case = _measured_case(_op)
    globals()[_case.__name__] = _case


ct.main(globals())
