"""Renders the chain rusted by the seawater model with the Corrode Rust material on its baked
maps, a mid shot and a close-up, lit by a real sky (Poly Haven's CC0 "city" HDRI,
scripts/fetch-hdri.sh), into OUT_DIR/seawater.png and OUT_DIR/seawater_close.png (Cycles, no
denoising: Debian's Blender is built without OpenImageDenoise).

    blender -b seawater.blend -P demo/render_seawater.py -- OUT_DIR
"""

import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lighting  # noqa: E402

SAMPLES = int(os.environ.get("CORRODE_DEMO_SAMPLES", "96"))


def main(out_dir):
    scene = bpy.context.scene
    lighting.render_settings(scene, samples=SAMPLES, resolution=(960, 640))
    lighting.use_hdri(scene, os.path.join(out_dir, "hdri", "city.exr"), strength=1.0, rotation_deg=90.0)
    lighting.add_sun(scene)
    chain = bpy.data.objects["Chain"]
    material = chain.material_slots[0].material if chain.material_slots else None
    if material is None or material.get("corrode_rust_baked") != chain.name:
        raise SystemExit("render_seawater: the chain does not show its baked Corrode Rust material")
    for suffix, camera in (("", "Camera Chain"), ("_close", "Camera Chain Close")):
        scene.camera = bpy.data.objects[camera]
        scene.render.filepath = os.path.join(out_dir, f"seawater{suffix}.png")
        bpy.ops.render.render(write_still=True)


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1])
