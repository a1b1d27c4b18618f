"""corrode.bake through the operator's execute path: the maps of a seawater and an atmospheric run
written into the chosen folder only, loaded upright into the baked Corrode Rust material, a
re-bake replacing rather than duplicating, nothing changed by a cancelled or refused bake, safe
file names from any object name, the worker-thread path, and the batch command line's --bake."""

import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import corrode_testing as ct  # noqa: E402

import bpy  # noqa: E402
import numpy as np  # noqa: E402

PBR_KINDS = ("base_color", "roughness", "metallic", "normal", "height", "opacity")


def _folder(name):
    path = os.path.join(ct.outdir(), name)
    shutil.rmtree(path, ignore_errors=True)
    return path


def _listeners():
    return ct.submodule("blender.fields_run").progress_listeners


def _seawater_torus(name="Torus", iterations=40):
    obj = ct.torus(name=name, segments=48, rings=16)
    ct.add_current(obj, direction=(1, 0, 0))
    ct.add_current(obj, direction=(0, 1, -0.5), intensity=0.7)
    obj.corrode.iterations = iterations
    obj.corrode.blister_displacement = False
    ct.make_active(obj)
    assert bpy.ops.corrode.simulate() == {'FINISHED'}
    assert bpy.ops.corrode.uv_create() == {'FINISHED'}
    return obj


def _bake(obj, folder, **kwargs):
    ct.make_active(obj)
    return bpy.ops.corrode.bake(directory=folder, **kwargs)


def _report(obj):
    report = obj.corrode.get(ct.submodule("blender.bake_run").BAKE_REPORT_KEY)
    return None if report is None else report.to_dict()


def _slot_materials(obj):
    return [(s.link, s.material.name if s.material else None) for s in obj.material_slots]


def _image_nodes(material):
    return [n for n in material.node_tree.nodes if n.bl_idname == "ShaderNodeTexImage" and n.image]


def _pixels(image):
    out = np.empty(image.size[0] * image.size[1] * image.channels, dtype=np.float32)
    image.pixels.foreach_get(out)
    return out.reshape(image.size[1], image.size[0], image.channels)


def _vertex_uvs(obj):
    """One UV per vertex (the first loop's) of the render UV map."""
    mesh = obj.data
    layer = mesh.uv_layers.active
    uv = np.empty(len(mesh.loops) * 2, dtype=np.float32)
    layer.data.foreach_get("uv", uv)
    vertex = np.empty(len(mesh.loops), dtype=np.int32)
    mesh.loops.foreach_get("vertex_index", vertex)
    out = np.full((len(mesh.vertices), 2), np.nan, dtype=np.float32)
    for loop in range(len(mesh.loops) - 1, -1, -1):
        out[vertex[loop]] = uv[2 * loop:2 * loop + 2]
    return out


def _ring_agreement(obj, rusted):
    """Vertices whose every neighbour is in the same state (rusted or clean) as they are."""
    same = np.ones(len(rusted), dtype=bool)
    for edge in obj.data.edges:
        a, b = edge.vertices
        if rusted[a] != rusted[b]:
            same[a] = same[b] = False
    return same


def test_seawater_bake_writes_the_maps_and_switches_the_material():
    obj = _seawater_torus()
    folder = _folder("bake_seawater")
    assert _bake(obj, folder, resolution=256, margin=4, formats={'EXR', 'PNG'}, preset='GLTF') == {'FINISHED'}
    report = _report(obj)
    assert report is not None and report["resolution"] == 256, report
    files = sorted(os.listdir(folder))
    assert "Torus_rust.exr" in files and "Torus_metallic_roughness.png" in files, files
    for kind in PBR_KINDS:
        assert f"Torus_{kind}.png" in files and f"Torus_{kind}.exr" in files, (kind, files)
    assert all(os.path.dirname(os.path.realpath(os.path.join(folder, f))) == os.path.realpath(folder)
               for f in files)
    slots = _slot_materials(obj)
    assert slots and all(link == 'OBJECT' and name == "Corrode Rust Torus" for link, name in slots), slots
    material = bpy.data.materials["Corrode Rust Torus"]
    loaded = {os.path.realpath(bpy.path.abspath(n.image.filepath)) for n in _image_nodes(material)}
    assert any(p.endswith("Torus_base_color.png") for p in loaded), loaded
    assert all(p.startswith(os.path.realpath(folder)) for p in loaded), loaded


def test_a_seawater_run_with_uvs_is_baked_from_its_maps_with_their_coverage():
    obj = ct.torus(name="Mapped", segments=48, rings=16)
    ct.add_current(obj, direction=(1, 0, 0))
    obj.corrode.iterations = 20
    obj.corrode.resolution = 128
    ct.make_active(obj)
    assert bpy.ops.corrode.uv_create() == {'FINISHED'}
    assert bpy.ops.corrode.simulate() == {'FINISHED'}
    # The maps' coverage goes with them: resampled to another size, the texels off the islands
    # (age 0 there, which would be rust from the start) stay out of the islands' borders.
    layers = ct.submodule("blender.bake_geometry").read_texel_maps(obj)
    assert {"coverage", "age", "front", "pit"} <= set(layers), sorted(layers)
    assert layers["coverage"].shape == (128, 128)
    assert _bake(obj, _folder("bake_mapped"), resolution=256, margin=4, formats={'EXR'}) == {'FINISHED'}
    assert _report(obj)["resolution"] == 256


