"""corrode.simulate with the Atmospheric model (seed 001's texel walk) through the operator's
execute path: attributes and packed texel maps whose lost mass matches the report, a bolt on a
nobler plate corroding faster, painted masks, Create UV Map and the refusal without UVs, nothing
written on failure or cancel, one undo step, reruns replacing, and the batch command line."""

import inspect
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import corrode_testing as ct  # noqa: E402

import bpy  # noqa: E402
import numpy as np  # noqa: E402

IRON_DENSITY = 7.87e6  # g/m^3, as in corrode.sim.atmospheric
LAYERS = ("rust_loss", "rust_hole", "rust_magnetite", "rust_hematite", "rust_goethite",
          "rust_lepidocrocite", "rust_maghemite", "rust_age", "rust_thickness", "rust_front", "rust_roughness")
SHARES = ("rust_hole", "rust_magnetite", "rust_hematite", "rust_goethite", "rust_lepidocrocite",
          "rust_maghemite", "rust_roughness")
RESOLUTION = 64


def _run_module():
    return ct.submodule("blender.atmospheric_run")


def _listeners():
    return ct.submodule("blender.fields_run").progress_listeners


def grid(name="Plate", size=1.0, cuts=16, location=(0, 0, 0), uv=True):
    """A size x size plane of cuts x cuts quads in world XY; its UV map spans [0, 1]^2 exactly,
    so every texel covers (size / resolution)^2 m^2."""
    step = size / cuts
    verts = [(-size / 2 + i * step, -size / 2 + j * step, 0.0)
             for j in range(cuts + 1) for i in range(cuts + 1)]
    faces = [(j * (cuts + 1) + i, j * (cuts + 1) + i + 1, (j + 1) * (cuts + 1) + i + 1,
              (j + 1) * (cuts + 1) + i) for j in range(cuts) for i in range(cuts)]
    obj = ct.mesh_object(name, verts, faces, location)
    if uv:
        layer = obj.data.uv_layers.new(name="UVMap")
        co = np.array([obj.data.vertices[l.vertex_index].co[:2] for l in obj.data.loops])
        layer.data.foreach_set("uv", (co / size + 0.5).astype(np.float32).reshape(-1))
    return obj


def _atmospheric(obj, years=4.0, resolution=RESOLUTION, **settings):
    s = obj.corrode
    s.model = 'ATMOSPHERIC'
    s.atmospheric_years = years
    s.resolution = resolution
    s.use_occluders = False
    for key, value in settings.items():
        setattr(s, key, value)
    return obj


def _simulate(obj, **kwargs):
    ct.make_active(obj)
    return bpy.ops.corrode.simulate(**kwargs)


def _rust_names(mesh):
    return sorted(a.name for a in mesh.attributes if a.name.startswith("rust_"))


def _map_images():
    return sorted(i.name for i in bpy.data.images if i.name.startswith("Corrode Maps "))


def _report(obj):
    report = obj.corrode.get(_run_module().REPORT_KEY)
    return None if report is None else report.to_dict()


def _pixels(image):
    out = np.empty(image.size[0] * image.size[1] * 4, dtype=np.float32)
    image.pixels.foreach_get(out)
    return out.reshape(image.size[1], image.size[0], 4)


