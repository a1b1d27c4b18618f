"""Renders the rusted chain at five moments of its run — the baked Corrode Rust material's Time
input at 0, ¼, ½, ¾ and the end — into OUT_DIR/timelapse_0.png .. timelapse_4.png, each labelled
with its iteration, for run_demo.sh to put side by side.

    blender -b seawater.blend -P demo/render_timelapse.py -- OUT_DIR
"""

import os
import sys

import bpy

FRAMES = 5


def main(out_dir):
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.cycles.samples = 24
    scene.cycles.device = "CPU"
    scene.cycles.use_denoising = False
    scene.view_layers[0].cycles.use_denoising = False
    scene.render.resolution_x, scene.render.resolution_y = 384, 240
    scene.render.resolution_percentage = 100
    scene.render.image_settings.file_format = "PNG"
    scene.render.use_stamp = True  # the iteration, burnt into each frame
    for flag in ("use_stamp_date", "use_stamp_time", "use_stamp_render_time", "use_stamp_frame",
                 "use_stamp_camera", "use_stamp_lens", "use_stamp_scene", "use_stamp_filename",
                 "use_stamp_memory", "use_stamp_hostname", "use_stamp_frame_range", "use_stamp_marker"):
        if hasattr(scene.render, flag):
            setattr(scene.render, flag, False)
    scene.render.use_stamp_note = True
    scene.render.stamp_font_size = 14
    chain = bpy.data.objects["Chain"]
    material = chain.material_slots[0].material
    end = float(chain.get("corrode_time_end", 0.0))
    if material is None or material.get("corrode_rust_baked") != chain.name or end <= 0:
        raise SystemExit("render_timelapse: the chain shows no baked Corrode Rust material of a run")
    time_input = material.node_tree.nodes["Corrode Rust Time"].inputs["Time"]  # docs/material.md
    for i in range(FRAMES):
        time = end * i / (FRAMES - 1)
        time_input.default_value = time
        scene.render.stamp_note_text = f"iteration {time:.0f} of {end:.0f}"
        scene.render.filepath = os.path.join(out_dir, f"timelapse_{i}.png")
        bpy.ops.render.render(write_still=True)
        print(f"render_timelapse: Time {time:.1f} -> {scene.render.filepath}")


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1])