def test_baked_colour_loads_upright_where_the_rust_is():
    obj = _seawater_torus(iterations=50)
    folder = _folder("bake_upright")
    assert _bake(obj, folder, resolution=512, margin=4, formats={'PNG'}) == {'FINISHED'}
    age = ct.values(obj.data, "rust_age")
    rusted = age >= 0
    assert 0.05 < rusted.mean() < 0.95, rusted.mean()
    interior = _ring_agreement(obj, rusted)
    uv = _vertex_uvs(obj)
    material = bpy.data.materials["Corrode Rust Torus"]
    image = next(n.image for n in _image_nodes(material) if n.image.filepath.endswith("_metallic.png"))
    pixels = _pixels(image)
    h, w = pixels.shape[:2]
    # Blender's row 0 is the image's bottom, at v near 0: a flipped map puts rust elsewhere. Rust
    # hides the metal (metallic near 0), bare steel is metal (1).
    inside = interior & np.isfinite(uv).all(axis=1)
    assert (rusted & inside).sum() > 10 and (~rusted & inside).sum() > 10

    def mismatch(v):
        xy = np.clip((np.stack([uv[:, 0], v], axis=1) * [w, h]).astype(int), 0, [w - 1, h - 1])
        metal = pixels[xy[:, 1], xy[:, 0], 0] > 0.5
        return float((metal[inside] == rusted[inside]).mean())

    # Where a vertex and its ring agree, the baked texel is rust or steel as the vertex is; read
    # upside down, many are not.
    upright, flipped = mismatch(uv[:, 1]), mismatch(1.0 - uv[:, 1])
    assert upright < 0.02, upright
    assert flipped > 5 * upright + 0.05, (upright, flipped)


def test_baking_a_second_object_keeps_the_first_material_whole():
    first = _seawater_torus(name="First", iterations=20)
    assert _bake(first, _folder("bake_first_object"), resolution=64, formats={'PNG'}) == {'FINISHED'}
    tree = bpy.data.materials["Corrode Rust First"].node_tree
    links = sorted((l.from_node.name, l.from_socket.name, l.to_node.name, l.to_socket.name) for l in tree.links)
    second = _seawater_torus(name="Second", iterations=20)
    second.location = (3, 0, 0)
    assert _bake(second, _folder("bake_second_object"), resolution=64, formats={'PNG'}) == {'FINISHED'}
    ct.make_active(second)
    assert bpy.ops.corrode.rust_material(action='SHOW') == {'FINISHED'}
    after = sorted((l.from_node.name, l.from_socket.name, l.to_node.name, l.to_socket.name) for l in tree.links)
    assert after == links and len(links) > 10, (len(links), len(after))


def test_rebake_replaces_images_and_material():
    obj = _seawater_torus(iterations=20)
    folder = _folder("bake_twice")
    assert _bake(obj, folder, resolution=128, formats={'PNG'}) == {'FINISHED'}
    images = sorted(i.name for i in bpy.data.images)
    materials = sorted(m.name for m in bpy.data.materials)
    assert _bake(obj, folder, resolution=128, formats={'PNG'}) == {'FINISHED'}
    assert sorted(i.name for i in bpy.data.images) == images
    assert sorted(m.name for m in bpy.data.materials) == materials


def test_cancelled_bake_changes_nothing():
    obj = _seawater_torus(iterations=20)
    first = _folder("bake_first")
    assert _bake(obj, first, resolution=128, formats={'PNG'}) == {'FINISHED'}
    report, slots = _report(obj), _slot_materials(obj)
    images = sorted(i.name for i in bpy.data.images)
    calls = []

    def cancel(fraction, stage):
        calls.append(stage)
        return len(calls) < 2

    second = _folder("bake_cancelled")
    _listeners().append(cancel)
    try:
        result = _bake(obj, second, resolution=256, formats={'PNG', 'EXR'})
    finally:
        _listeners().remove(cancel)
    assert calls and result == {'CANCELLED'}, (calls, result)
    assert _report(obj) == report and _slot_materials(obj) == slots
    assert sorted(i.name for i in bpy.data.images) == images
    assert not os.path.isdir(second) or os.listdir(second) == [], os.listdir(second)


def test_refused_bakes_change_nothing():
    plain = ct.cube("Plain")
    exc = ct.raises(RuntimeError, _bake, plain, _folder("bake_plain"))
    assert "UV map" in str(exc), exc
    ct.make_active(plain)
    assert bpy.ops.corrode.uv_create() == {'FINISHED'}
    exc = ct.raises(RuntimeError, _bake, plain, _folder("bake_plain"))
    assert "no rust" in str(exc), exc
    obj = _seawater_torus(iterations=10)
    assert not bpy.data.filepath
    exc = ct.raises(RuntimeError, _bake, obj, "//maps/")
    assert "never been saved" in str(exc), exc
    assert _report(obj) is None and _slot_materials(obj) == [] and _report(plain) is None