def test_plate_run_writes_attributes_whose_loss_matches_the_report():
    obj = _atmospheric(grid(), years=5.0)
    assert _simulate(obj) == {'FINISHED'}
    mesh = obj.data
    run_module = _run_module()
    assert _rust_names(mesh) == sorted(run_module.ATMOSPHERIC_ATTRIBUTES), _rust_names(mesh)
    for name in LAYERS + ("rust_metallic",):
        v = ct.values(mesh, name)  # POINT / FLOAT, checked by ct.values
        assert np.isfinite(v).all(), name
    for name in SHARES:
        v = ct.values(mesh, name)
        assert v.min() >= 0.0 and v.max() <= 1.0 + 1e-5, (name, v.min(), v.max())
    loss = ct.values(mesh, "rust_loss")
    assert loss.min() >= 0.0 and loss.max() > 0.0 and loss.max() <= obj.corrode.thickness * (1 + 1e-5)
    age = ct.values(mesh, "rust_age")
    assert ((age == -1) | ((age >= 0) & (age <= 5.0 + 1e-4))).all(), (age.min(), age.max())
    assert mesh.attributes["rust_color"].data_type == 'FLOAT_COLOR'

    report = _report(obj)
    assert report is not None and abs(report["area_m2"] - 1.0) < 1e-3, report
    assert report["target_mass_g"] > 0 and not report["exhausted"], report
    assert math.isclose(report["lost_mass_g"], report["target_mass_g"], rel_tol=1e-3), report
    expected = ct.submodule("sim").expected_loss("C3", 5.0)["mass_g_per_m2"]
    assert math.isclose(report["target_mass_g"], expected * report["area_m2"], rel_tol=1e-3), \
        (report["target_mass_g"], expected)

    # The packed maps keep the texel walk: loss x texel area x density is the lost mass.
    names = _map_images()
    assert names == sorted(run_module.map_image_name("Plate", k) for k, _ in run_module.MAP_IMAGES), names
    loss_image = bpy.data.images[run_module.map_image_name("Plate", "loss")]
    assert loss_image.packed_file is not None and loss_image.is_float
    assert tuple(loss_image.size) == (RESOLUTION, RESOLUTION)
    assert loss_image["corrode_channels"] == "loss,hole,coverage,age"
    assert obj.corrode.maps_loss == loss_image and obj.corrode.maps_oxides is not None
    texels = _pixels(loss_image)
    texel_area = 1.0 / RESOLUTION ** 2
    map_mass = float(texels[..., 0].astype(np.float64).sum()) * texel_area * IRON_DENSITY
    assert math.isclose(map_mass, report["lost_mass_g"], rel_tol=0.02), (map_mass, report["lost_mass_g"])
    assert np.allclose(texels[..., 2], 1.0), "the UV square is all surface"

    # Per vertex, the loss is the texel mean around each vertex: the mass it implies is close.
    n = len(mesh.vertices)
    area = np.zeros(n)
    triangles = np.array([t.vertices[:] for t in mesh.loop_triangles])
    co = ct.world_positions(obj)
    tri_area = 0.5 * np.linalg.norm(np.cross(co[triangles[:, 1]] - co[triangles[:, 0]],
                                             co[triangles[:, 2]] - co[triangles[:, 0]]), axis=1)
    for corner in range(3):
        np.add.at(area, triangles[:, corner], tri_area / 3.0)
    vertex_mass = float((loss * area).sum()) * IRON_DENSITY
    assert math.isclose(vertex_mass, report["lost_mass_g"], rel_tol=0.5), (vertex_mass, report["lost_mass_g"])


