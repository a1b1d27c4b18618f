"""Builds the seawater demo scene: a short-link chain of 10 mm steel wire (demo/geometry/chain.py),
ten links interlinked and touching, lying on concrete, with a mid shot and a close-up camera of
the links' contacts. The chain is one object, so the contacts shelter each other in the model.

    blender -b --factory-startup -P demo/make_seawater_scene.py -- OUT.blend
"""

import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from geometry import build_chain  # noqa: E402
import props  # noqa: E402

CAMERAS = (
    ("Camera Chain", (0.17, -0.36, 0.22), (0.0, 0.0, 0.012), 50),
    ("Camera Chain Close", (0.03, -0.075, 0.06), (0.0, 0.0, 0.013), 60),
)


def main(out_path):
    for collection in (bpy.data.objects, bpy.data.meshes, bpy.data.materials, bpy.data.lights,
                       bpy.data.cameras):
        for block in list(collection):
            collection.remove(block)
    chain = build_chain(name="Chain", links=10)
    # Centred on the origin along x, resting on the ground at z = 0.
    low = min((chain.matrix_world @ v.co).z for v in chain.data.vertices)
    xs = [(chain.matrix_world @ v.co).x for v in chain.data.vertices]
    chain.location.x -= 0.5 * (min(xs) + max(xs))
    chain.location.z -= low
    props.ground("Ground", (0.0, 0.0, 0.0), size=2.0)
    for name, location, target, lens in CAMERAS:
        props.camera(name, location, target, lens)
    bpy.context.scene.camera = bpy.data.objects["Camera Chain"]
    bpy.ops.wm.save_as_mainfile(filepath=os.path.abspath(out_path))
    print(f"make_seawater_scene: wrote {out_path} (chain of {len(chain.data.polygons)} faces)")


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1])
