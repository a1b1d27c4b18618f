"""Bake benchmark against Blender's own way, side by side in one Blender process.

    blender -b --factory-startup --python-exit-code 1 -P tests/bench/bench_bake_blender.py -- \\
        --addon build/addon [--resolution 4096] [--json build/bench_bake_blender.json]

On one generated torus with a UV map and rust layers per vertex (smooth noise patches, and
rust_color / rust_roughness / rust_metallic of the look evaluated at the vertices by
corrode.sim.evaluate_look) it times:
  - Corrode: corrode.sim.bake_maps, the full set (layers EXR, base colour, roughness, metallic,
    tangent normal, height, opacity) as EXR, with the look's detail (docs/look.md);
  - Cycles: the same six PBR channels baked the way an artist would in Blender — an EMIT bake of
    each per-vertex attribute (base colour, roughness, metallic, height, opacity; 1 sample) and a
    NORMAL bake (tangent space) — each into a float image of the same size, saved as EXR.
Cycles interpolates the attributes only (none of the look's detail), so the ratio is conservative.
"""

import argparse
import json
import math
import os
import sys
import tempfile
import time

import bpy
import numpy as np


def arguments():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    parser = argparse.ArgumentParser()
    parser.add_argument("--addon", required=True, help="folder holding the corrode package")
    parser.add_argument("--resolution", type=int, default=4096)
    parser.add_argument("--segments", type=int, default=256)
    parser.add_argument("--rings", type=int, default=128)
    parser.add_argument("--json")
    return parser.parse_args(argv)


def torus(segments, rings, major=1.0, minor=0.3):
    """A quad torus with a seamless-in-3D UV map (u around the ring, v around the tube)."""
    i, j = np.meshgrid(np.arange(segments), np.arange(rings), indexing="ij")
    u, v = 2 * np.pi * i / segments, 2 * np.pi * j / rings
    verts = np.stack([(major + minor * np.cos(v)) * np.cos(u), (major + minor * np.cos(v)) * np.sin(u),
                      minor * np.sin(v)], axis=-1).reshape(-1, 3)
    a = (i * rings + j).reshape(-1)
    b = (((i + 1) % segments) * rings + j).reshape(-1)
    c = (((i + 1) % segments) * rings + (j + 1) % rings).reshape(-1)
    d = (i * rings + (j + 1) % rings).reshape(-1)
    faces = np.stack([a, b, c, d], axis=1)
    mesh = bpy.data.meshes.new("BenchTorus")
    mesh.from_pydata(verts.tolist(), [], faces.tolist())
    layer = mesh.uv_layers.new(name="UVMap")
    corner_uv = []
    for f in range(len(faces)):
        fi, fj = divmod(f, rings)
        for di, dj in ((0, 0), (1, 0), (1, 1), (0, 1)):
            corner_uv.append(((fi + di) / segments, (fj + dj) / rings))
    layer.data.foreach_set("uv", np.asarray(corner_uv, dtype=np.float32).reshape(-1))
    obj = bpy.data.objects.new("BenchTorus", mesh)
    bpy.context.scene.collection.objects.link(obj)
    return obj, verts


def rust_layers(sim, verts):
    """Smooth rust patches per vertex (sums of a few sines of position), as a run would give."""
    x, y, z = verts[:, 0], verts[:, 1], verts[:, 2]
    field = np.sin(3.1 * x + 1.3) * np.cos(2.7 * y - 0.4) + 0.6 * np.sin(5.3 * z + 2.1 * x)
    rusted = field > 0.1
    density = np.clip((field - 0.1) * 2.0, 0.0, 1.0).astype(np.float32)
    layers = {"magnetite": (density * 0.4 * rusted).astype(np.float32),
              "hematite": (density * 0.6 * rusted).astype(np.float32),
              "pit": (np.clip(np.sin(17 * x) * np.sin(13 * y) - 0.8, 0, 1) * rusted).astype(np.float32),
              "blister": (1e-3 * density * (np.sin(9 * z) > 0.5)).astype(np.float32),
              "hole": np.zeros(len(verts), dtype=np.float32),
              "age": np.where(rusted, 10.0 * (1 - density), -1.0).astype(np.float32)}
    look = sim.evaluate_look(verts, {"front": np.where(rusted, 0.02, -0.02), "thickness": 4e-4 * density,
                                     "pit": layers["pit"]})
    return layers, {"color": look["base_color"], "roughness": look["roughness"], "metallic": look["metallic"]}


def write_attributes(mesh, layers, brdf):
    def point(name, values, kind='FLOAT'):
        attribute = mesh.attributes.new(name, kind, 'POINT')
        if kind == 'FLOAT':
            attribute.data.foreach_set("value", np.ascontiguousarray(values, dtype=np.float32))
        else:
            rgba = np.concatenate([values, np.ones((len(values), 1), dtype=np.float32)], axis=1)
            attribute.data.foreach_set("color", np.ascontiguousarray(rgba, dtype=np.float32).reshape(-1))
    point("rust_color", brdf["color"], 'FLOAT_COLOR')
    point("rust_roughness", brdf["roughness"])
    point("rust_metallic", brdf["metallic"])
    point("rust_height", layers["blister"])
    point("rust_opacity", 1.0 - layers["hole"])


