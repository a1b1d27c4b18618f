"""The Look panel of the Corrode tab: a preset, the bare steel, the relief, the feature size (with
the sizes it makes of the rust's specks and blotches) and the rust's tone, which the Corrode Rust
material shows as they change and the next bake writes into the maps."""

import bpy
from bpy.types import Panel

from .look_properties import FEATURE_LENGTHS
from .panel_base import CorrodePanel


def length_text(context, metres):
    """A physical length in the scene's unit system (metric when it has none), e.g. "1.4 mm"."""
    system = context.scene.unit_settings.system
    return bpy.utils.units.to_string('METRIC' if system == 'NONE' else system, 'LENGTH', metres, precision=2)


def factor_text(value):
    """A factor as "1.0×", "0.05×", "12.5×"."""
    digits = f"{value:.2f}".rstrip("0")
    return (digits + "0" if digits.endswith(".") else digits) + "×"


def feature_sizes(context, scale):
    """What Feature Size `scale` makes of the typical sizes: ["specks 1.8 mm", "blotches 2.9 cm"]."""
    return [f"{name} {length_text(context, length * scale)}" for name, length in FEATURE_LENGTHS]


def baked_look_differs(obj):
    """Whether the object shows baked maps made with other look settings than its own: the maps
    hold the relief, feature size and tone, so only a new bake shows a change of them."""
    from ..blender import bake_run
    from ..materials import rust

    report = obj.corrode.get(bake_run.BAKE_REPORT_KEY)
    baked = report.get("look") if report is not None else None
    if baked is None or not rust.shows_baked_maps(obj):
        return False
    baked = baked.to_dict() if hasattr(baked, "to_dict") else dict(baked)
    return baked != rust.object_look(obj)


def _draw_feature_sizes(layout, context, scale):
    """The factor, and beside it the sizes it gives the rust's features, one a line."""
    split = layout.split(factor=0.3)
    factor = split.row()
    factor.alignment = 'RIGHT'
    factor.label(text=factor_text(scale))
    sizes = split.column(align=True)
    for line in feature_sizes(context, scale):
        sizes.label(text=line)


class CORRODE_PT_look(CorrodePanel, Panel):
    bl_label = "Look"
    bl_idname = "CORRODE_PT_look"

    def draw(self, context):
        layout = self.layout
        obj = self.mesh_object(context)
        if obj is None:
            layout.label(text="Select a mesh object", icon='INFO')
            return
        settings = obj.corrode
        layout.operator_menu_enum("corrode.look_preset", "preset", text="Presets", icon='PRESET')
        steel = layout.row()
        steel.use_property_split = True
        steel.use_property_decorate = False
        steel.prop(settings, "look_steel")
        # Full-width sliders with the name inside: "Feature Size" does not fit a sidebar's label column.
        layout.prop(settings, "look_relief", slider=True)
        layout.prop(settings, "look_feature_scale")
        _draw_feature_sizes(layout, context, settings.look_feature_scale)
        layout.prop(settings, "look_tone", slider=True)
        if baked_look_differs(obj):
            box = layout.box()
            box.label(text="The maps have another look:", icon='INFO')
            box.label(text="Bake Maps again to see it")


classes = (CORRODE_PT_look,)
