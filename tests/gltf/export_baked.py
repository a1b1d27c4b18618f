"""Blender side of the glTF check: rust a torus (seawater model), bake its maps as 16-bit PNG with
the glTF packing, show the baked Corrode Rust material and export the scene with Blender's own
glTF exporter.

    blender -b --python-exit-code 1 -P export_baked.py -- --outdir DIR

Writes DIR/maps/ and DIR/rusted_torus.glb (the validator runs on it next, see run.sh)."""

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "blender"))
import corrode_testing as ct  # noqa: E402

import bpy  # noqa: E402


def main():
    out = ct.outdir()
    ct.reset()
    obj = ct.torus(name="Rusted Torus", segments=48, rings=16)
    ct.add_current(obj, direction=(1, 0, 0))
    ct.add_current(obj, direction=(0, 1, -0.5), intensity=0.7)
    obj.corrode.iterations = 50
    ct.make_active(obj)
    assert bpy.ops.corrode.simulate() == {'FINISHED'}
    assert bpy.ops.corrode.uv_create() == {'FINISHED'}
    maps = os.path.join(out, "maps")
    assert bpy.ops.corrode.bake(directory=maps, resolution=512, formats={'PNG'}, preset='GLTF', material='EXPORT') == {'FINISHED'}
    glb = os.path.join(out, "rusted_torus.glb")
    bpy.ops.export_scene.gltf(filepath=glb, export_format='GLB', use_selection=True,
                              export_tangents=True)  # the normal map's MikkTSpace frame travels with it
    assert os.path.getsize(glb) > 10000, os.path.getsize(glb)
    print(f"export_baked: wrote {glb} ({os.path.getsize(glb)} bytes)")


if __name__ == "__main__":
    main()
