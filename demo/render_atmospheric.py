"""Renders the three objects rusted by the atmospheric model, each from its own camera, with the
Corrode Rust material (Cycles, no denoising: Debian's Blender is built without OpenImageDenoise)
into OUT_DIR/atmospheric_<object>.png, and prints each run's report.

Each object shows the Corrode Rust material on the maps baked from its run's texel maps (batch
--bake): colour, roughness and metallic per texel, the loss as a tangent-space normal map, the
holes through the opacity map.

    blender -b atmospheric.blend -P demo/render_atmospheric.py -- OUT_DIR
"""

import os
import sys

import bpy

SHOTS = (("Bolt", "Camera Bolt"), ("Pipe", "Camera Pipe"), ("Sheet", "Camera Sheet"))
REPORT_KEY = "atmospheric_report"


def setup_render(scene):
    scene.render.engine = "CYCLES"
    scene.cycles.samples = 24
    scene.cycles.device = "CPU"
    scene.cycles.use_denoising = False
    scene.view_layers[0].cycles.use_denoising = False
    scene.cycles.max_bounces = 4
    scene.cycles.transparent_max_bounces = 8
    scene.render.resolution_x, scene.render.resolution_y = 640, 480
    scene.render.resolution_percentage = 100
    scene.render.image_settings.file_format = "PNG"
    scene.view_settings.view_transform = "Filmic"
    scene.view_settings.look = "High Contrast"


def rust_material(obj):
    material = obj.material_slots[0].material if obj.material_slots else None
    if material is None or material.get("corrode_rust_baked") != obj.name:
        raise SystemExit(f"render_atmospheric: '{obj.name}' does not show its baked Corrode Rust material")
    return material


def print_report(obj):
    report = obj.corrode.get(REPORT_KEY)
    if report is None:
        raise SystemExit(f"render_atmospheric: '{obj.name}' has no atmospheric report")
    r = report.to_dict()
    print(f"atmospheric '{obj.name}': {r['law']}; lost {r['lost_mass_g']:.4g} g of "
          f"{r['target_mass_g']:.4g} g targeted over {r['area_m2']:.4g} m² "
          f"(corroded {r['corroded_area_m2'] / r['area_m2'] * 100:.0f}%), galvanic factor "
          f"{r['galvanic_factor']:.3g}, {r['contact_faces']} contact and {r['aeration_faces']} "
          f"aeration faces, {r['start_points']} start points, {r['holes']} hole texels "
          f"({r['hole_area_m2'] * 1e4:.3g} cm²), loss mean {r['mean_loss_m'] * 1e6:.0f} µm, "
          f"max {r['max_loss_m'] * 1e6:.0f} µm, {r['texels']} texels")
    return r


def main(out_dir):
    scene = bpy.context.scene
    setup_render(scene)
    for name, camera in SHOTS:
        obj = bpy.data.objects[name]
        rust_material(obj)
        print_report(obj)
        scene.camera = bpy.data.objects[camera]
        scene.render.filepath = os.path.join(out_dir, f"atmospheric_{name.lower()}.png")
        bpy.ops.render.render(write_still=True)


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1])
