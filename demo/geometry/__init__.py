"""Builders of the demo scenes' steel objects at real scale (metres), as clean closed meshes
with one packed true-scale UV map ("UVMap") each, made with bpy and bmesh alone:

    bolt.build_bolted_plate   M20 hex bolt with a real thread, washer, plate and nut, assembled
    chain.build_chain         short-link chain, 10 mm wire, links interlinked and touching
    pipe.build_pipe_through_wall  60.3 x 3.9 mm steel pipe through a concrete wall
    sheet.build_sheet         0.5 mm steel sheet, 400 x 300 mm, standing on its edge
"""

from .bolt import build_bolt, build_bolted_plate
from .chain import build_chain
from .nut import build_nut
from .pipe import build_pipe, build_pipe_through_wall
from .plate import build_plate
from .sheet import build_sheet
from .wall import build_wall
from .washer import build_washer

__all__ = [
    "build_bolt", "build_bolted_plate", "build_chain", "build_nut", "build_pipe", "build_pipe_through_wall",
    "build_plate", "build_sheet", "build_wall", "build_washer",
]
