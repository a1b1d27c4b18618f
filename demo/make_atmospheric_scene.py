"""Builds the atmospheric demo scene: steel parts at their real size left in air (seed 001's
examples), each on concrete, with a mid shot and a close-up camera each:

    Bolt, Nut  an M20 bolt through a stainless-steel Plate, its nut and thread on top (a
               galvanic couple, sect. 3.1); the bolt's head and washer under the plate
    Pipe       a 60 mm steel pipe through a concrete Wall (differential aeration where it enters)
    Sheet      a 0.5 mm steel sheet standing on its long edge, its lower edge wet longer (water
               runs down and stays there) and its cut edge scratched, to be rusted through

The geometry comes from demo/geometry (true-scale UVs, no overlaps). The Corrode settings the
batch command line has no flag for are set here on the objects (the plate's metal, the bolt's
galvanic clamp, the pipe's aeration distance, the sheet's scratch mask), so the add-on must be
enabled. Deterministic.

    blender -b --factory-startup --addons corrode -P demo/make_atmospheric_scene.py -- OUT.blend
"""

import math
import os
import sys

import bpy
from mathutils import Matrix, Vector

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from geometry import build_bolted_plate, build_pipe_through_wall, build_sheet  # noqa: E402
import props  # noqa: E402

BOLT_X, PIPE_X, SHEET_X = 0.0, 3.0, 6.0  # far apart: each object's aeration sees only its own scene

# (camera name, location, target, focal length mm): a mid shot and a close-up (a hand's width) of each.
CAMERAS = (
    ("Camera Bolt", (BOLT_X + 0.16, -0.21, 0.15), (BOLT_X + 0.0, 0.0, 0.018), 60),
    ("Camera Bolt Close", (BOLT_X + 0.05, -0.07, 0.07), (BOLT_X + 0.0, 0.0, 0.032), 60),
    ("Camera Pipe", (PIPE_X + 0.75, -1.05, 0.85), (PIPE_X + 0.0, -0.28, 0.48), 40),
    ("Camera Pipe Close", (PIPE_X + 0.16, -0.33, 0.60), (PIPE_X + 0.0, -0.13, 0.50), 50),
    ("Camera Sheet", (SHEET_X + 0.12, -0.72, 0.24), (SHEET_X + 0.0, 0.0, 0.15), 50),
    ("Camera Sheet Close", (SHEET_X - 0.06, -0.16, 0.07), (SHEET_X - 0.06, 0.0, 0.04), 55),
)


def clear_scene():
    # Not read_factory_settings: that would also disable the add-on this script needs.
    for collection in (bpy.data.objects, bpy.data.meshes, bpy.data.materials, bpy.data.lights,
                       bpy.data.cameras, bpy.data.worlds):
        for block in list(collection):
            collection.remove(block)


def turn_over(objects, plate_thickness):
    """Turns the bolted plate over (nut and thread on top) so it lies on the ground at z = 0."""
    flip = Matrix.Translation((0, 0, plate_thickness)) @ Matrix.Rotation(math.pi, 4, 'X')
    bpy.context.view_layer.update()  # new objects' world matrices are only made by an update
    for obj in objects:
        if obj.parent is None:  # children follow their parent
            obj.matrix_world = flip @ obj.matrix_world


def bolt_scene():
    parts = build_bolted_plate(location=(BOLT_X, 0.0, 0.0))
    turn_over(parts.values(), 0.010)
    plate = parts["plate"]
    plate.corrode.nobility = 'STAINLESS_STEEL'
    for name in ("bolt", "nut", "washer"):
        # A small part on a large cathode: the bare area ratio would overstate the acceleration.
        parts[name].corrode.max_galvanic_factor = 3.0
    props.assign(plate, props.stainless())
    return parts


def pipe_scene():
    parts = build_pipe_through_wall(location=(PIPE_X, 0.0, 0.0))
    parts["pipe"].corrode.aeration_distance = 0.02
    props.assign(parts["wall"], props.concrete("Wall Concrete"))
    return parts


def paint(obj, group_name, reach):
    """A vertex group falling from 1 at the object's lowest point to 0 `reach` metres above it."""
    group = obj.vertex_groups.new(name=group_name)
    bpy.context.view_layer.update()
    heights = [(obj.matrix_world @ v.co).z for v in obj.data.vertices]
    lowest = min(heights)
    for v, z in zip(obj.data.vertices, heights):
        weight = max(0.0, 1.0 - (z - lowest) / reach)
        if weight > 0:
            group.add([v.index], weight, 'REPLACE')


def sheet_scene():
    sheet = build_sheet(location=(SHEET_X, 0.0, 0.0))
    # A sheet rusts through first along its lower edge (rust-look.md): rain runs down and the
    # water stays there longest (corrode_wet, the time of wetness), and its cut edge starts rust
    # (corrode_scratch).
    paint(sheet, "corrode_wet", 0.08)
    paint(sheet, "corrode_scratch", 0.02)
    return sheet


def main(out_path):
    clear_scene()
    scene = bpy.context.scene
    bolt = bolt_scene()
    pipe = pipe_scene()
    sheet = sheet_scene()
    for x in (BOLT_X, PIPE_X, SHEET_X):
        props.ground(f"Ground {x:g}", (x, 0.0, 0.0), size=2.4)
    for name, location, target, lens in CAMERAS:
        props.camera(name, location, target, lens)
    scene.camera = bpy.data.objects["Camera Bolt"]
    bpy.ops.wm.save_as_mainfile(filepath=os.path.abspath(out_path))
    names = sorted(o.name for o in bpy.data.objects if o.type == 'MESH')
    print(f"make_atmospheric_scene: wrote {out_path} ({', '.join(names)}; bolt parts {sorted(bolt)}, "
          f"pipe parts {sorted(pipe)}, sheet {sheet.name})")


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1])
