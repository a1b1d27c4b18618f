"""corrode.look_preset: one of corrode.sim.look.LOOK_PRESETS onto the active object's look."""

from bpy.props import EnumProperty
from bpy.types import Operator

from .look_properties import preset_items
from .operator_base import mesh_poll, target_object


class CORRODE_OT_look_preset(Operator):
    """Set the bare steel, relief, feature size and rust tone of the object from a preset"""

    bl_idname = "corrode.look_preset"
    bl_label = "Look Preset"
    bl_options = {'REGISTER', 'UNDO'}

    preset: EnumProperty(name="Preset", items=preset_items)

    @classmethod
    def poll(cls, context):
        return mesh_poll(context)

    def execute(self, context):
        from ..sim.look import look_settings

        names = {identifier: name for identifier, name, _ in preset_items()}
        if self.preset not in names:
            self.report({'ERROR'}, f"Corrode: unknown look preset {self.preset!r}")
            return {'CANCELLED'}
        # Every setting from the preset: ones it leaves out go back to the defaults.
        target_object(context).corrode.set_look(look_settings(preset=names[self.preset]))
        return {'FINISHED'}


classes = (CORRODE_OT_look_preset,)