def test_unsafe_object_name_gives_safe_files_inside_the_folder():
    obj = _seawater_torus(name="Pipe/../A:b*c", iterations=10)
    folder = _folder("bake_unsafe")
    assert _bake(obj, folder, resolution=64, formats={'PNG'}) == {'FINISHED'}
    files = os.listdir(folder)
    assert files and all(f.startswith("Pipe_A_b_c_") for f in files), files
    assert all(set(f) <= set("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789._-") for f in files)
    assert not os.path.exists(os.path.join(ct.outdir(), "A:b*c_rust.exr"))


def test_worker_thread_bake_commits_in_main_thread():
    obj = _seawater_torus(iterations=10)
    bake_run = ct.submodule("blender.bake_run")
    folder = _folder("bake_thread")
    run = bake_run.BakeRun.prepare(bpy.context, obj, folder, resolution=64, formats=("png",))
    run.start_thread().join(300)
    assert run.done and run.error is None and not run.cancelled, run.error
    assert _slot_materials(obj) == [], "nothing changes on the object before commit"
    written = run.commit(bpy.data.objects)
    assert "base_color" in written and _slot_materials(obj)[0][1] == "Corrode Rust Torus"


def test_export_material_is_a_plain_principled_on_the_maps():
    obj = _seawater_torus(iterations=20)
    folder = _folder("bake_export")
    assert _bake(obj, folder, resolution=128, formats={'PNG'}, preset='GLTF', material='EXPORT') == {'FINISHED'}
    names = [s.material.name for s in obj.material_slots]
    assert names == ["Corrode Rust Torus Export"], names
    tree = bpy.data.materials["Corrode Rust Torus Export"].node_tree
    assert not any(n.bl_idname == "ShaderNodeGroup" for n in tree.nodes)
    principled = next(n for n in tree.nodes if n.bl_idname == "ShaderNodeBsdfPrincipled")
    fed = {s.name: s.links[0].from_node.bl_idname for s in principled.inputs if s.is_linked}
    assert fed.get("Base Color") == "ShaderNodeTexImage", fed
    assert fed.get("Normal") == "ShaderNodeNormalMap" and fed.get("Alpha") == "ShaderNodeTexImage", fed
    packed = [n.image for n in _image_nodes(bpy.data.materials["Corrode Rust Torus Export"])
              if n.image.filepath.endswith("_metallic_roughness.png")]
    assert packed, "roughness and metallic come from the glTF-packed map"
    ct.make_active(obj)
    assert bpy.ops.corrode.rust_material(action='HIDE') == {'FINISHED'}
    assert [s.material for s in obj.material_slots if s.material] == []


def test_batch_bake():
    obj = ct.torus(name="Chain", segments=32, rings=12)
    ct.add_current(obj, direction=(1, 0, 0))
    ct.make_active(obj)
    assert bpy.ops.corrode.uv_create() == {'FINISHED'}
    source = os.path.join(ct.outdir(), "batch_bake_in.blend")
    out = os.path.join(ct.outdir(), "batch_bake_out.blend")
    folder = _folder("batch_bake")
    bpy.ops.wm.save_as_mainfile(filepath=source, check_existing=False)
    script = os.path.join(os.path.dirname(ct.package().__file__), "batch.py")
    command = [bpy.app.binary_path, "-b", source, "--addons", ct.module_name(), "-P", script, "--",
               "--objects", "Chain", "--simulate", "seawater", "--iterations", "20", "--no-occluders",
               "--bake", folder, "--bake-resolution", "128", "--bake-formats", "png",
               "--bake-preset", "unity", "--save", out]
    proc = subprocess.run(command, capture_output=True, text=True, timeout=300)
    with open(os.path.join(ct.outdir(), "batch_bake.log"), "w") as f:
        f.write(" ".join(command) + "\n" + proc.stdout + "\n--- stderr ---\n" + proc.stderr)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    assert "'Chain': baked" in proc.stdout, proc.stdout[-1500:]
    files = sorted(os.listdir(folder))
    assert "Chain_mask.png" in files and "Chain_base_color.png" in files, files
    assert not any(f.endswith(".exr") for f in files), files
    bpy.ops.wm.open_mainfile(filepath=out)
    chain = bpy.data.objects["Chain"]
    assert chain.corrode.get("bake_report") is not None
    assert [s.material.name for s in chain.material_slots] == ["Corrode Rust Chain"]


def test_batch_bake_flags_need_bake():
    batch = ct.submodule("batch")
    exc = ct.raises(batch.BatchError, batch.parse, ["--objects", "A", "--show-rust", "--bake-resolution", "64"])
    assert "need --bake" in str(exc), exc
    exc = ct.raises(batch.BatchError, batch.parse, ["--objects", "A", "--bake", "/tmp/x", "--bake-formats", "tga"])
    assert "exr,png" in str(exc), exc


if __name__ == "__main__":
    ct.main(globals())
