"""A flat steel plate, 200 x 150 x 10 mm, with a 22 mm clearance hole for an M20 bolt through
its centre (ISO 273, medium series). The origin is the centre of the top face; the plate lies
below it, the hole's axis on z."""

from .charted_mesh import ChartedMesh, to_object
from .holed_slab import add_holed_slab

MM = 0.001
CLEARANCE_HOLE_DIAMETER = 22.0 * MM


def build_plate(name="Plate", size=(0.200, 0.150), thickness=10.0 * MM,
                hole_diameter=CLEARANCE_HOLE_DIAMETER, cell=5.0 * MM, hole_segments=96,
                location=(0.0, 0.0, 0.0), collection=None):
    """The plate as one closed mesh; `cell` is the grid spacing on its faces and through its
    thickness."""
    charted = ChartedMesh()
    add_holed_slab(charted, size[0], size[1], thickness, 0.5 * hole_diameter, cell, hole_segments)
    return to_object(charted, name, location=location, collection=collection)
