"""Renders the parts rusted by the atmospheric model, a mid shot and a close-up of each, with the
Corrode Rust material on their baked maps, lit by a real sky (Poly Haven's CC0 "city" HDRI,
scripts/fetch-hdri.sh), into OUT_DIR/atmospheric_<object>.png and atmospheric_<object>_close.png,
and prints each run's report. Cycles without denoising (Debian's Blender has no
OpenImageDenoise).

    blender -b atmospheric.blend -P demo/render_atmospheric.py -- OUT_DIR
"""

import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lighting  # noqa: E402

SHOTS = (("Bolt", ("Bolt", "Nut")), ("Pipe", ("Pipe",)), ("Sheet", ("Sheet",)))
REPORT_KEY = "atmospheric_report"
SAMPLES = int(os.environ.get("CORRODE_DEMO_SAMPLES", "96"))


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
    lighting.render_settings(scene, samples=SAMPLES, resolution=(960, 640))
    scene.cycles.max_bounces = 6
    scene.cycles.transparent_max_bounces = 12
    lighting.use_hdri(scene, os.path.join(out_dir, "hdri", "city.exr"), strength=1.0, rotation_deg=90.0)
    lighting.add_sun(scene)
    for name, parts in SHOTS:
        for part in parts:
            rust_material(bpy.data.objects[part])
            print_report(bpy.data.objects[part])
        for suffix, camera in (("", f"Camera {name}"), ("_close", f"Camera {name} Close")):
            scene.camera = bpy.data.objects[camera]
            scene.render.filepath = os.path.join(out_dir, f"atmospheric_{name.lower()}{suffix}.png")
            bpy.ops.render.render(write_still=True)


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1])
