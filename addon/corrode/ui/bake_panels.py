"""The Bake Maps panel of the Corrode tab: where and how corrode.bake writes the maps, its
progress while it runs, and the files of the last bake."""

from bpy.types import Panel

from .panel_base import CorrodePanel, draw_run


class CORRODE_PT_bake(CorrodePanel, Panel):
    bl_label = "Bake Maps"
    bl_idname = "CORRODE_PT_bake"

    def draw(self, context):
        from ..blender import bake_run

        layout = self.layout
        obj = self.mesh_object(context)
        if obj is None:
            layout.label(text="Select a mesh object", icon='INFO')
            return
        settings = obj.corrode
        layout.use_property_split = True
        layout.use_property_decorate = False
        layout.prop(settings, "bake_directory")
        layout.prop(settings, "bake_resolution")
        layout.prop(settings, "bake_margin")
        row = layout.row(heading="Formats")
        row.prop(settings, "bake_exr")
        row.prop(settings, "bake_png")
        layout.prop(settings, "bake_preset")
        layout.prop(settings, "bake_material")
        if settings.maps_loss is not None:
            layout.prop(settings, "bake_use_texel_maps")
        if len(obj.data.uv_layers) == 0:
            layout.label(text="No UV map: create one first", icon='ERROR')
        draw_run(layout, obj, "bake", "corrode.bake")
        report = settings.get(bake_run.BAKE_REPORT_KEY)
        if report is not None:
            box = layout.box()
            box.label(text=f"Last bake: {report.get('resolution', 0)}² in {report.get('seconds', 0.0):.1f} s",
                      icon='IMAGE_DATA')
            files = sorted(v for k, v in report.items() if k.startswith("file_"))
            for name in files[:12]:
                box.label(text=name)


classes = (CORRODE_PT_bake,)