def corner_arrays(obj):
    mesh = obj.data
    mesh.calc_loop_triangles()
    m = len(mesh.loop_triangles)
    tris = np.empty(m * 3, dtype=np.int32)
    mesh.loop_triangles.foreach_get("vertices", tris)
    loops = np.empty(m * 3, dtype=np.int32)
    mesh.loop_triangles.foreach_get("loops", loops)
    uv = np.empty(len(mesh.loops) * 2, dtype=np.float32)
    mesh.uv_layers.active.data.foreach_get("uv", uv)
    return tris.reshape(m, 3), np.ascontiguousarray(uv.reshape(-1, 2)[loops].reshape(m, 3, 2))


def cycles_bake(obj, resolution, folder):
    """Seconds for Cycles to bake the six PBR channels of the attributes into float images."""
    scene = bpy.context.scene
    scene.render.engine = 'CYCLES'
    scene.cycles.samples = 1
    scene.cycles.device = 'CPU'
    scene.render.bake.margin = 16
    if hasattr(scene.render.bake, "margin_type"):
        scene.render.bake.margin_type = 'EXTEND'
    material = bpy.data.materials.new("BenchBake")
    material.use_nodes = True
    obj.data.materials.append(material)
    tree = material.node_tree
    tree.nodes.clear()
    output = tree.nodes.new("ShaderNodeOutputMaterial")
    emission = tree.nodes.new("ShaderNodeEmission")
    attribute = tree.nodes.new("ShaderNodeAttribute")
    texture = tree.nodes.new("ShaderNodeTexImage")
    tree.links.new(emission.outputs["Emission"], output.inputs["Surface"])
    image = bpy.data.images.new("BenchTarget", resolution, resolution, float_buffer=True)
    image.colorspace_settings.name = 'Non-Color'
    texture.image = image
    tree.nodes.active = texture
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)
    times = {}
    for channel, name, socket in (("base_color", "rust_color", "Color"), ("roughness", "rust_roughness", "Fac"),
                                  ("metallic", "rust_metallic", "Fac"), ("height", "rust_height", "Fac"),
                                  ("opacity", "rust_opacity", "Fac"), ("normal", None, None)):
        start = time.perf_counter()
        if name is None:
            principled = tree.nodes.new("ShaderNodeBsdfPrincipled")
            tree.links.new(principled.outputs[0], output.inputs["Surface"])
            bpy.ops.object.bake(type='NORMAL', normal_space='TANGENT', use_clear=True)
        else:
            attribute.attribute_name = name
            tree.links.new(attribute.outputs[socket], emission.inputs["Color"])
            bpy.ops.object.bake(type='EMIT', use_clear=True)
        image.filepath_raw = os.path.join(folder, f"cycles_{channel}.exr")
        image.file_format = 'OPEN_EXR'
        image.save()
        times[channel] = time.perf_counter() - start
    return times


def main():
    args = arguments()
    sys.path.insert(0, os.path.abspath(args.addon))
    from corrode import sim  # the add-on's bpy-free API and its native module

    bpy.ops.wm.read_factory_settings(use_empty=True)
    obj, verts = torus(args.segments, args.rings)
    layers, brdf = rust_layers(sim, verts)
    write_attributes(obj.data, layers, brdf)
    triangles, uvs = corner_arrays(obj)
    vertices = np.ascontiguousarray(verts, dtype=np.float32)
    folder = tempfile.mkdtemp(prefix="corrode-bench-bake-")
    r = args.resolution
    start = time.perf_counter()
    files = sim.bake_maps(vertices, triangles, uvs, layers, resolution=r, margin=16, directory=folder,
                          name="bench", formats=("exr",))
    corrode_seconds = time.perf_counter() - start
    cycles = cycles_bake(obj, r, folder)
    cycles_seconds = sum(cycles.values())
    ratio = cycles_seconds / corrode_seconds
    print(f"bake {r}x{r}, {len(triangles)} triangles, {os.cpu_count()} CPUs, Blender {bpy.app.version_string}")
    print(f"  corrode.sim.bake_maps, full set EXR ({len(files)} files): {corrode_seconds:8.2f} s")
    for channel, seconds in cycles.items():
        print(f"  cycles {channel:<10} {'NORMAL' if channel == 'normal' else 'EMIT':<6} bake: {seconds:8.2f} s")
    print(f"  cycles, the same six channels:            {cycles_seconds:8.2f} s")
    print(f"  corrode is {ratio:.1f}x faster than Cycles")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"resolution": r, "triangles": int(len(triangles)), "corrode_seconds": corrode_seconds,
                       "cycles_seconds": cycles, "cycles_total_seconds": cycles_seconds,
                       "speedup": ratio, "blender": bpy.app.version_string}, f, indent=2)
    for name in os.listdir(folder):
        os.remove(os.path.join(folder, name))
    os.rmdir(folder)
    return 0 if math.isfinite(ratio) else 1


if __name__ == "__main__":
    sys.exit(main())
