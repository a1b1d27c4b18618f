"""Renders the chain rusted by the seawater model with the Corrode Rust material on its baked maps
(Cycles, no denoising: Debian's Blender is built without OpenImageDenoise) into OUT.png.

    blender -b seawater.blend -P demo/render_seawater.py -- OUT.png
"""

import sys

import bpy


def main(out_path):
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.cycles.samples = 64
    scene.cycles.device = "CPU"
    scene.cycles.use_denoising = False
    scene.view_layers[0].cycles.use_denoising = False
    scene.render.resolution_x, scene.render.resolution_y = 960, 600
    scene.render.resolution_percentage = 100
    scene.render.image_settings.file_format = "PNG"
    chain = bpy.data.objects["Chain"]
    material = chain.material_slots[0].material if chain.material_slots else None
    if material is None or material.get("corrode_rust_baked") != chain.name:
        raise SystemExit("render_seawater: the chain does not show its baked Corrode Rust material")
    scene.render.filepath = out_path
    bpy.ops.render.render(write_still=True)


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1])
