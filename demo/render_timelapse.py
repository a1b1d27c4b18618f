"""Renders the rusted chain at five moments of its run — the Corrode Rust material's Time input at
0, ¼, ½, ¾ and the end — into OUT_DIR/timelapse_0.png .. timelapse_4.png, each labelled with its
iteration, for run_demo.sh to put side by side. The material from the run's attributes plays the
look back: young rust a thin orange tint, older rust a darker, thicker crust (docs/look.md).

    blender -b seawater.blend -P demo/render_timelapse.py -- OUT_DIR
"""

import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lighting  # noqa: E402

FRAMES = 5
SAMPLES = int(os.environ.get("CORRODE_DEMO_SAMPLES", "96"))


def rust_module():
    """The add-on's materials.rust (Blender 3.4 legacy add-on or 4.2+ extension)."""
    import importlib
    for name in ("corrode", "bl_ext.user_default.corrode"):
        try:
            return importlib.import_module(name + ".materials.rust")
        except ImportError:
            continue
    raise SystemExit("render_timelapse: the Corrode add-on is not enabled")


def main(out_dir):
    scene = bpy.context.scene
    lighting.render_settings(scene, samples=max(16, SAMPLES // 3), resolution=(480, 320))
    lighting.use_hdri(scene, os.path.join(out_dir, "hdri", "city.exr"), strength=1.0, rotation_deg=90.0)
    lighting.add_sun(scene)
    scene.camera = bpy.data.objects["Camera Chain Close"]
    scene.render.use_stamp = True  # the iteration, burnt into each frame
    for flag in ("use_stamp_date", "use_stamp_time", "use_stamp_render_time", "use_stamp_frame",
                 "use_stamp_camera", "use_stamp_lens", "use_stamp_scene", "use_stamp_filename",
                 "use_stamp_memory", "use_stamp_hostname", "use_stamp_frame_range", "use_stamp_marker"):
        if hasattr(scene.render, flag):
            setattr(scene.render, flag, False)
    scene.render.use_stamp_note = True
    scene.render.stamp_font_size = 14
    chain = bpy.data.objects["Chain"]
    end = float(chain.get("corrode_time_end", 0.0))
    if end <= 0:
        raise SystemExit("render_timelapse: the chain holds no run")
    rust = rust_module()
    time_input = rust.time_socket(rust.show(chain))  # docs/material.md
    for i in range(FRAMES):
        time = end * i / (FRAMES - 1)
        time_input.default_value = time
        scene.render.stamp_note_text = f"iteration {time:.0f} of {end:.0f}"
        scene.render.filepath = os.path.join(out_dir, f"timelapse_{i}.png")
        bpy.ops.render.render(write_still=True)
        print(f"render_timelapse: Time {time:.1f} -> {scene.render.filepath}")


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1])