def test_maps_survive_save_and_reload():
    obj = _atmospheric(grid(cuts=4))
    _simulate(obj)
    image = bpy.data.images[_run_module().map_image_name("Plate", "oxides")]
    before = _pixels(image).copy()
    path = os.path.join(ct.outdir(), "atmospheric_maps.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path, check_existing=False)
    bpy.ops.wm.open_mainfile(filepath=path)
    image = bpy.data.images[_run_module().map_image_name("Plate", "oxides")]
    assert image.packed_file is not None
    assert np.array_equal(before, _pixels(image)), "float texels must come back exactly"
    assert _report(bpy.data.objects["Plate"])["lost_mass_g"] > 0


def test_bolt_on_a_nobler_plate_corrodes_faster():
    plate = grid("Plate", size=1.0, cuts=8)
    plate.corrode.nobility = 'COPPER'
    bolt = ct.cube("Bolt", size=0.1, location=(0.0, 0.0, 0.05))  # sits on the plate
    ct.make_active(bolt)
    assert bpy.ops.corrode.uv_create() == {'FINISHED'}
    assert len(bolt.data.uv_layers) == 1
    assert bpy.ops.corrode.partners_find() == {'FINISHED'}
    assert [p.object.name for p in bolt.corrode.partners] == ["Plate"]
    assert bpy.ops.corrode.partners_find() == {'FINISHED'}
    assert len(bolt.corrode.partners) == 1, "found partners are not added twice"
    _atmospheric(bolt, years=2.0)
    assert bolt.corrode.nobility_name() == "carbon steel"
    assert _simulate(bolt) == {'FINISHED'}
    coupled = _report(bolt)
    assert coupled["galvanic_factor"] > 1.0 and not coupled["is_protected"], coupled
    assert coupled["galvanic_factor"] <= bolt.corrode.max_galvanic_factor + 1e-6
    assert coupled["contact_faces"] > 0, coupled
    bolt.corrode.partners.clear()
    _simulate(bolt)
    alone = _report(bolt)
    assert alone["galvanic_factor"] == 1.0, alone
    assert coupled["lost_mass_g"] > alone["lost_mass_g"] * 1.5, (coupled["lost_mass_g"], alone["lost_mass_g"])


def test_no_uv_map_is_refused_and_the_object_untouched():
    obj = _atmospheric(ct.cube("Box", size=0.5))
    exc = ct.raises(RuntimeError, _simulate, obj)
    assert "UV map" in str(exc) and "Create UV Map" in str(exc), exc
    assert _rust_names(obj.data) == [] and _map_images() == [] and _report(obj) is None
    assert len(obj.data.uv_layers) == 0


def test_create_uv_map_is_one_undo_step():
    obj = ct.cube("Box", size=0.5)
    bpy.ops.ed.undo_push(message="before uv")
    ct.make_active(obj)
    assert bpy.ops.corrode.uv_create('EXEC_DEFAULT', True) == {'FINISHED'}
    obj = bpy.data.objects["Box"]
    assert len(obj.data.uv_layers) == 1 and obj.mode == 'OBJECT'
    uv = np.empty(len(obj.data.loops) * 2, dtype=np.float32)
    obj.data.uv_layers[0].data.foreach_get("uv", uv)
    assert uv.min() >= -1e-6 and uv.max() <= 1 + 1e-6 and uv.std() > 0.1, "a real unwrap"
    bpy.ops.ed.undo()
    assert len(bpy.data.objects["Box"].data.uv_layers) == 0


def test_failure_writes_nothing_and_keeps_earlier_run():
    obj = _atmospheric(grid(cuts=6))
    _simulate(obj)
    before = {n: ct.values(obj.data, n).copy() for n in LAYERS}
    report = _report(obj)
    image = bpy.data.images[_run_module().map_image_name("Plate", "loss")]
    pixels = _pixels(image).copy()
    obj.corrode.corrosivity = 'CUSTOM'
    obj.corrode.custom_k = 0.0  # the law needs k > 0: the model refuses it
    obj.corrode.seed = 9
    exc = ct.raises(RuntimeError, _simulate, obj)
    assert "corrosivity" in str(exc), exc
    for name, v in before.items():
        assert np.array_equal(v, ct.values(obj.data, name)), f"{name} changed by a failed run"
    assert _report(obj) == report
    assert np.array_equal(pixels, _pixels(bpy.data.images[_run_module().map_image_name("Plate", "loss")]))


def test_cancel_writes_nothing():
    obj = _atmospheric(grid(cuts=6))
    calls = []

    def cancel(fraction, stage):
        calls.append(stage)
        return len(calls) < 2

    _listeners().append(cancel)
    try:
        result = _simulate(obj)
    finally:
        _listeners().remove(cancel)
    assert calls and result == {'CANCELLED'}, (calls, result)
    assert _rust_names(obj.data) == [] and _map_images() == [] and _report(obj) is None


def test_worker_thread_run_commits_in_main_thread():
    run_module = _run_module()
    obj = _atmospheric(grid(cuts=6))
    run = run_module.AtmosphericRun.prepare(bpy.context, obj, obj.corrode.to_atmospheric_kwargs())
    run.start_thread().join(300)
    assert run.done and not run.cancelled and run.error is None, run.error
    assert _rust_names(obj.data) == []
    written = run.commit(bpy.data.objects)
    assert sorted(written) == _rust_names(obj.data)


def test_one_undo_step():
    obj = _atmospheric(grid(cuts=6))
    bpy.ops.ed.undo_push(message="before corrode")
    ct.make_active(obj)
    assert bpy.ops.corrode.simulate('EXEC_DEFAULT', True) == {'FINISHED'}
    assert len(_rust_names(bpy.data.objects["Plate"].data)) == 13
    bpy.ops.ed.undo()
    obj = bpy.data.objects["Plate"]
    assert _rust_names(obj.data) == [] and _report(obj) is None
    assert _map_images() == [], "one undo removes the maps too"
    assert obj.corrode.model == 'ATMOSPHERIC'
    bpy.ops.ed.redo()
    assert len(_rust_names(bpy.data.objects["Plate"].data)) == 13


def test_painted_masks_and_uvs_reach_the_model():
    obj = _atmospheric(grid(cuts=4), scratch_strength=30.0, grease_factor=0.2)
    ct.make_active(obj)
    assert bpy.ops.corrode.paint_mask(mask='SCRATCH') == {'FINISHED'}
    assert obj.mode == 'WEIGHT_PAINT' and obj.vertex_groups.active.name == "corrode_scratch"
    bpy.ops.object.mode_set(mode='OBJECT')
    assert bpy.ops.corrode.paint_mask(mask='GREASE') == {'FINISHED'}
    assert obj.vertex_groups.active.name == "corrode_grease"
    bpy.ops.object.mode_set(mode='OBJECT')
    assert bpy.ops.corrode.paint_mask(mask='SCRATCH') == {'FINISHED'}
    assert sorted(obj.vertex_groups.keys()) == ["corrode_grease", "corrode_scratch"], "no duplicates"
    bpy.ops.object.mode_set(mode='OBJECT')
    n = len(obj.data.vertices)
    left = [v.index for v in obj.data.vertices if v.co.x < 0]
    obj.vertex_groups["corrode_scratch"].add(left, 0.5, 'REPLACE')
    obj.vertex_groups["corrode_grease"].add([0], 1.0, 'REPLACE')

    sim = ct.submodule("sim")
    real, seen = sim.simulate_atmospheric, []

    def spy(*args, **kwargs):
        seen.append((args, kwargs))
        return real(*args, **kwargs)

    sim.simulate_atmospheric = spy
    try:
        assert _simulate(obj) == {'FINISHED'}
    finally:
        sim.simulate_atmospheric = real
    (vertices, triangles, uvs), kwargs = seen[0]
    assert vertices.shape == (n, 3) and triangles.shape == (32, 3)
    assert uvs.dtype == np.float32 and uvs.shape == (32, 3, 2)
    assert uvs.min() >= 0.0 and uvs.max() <= 1.0
    # The UV of each corner is the one of its vertex here (one island, no seams).
    assert np.allclose(uvs, vertices[triangles][..., :2] + 0.5, atol=1e-6)
    expected_scratch = np.ones(n)
    expected_scratch[left] = 1.0 + 0.5 * 29.0
    assert np.allclose(kwargs["scratch"], expected_scratch), kwargs["scratch"]
    expected_grease = np.ones(n)
    expected_grease[0] = 0.2
    assert np.allclose(kwargs["grease"], expected_grease)
    assert kwargs["years"] == 4.0 and kwargs["resolution"] == RESOLUTION
    assert kwargs["nobility"] == "carbon steel" and kwargs["partners"] == []


def test_rerun_replaces_and_drops_seawater_layers():
    obj = _atmospheric(grid(cuts=6))
    obj.data.attributes.new("rust_pit", 'FLOAT', 'POINT')
    obj.data.attributes.new("rust_blister", 'FLOAT', 'POINT')
    for seed in (1, 2):
        obj.corrode.seed = seed
        assert _simulate(obj) == {'FINISHED'}
    names = [a.name for a in obj.data.attributes]
    assert len(names) == len(set(names))
    assert "rust_pit" not in names and "rust_blister" not in names
    assert len(_map_images()) == 3, _map_images()
    assert obj.corrode.get(_run_module().REPORT_KEY)["lost_mass_g"] > 0
    assert bpy.ops.corrode.rust_material(action='SHOW') == {'FINISHED'}


def test_seawater_run_replaces_an_atmospheric_one():
    obj = _atmospheric(grid(cuts=8))
    _simulate(obj)
    obj.corrode.model = 'SEAWATER'
    obj.corrode.iterations = 10
    assert _simulate(obj) == {'FINISHED'}
    names = _rust_names(obj.data)
    for stale in ("rust_hole", "rust_goethite", "rust_lepidocrocite", "rust_maghemite"):
        assert stale not in names, names
    assert "rust_pit" in names and _report(obj) is None
    # The seawater run's own maps (the grid has UVs) in the images the atmospheric run held.
    assert _map_images() == [f"Corrode Maps {obj.name} {kind}" for kind in ("color", "loss", "oxides", "surface")]
    assert obj.corrode.maps_loss.name == f"Corrode Maps {obj.name} loss" and obj.corrode.maps_color is not None


def test_pitting_digs_deeper():
    uniform = _atmospheric(grid("Uniform", cuts=6), years=3.0)
    _simulate(uniform)
    pitting = _atmospheric(grid("Pitting", cuts=6, location=(3, 0, 0)), years=3.0,
                           atmospheric_mode='PITTING', pit_share=0.2)
    _simulate(pitting)
    a, b = _report(uniform), _report(pitting)
    assert math.isclose(a["lost_mass_g"], b["lost_mass_g"], rel_tol=1e-3), (a, b)
    assert b["max_loss_m"] > a["max_loss_m"], (a["max_loss_m"], b["max_loss_m"])


def test_settings_defaults_match_the_model():
    sim = ct.submodule("sim")
    defaults = {k: p.default for k, p in inspect.signature(sim.simulate_atmospheric).parameters.items()}
    obj = grid(cuts=2)
    kwargs = obj.corrode.to_atmospheric_kwargs()
    for name in ("corrosivity", "thickness", "start_points", "mode", "pitting_factor", "pit_share",
                 "resolution", "nobility", "k_ext", "contact_tolerance", "max_galvanic_factor",
                 "aeration", "aeration_distance", "add_start_points"):
        assert kwargs[name] == defaults[name] or (
            isinstance(defaults[name], float) and math.isclose(kwargs[name], defaults[name], rel_tol=1e-6)), \
            (name, kwargs[name], defaults[name])
    series = [m[1].lower() for m in ct.submodule("ui.properties").METALS]
    assert series == [name.lower() for name in sim.galvanic_series()]
    settings = obj.corrode
    settings.corrosivity = 'CUSTOM'
    settings.custom_k, settings.custom_n = 150.0, 0.6
    assert np.allclose(settings.to_atmospheric_kwargs()["corrosivity"], (150.0, 0.6))
    settings.corrosivity = 'VERY_HIGH'
    assert settings.corrosivity_value() == "very high"
    settings.corrosivity = 'CLIMATE'
    climate = settings.corrosivity_value()
    assert set(climate) == {"temperature", "humidity", "so2", "chloride"}
    assert sim.expected_loss(climate, 1.0)["mass_g_per_m2"] > 0


def test_panel_shows_the_expected_loss():
    panels = ct.submodule("ui.panels")
    sim = ct.submodule("sim")
    obj = _atmospheric(grid(cuts=2), years=7.0, corrosivity='C4')
    shown = panels.expected_loss(obj.corrode)
    assert shown == sim.expected_loss("C4", 7.0), shown
    obj.corrode.corrosivity = 'CUSTOM'
    obj.corrode.custom_k = 0.0
    assert panels.expected_loss(obj.corrode) is None, "an invalid law shows nothing, not an error"


def test_batch_simulate_atmospheric():
    plate = grid("Plate", cuts=6)
    plate.corrode.nobility = 'ZINC'  # a zinc plate under a steel bolt: the plate is attacked
    ct.cube("Bolt", size=0.1, location=(0.0, 0.0, 0.05))
    ct.make_active(bpy.data.objects["Bolt"])
    bpy.ops.corrode.uv_create()
    ct.make_active(plate)
    source = os.path.join(ct.outdir(), "batch_atm_in.blend")
    out = os.path.join(ct.outdir(), "batch_atm_out.blend")
    bpy.ops.wm.save_as_mainfile(filepath=source, check_existing=False)
    if os.path.exists(out):
        os.remove(out)
    script = os.path.join(os.path.dirname(ct.package().__file__), "batch.py")
    command = [bpy.app.binary_path, "-b", source, "--addons", ct.module_name(), "-P", script, "--",
               "--objects", "Plate", "--simulate", "atmospheric", "--years", "3", "--corrosivity", "C4",
               "--thickness", "0.001", "--start-points", "3", "--mode", "pitting", "--resolution", "32",
               "--partners", "Bolt", "--no-occluders", "--show-rust", "--save", out]
    proc = subprocess.run(command, capture_output=True, text=True, timeout=300)
    with open(os.path.join(ct.outdir(), "batch_atm.log"), "w") as f:
        f.write(" ".join(command) + "\n" + proc.stdout + "\n--- stderr ---\n" + proc.stderr)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    assert "atmospheric, 3 years" in proc.stdout and "galvanic factor" in proc.stdout, proc.stdout[-1500:]
    bpy.ops.wm.open_mainfile(filepath=out)
    plate = bpy.data.objects["Plate"]
    settings = plate.corrode
    assert settings.model == 'ATMOSPHERIC' and settings.corrosivity == 'C4'
    assert settings.atmospheric_years == 3.0 and math.isclose(settings.thickness, 0.001, rel_tol=1e-6)
    assert settings.start_points == 3 and settings.atmospheric_mode == 'PITTING'
    assert settings.resolution == 32 and [p.object.name for p in settings.partners] == ["Bolt"]
    assert len(_rust_names(plate.data)) == 13
    assert all(bpy.data.images[_run_module().map_image_name("Plate", k)].packed_file is not None
               for k, _ in _run_module().MAP_IMAGES)
    report = _report(plate)
    assert report["lost_mass_g"] > 0 and report["galvanic_factor"] >= 1.0, report


def test_batch_rejects_mixed_model_options():
    batch = ct.submodule("batch")
    exc = ct.raises(batch.BatchError, batch.parse, ["--objects", "A", "--simulate", "seawater",
                                                    "--years", "3"])
    assert "--simulate atmospheric" in str(exc), exc
    exc = ct.raises(batch.BatchError, batch.parse, ["--objects", "A", "--simulate", "atmospheric",
                                                    "--corrosivity", "C9"])
    assert "C1" in str(exc)
    args = batch.parse(["--objects", "A", "--simulate", "atmospheric", "--corrosivity", "120,0.5"])
    assert args.corrosivity_setting == ('CUSTOM', (120.0, 0.5))
    args = batch.parse(["--objects", "A", "--simulate", "atmospheric", "--corrosivity", "very-high"])
    assert args.corrosivity_setting == ('VERY_HIGH', None)


ct.main(globals())
