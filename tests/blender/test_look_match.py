"""The Corrode Rust Look in Blender's nodes against the same definition in the native core
(corrode.sim.evaluate_look, core/appearance/look_graph.h): Cycles bakes (EMIT, 1 sample, margin
0) of a small plate shown with the Corrode Rust material from attributes, first of the look's
inputs (the position in metres, the attributes as Blender interpolates them, the onset), then of
its outputs; the native interpreter is fed the baked inputs and must give the baked outputs.

Thresholds in the look (the front, satellites, holes, plate gaps) can fall either side for a
texel whose inputs differ from Blender's by float rounding, so the checks allow a few such texels
and require the rest to agree to float precision."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import corrode_testing as ct  # noqa: E402

import bpy  # noqa: E402
import numpy as np  # noqa: E402

RESOLUTION = 96
SENTINEL = -7.0
SIZE = 0.08  # metres: a plate a hand wide, the look's features many texels across


def _plate():
    """A SIZE x SIZE plate in world XY at z = 0.1, UV = (x, y) / SIZE, with rust painted as a run
    would: a front across it, a layer growing inwards, pits, cracks, a hole, varied colour."""
    cells = 24
    step = SIZE / cells
    verts = [(i * step, j * step, 0.1) for j in range(cells + 1) for i in range(cells + 1)]
    faces = [(j * (cells + 1) + i, j * (cells + 1) + i + 1, (j + 1) * (cells + 1) + i + 1, (j + 1) * (cells + 1) + i)
             for j in range(cells) for i in range(cells)]
    obj = ct.mesh_object("LookPlate", verts, faces)
    layer = obj.data.uv_layers.new(name="UVMap")
    co = np.array([obj.data.vertices[l.vertex_index].co[:2] for l in obj.data.loops])
    layer.data.foreach_set("uv", (co / SIZE).astype(np.float32).reshape(-1))
    x, y = np.array(verts)[:, 0] / SIZE, np.array(verts)[:, 1] / SIZE
    front = (0.7 - x) * SIZE
    rusted = front > 0
    values = {
        "rust_front": np.clip(front, -0.02, 0.02),
        "rust_thickness": np.where(rusted, 1e-5 + 6e-4 * (0.7 - x), 0.0),
        "rust_loss": np.where(rusted, 1.5e-4 * (0.7 - x), 0.0),
        "rust_pit": np.where(rusted & (y > 0.5), 0.8 * y, 0.0),
        "rust_crack": np.where(rusted & (y < 0.3), 0.9, 0.0),
        "rust_hole": np.where(rusted & (x < 0.15) & (y > 0.4) & (y < 0.7), 1.0, 0.0),
        "rust_blister": np.where(rusted & (y < 0.2), 2e-4, 0.0),
        "rust_deposit": np.where(rusted & (x < 0.3) & (y < 0.4), 0.6, 0.0),
        "rust_age": np.where(rusted, 8.0 * (0.7 - x), -1.0),
    }
    mesh_io = ct.submodule("blender.mesh_io")
    mesh_io.write_point_attributes(obj.data, {k: v.astype(np.float32) for k, v in values.items()})
    rust = ct.submodule("materials.rust")
    color = np.stack([0.05 + 0.2 * y, 0.03 + 0.06 * x, 0.02 + 0.0 * x], axis=1).astype(np.float32)
    rust.write_color(obj.data, color, values["rust_age"])
    rust.set_run_properties(obj, end=6.0, age_counts_back=True)
    return obj


def _emit(material, target, socket, name):
    """An EMIT bake of `socket` (a colour, vector or float output) into a float image."""
    tree = material.node_tree
    emission = tree.nodes.get("Probe Emission") or tree.nodes.new("ShaderNodeEmission")
    emission.name = "Probe Emission"
    output = tree.nodes.get("Probe Output") or tree.nodes.new("ShaderNodeOutputMaterial")
    output.name = "Probe Output"
    output.target = 'CYCLES'  # before the material's own Cycles output
    output.is_active_output = True
    tree.links.new(emission.outputs[0], output.inputs["Surface"])
    tree.links.new(socket, emission.inputs["Color"])
    image = bpy.data.images.new(name, RESOLUTION, RESOLUTION, float_buffer=True, alpha=False)
    image.colorspace_settings.name = "Non-Color"
    image.generated_color = (SENTINEL, SENTINEL, SENTINEL, 1.0)
    target.image = image
    tree.nodes.active = target
    assert bpy.ops.object.bake(type='EMIT', margin=0, use_clear=False) == {'FINISHED'}
    pixels = np.empty(RESOLUTION * RESOLUTION * 4, dtype=np.float32)
    image.pixels.foreach_get(pixels)
    return pixels.reshape(-1, 4)[:, :3]


def _combine(tree, *sockets):
    """A Combine XYZ of up to three float outputs (to bake three at once)."""
    node = tree.nodes.new("ShaderNodeCombineXYZ")
    for socket, axis in zip(sockets, "XYZ"):
        tree.links.new(socket, node.inputs[axis])
    return node.outputs["Vector"]


def test_blender_draws_the_look_the_core_computes():
    scene = bpy.context.scene
    scene.render.engine = 'CYCLES'
    scene.cycles.device = 'CPU'
    scene.cycles.samples = 1
    if hasattr(scene.cycles, "use_denoising"):
        scene.cycles.use_denoising = False
    obj = _plate()
    ct.make_active(obj)
    rust = ct.submodule("materials.rust")
    material = rust.show(obj)
    tree = material.node_tree
    look = tree.nodes[rust.LOOK_NODE]
    target = tree.nodes.new("ShaderNodeTexImage")

    def source(name):
        return look.inputs[name].links[0].from_socket

    inputs = {
        "position": _emit(material, target, source("Position"), "Position"),
        "color": _emit(material, target, source("Rust Color"), "Color"),
        "a": _emit(material, target, _combine(tree, source("Front"), source("Thickness"), source("Loss")), "A"),
        "b": _emit(material, target, _combine(tree, source("Through"), source("Pit"), source("Crack")), "B"),
        "c": _emit(material, target, _combine(tree, source("Blister"), source("Deposit"), source("Onset")), "C"),
    }
    outputs = {
        "base_color": _emit(material, target, look.outputs["Base Color"], "BaseColor"),
        "d": _emit(material, target, _combine(tree, look.outputs["Roughness"], look.outputs["Metallic"],
                                              look.outputs["Alpha"]), "D"),
        "e": _emit(material, target, _combine(tree, look.outputs["Height"], look.outputs["Specular"],
                                              look.outputs["Rust"]), "E"),
    }
    written = np.all([(v[:, 0] != SENTINEL) for v in list(inputs.values()) + list(outputs.values())], axis=0)
    assert written.sum() > 0.95 * RESOLUTION ** 2, written.sum()
    a, b, c = inputs["a"][written], inputs["b"][written], inputs["c"][written]
    state = {"color": inputs["color"][written], "front": a[:, 0], "thickness": a[:, 1], "loss": a[:, 2],
             "hole": b[:, 0], "pit": b[:, 1], "crack": b[:, 2], "blister": c[:, 0], "deposit": c[:, 1],
             "onset": c[:, 2]}
    sim = ct.submodule("sim")
    native = sim.evaluate_look(inputs["position"][written], state, look=rust.object_look(obj), time=1.0e6,
                               end=float(obj["corrode_time_end"]),
                               growth_exponent=float(obj["corrode_growth_exponent"]))
    blender = {"base_color": outputs["base_color"][written], "roughness": outputs["d"][written, 0],
               "metallic": outputs["d"][written, 1], "alpha": outputs["d"][written, 2],
               "height": outputs["e"][written, 0], "specular": outputs["e"][written, 1],
               "rust": outputs["e"][written, 2]}
    # The plate holds what the look draws: rust and steel, pits, gaps, a hole.
    assert 0.3 < blender["rust"].mean() < 0.9 and (blender["alpha"] < 0.5).any()
    for name, tolerance in (("base_color", 2e-4), ("roughness", 2e-4), ("metallic", 2e-4), ("alpha", 1e-6),
                            ("height", 2e-7), ("specular", 2e-4), ("rust", 1e-6)):
        diff = np.abs(np.asarray(native[name], np.float64) - blender[name])
        diff = diff.max(axis=1) if diff.ndim == 2 else diff
        agree = (diff <= tolerance).mean()
        print(f"look match {bpy.app.version_string} {name}: {agree * 100:.2f} % of {len(diff)} texels within "
              f"{tolerance:g}, max {diff.max():.3g}", flush=True)
        assert agree > 0.985, (name, agree, diff.max())


ct.main(globals())
