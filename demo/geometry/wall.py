"""A concrete wall, 1.5 m wide, 1 m high and 0.2 m thick, with a round hole straight through it
for a pipe. Units are metres; the origin is the middle of its bottom edge, its faces normal to
y."""

import math

from .charted_mesh import ChartedMesh, to_object
from .holed_slab import add_holed_slab

MM = 0.001


def build_wall(name="Wall", size=(1.5, 1.0), thickness=0.2, hole_diameter=60.8 * MM, hole_height=0.5,
               cell=25.0 * MM, hole_segments=96, location=(0.0, 0.0, 0.0), collection=None):
    """The wall as one closed mesh; `size` is (width, height), `cell` the grid spacing on its
    faces and through its thickness, `hole_height` the hole's axis above the bottom edge."""
    width, height = size
    charted = ChartedMesh()
    add_holed_slab(charted, width, height, thickness, 0.5 * hole_diameter, cell, hole_segments,
                   hole_centre=(0.0, hole_height - 0.5 * height))
    x, y, z = location
    # The slab is built lying (thickness on local z, below 0); a quarter turn about x stands it up.
    return to_object(charted, name, location=(x, y - 0.5 * thickness, z + 0.5 * height),
                     rotation=(0.5 * math.pi, 0.0, 0.0), collection=collection)
