"""The Corrode tab of the 3D viewport sidebar (N panel): Live Preview, Environment (with the
model), Fields and Simulation. Simulation draws the chosen model's settings from seawater_panels.py or
atmospheric_panels.py, which also hold that model's sub-panels (Tendency Weights and Triggers;
Contact & Aeration and Scratches & Grease); panel_base.py holds what every panel shares."""

from bpy.types import Panel, UIList

from ..blender import naming
from . import atmospheric_panels, seawater_panels
from .panel_base import CorrodePanel, draw_run

# Kept importable from here: tests/blender/test_atmospheric.py calls ui.panels.expected_loss.
expected_loss = atmospheric_panels.expected_loss


class CORRODE_UL_currents(UIList):
    """Currents of the active object, one row each."""

    def draw_item(self, context, layout, data, item, icon, active_data, active_propname, index):
        split = layout.split(factor=0.7)
        split.prop(item, "name", text="", emboss=False, icon='FORCE_WIND')
        split.label(text=f"{item.intensity:.2f}")


class CORRODE_PT_live_preview(CorrodePanel, Panel):
    """Live Preview (preview_mode.py): the toggle in the header, what it runs and its state."""

    bl_label = "Live Preview"
    bl_idname = "CORRODE_PT_live_preview"

    @classmethod
    def poll(cls, context):
        return cls.mesh_object(context) is not None

    def draw_header(self, context):
        self.layout.prop(self.mesh_object(context).corrode, "live_preview", text="")

    def draw(self, context):
        from . import preview_mode
        preview_mode.draw(self.layout, self.mesh_object(context))


class CORRODE_PT_environment(CorrodePanel, Panel):
    bl_label = "Environment"
    bl_idname = "CORRODE_PT_environment"

    def draw(self, context):
        layout = self.layout
        obj = self.mesh_object(context)
        if obj is None:
            layout.label(text="Select a mesh object", icon='INFO')
            return
        settings = obj.corrode
        layout.use_property_split = True
        layout.use_property_decorate = False
        col = layout.column()
        col.prop(settings, "model")
        col.prop(settings, "seed")
        col.prop(settings, "up_axis")
        col.prop(settings, "salt_scale")
        row = layout.row()
        row.use_property_split = False
        row.prop(settings, "use_occluders")

        layout.use_property_split = False
        layout.label(text="Currents")
        row = layout.row()
        row.template_list("CORRODE_UL_currents", "", settings, "currents", settings, "active_current", rows=2)
        buttons = row.column(align=True)
        buttons.operator("corrode.current_add", icon='ADD', text="")
        buttons.operator("corrode.current_remove", icon='REMOVE', text="")
        if 0 <= settings.active_current < len(settings.currents):
            current = settings.currents[settings.active_current]
            col = layout.column()
            col.use_property_split = True
            col.use_property_decorate = False
            row = col.row()
            row.enabled = current.arrow is None
            row.prop(current, "direction")
            row = col.row(align=True)
            row.prop(current, "arrow")
            row.operator("corrode.current_arrow_add", text="", icon='EMPTY_SINGLE_ARROW')
            col.prop(current, "intensity")
            col.prop(current, "spread")


class CORRODE_PT_fields(CorrodePanel, Panel):
    bl_label = "Fields"
    bl_idname = "CORRODE_PT_fields"

    def draw(self, context):
        layout = self.layout
        obj = self.mesh_object(context)
        if obj is None:
            layout.label(text="Select a mesh object", icon='INFO')
            return
        settings = obj.corrode
        # Full-width fields with the label inside: the names are long for a narrow sidebar.
        col = layout.column(align=True)
        col.prop(settings, "curvature_radius")
        col.prop(settings, "max_accessibility")
        col = layout.column(align=True)
        col.prop(settings, "accessibility_rays", text="Rays")
        col.prop(settings, "current_samples", text="Current Samples")
        col.prop(settings, "share_rays")
        if len(settings.currents) > 1:
            layout.prop(settings, "tendency_current")
        draw_run(layout, obj, "fields", "corrode.compute_fields")

        written = [n for n in obj.data.attributes.keys() if naming.is_run_output(n)]
        box = layout.box()
        box.label(text=f"{len(written)} attributes written" if written
                  else "No fields computed yet", icon='MESH_DATA')

        layout.separator()
        layout.label(text="Preview")
        col = layout.column()
        col.prop(settings, "preview", text="")
        values = col.column(align=True)
        values.prop(settings, "preview_min")
        values.prop(settings, "preview_max")
        row = col.row(align=True)
        row.operator("corrode.preview", text="Show", icon='SHADING_TEXTURE').action = 'SHOW'
        row.operator("corrode.preview", text="Hide", icon='HIDE_ON').action = 'HIDE'
        row.operator("corrode.preview", text="Fit", icon='FULLSCREEN_EXIT').action = 'FIT'
        shading = getattr(context.space_data, "shading", None)
        if shading is not None and shading.type in {'SOLID', 'WIREFRAME'} and settings.preview_material:
            col.label(text="Shown in Material Preview", icon='INFO')


class CORRODE_PT_simulation(CorrodePanel, Panel):
    bl_label = "Simulation"
    bl_idname = "CORRODE_PT_simulation"

    def draw(self, context):
        layout = self.layout
        obj = self.mesh_object(context)
        if obj is None:
            layout.label(text="Select a mesh object", icon='INFO')
            return
        settings = obj.corrode
        layout.prop(settings, "model")
        if settings.model == 'ATMOSPHERIC':
            atmospheric_panels.draw_atmospheric(layout, obj, settings)
        else:
            seawater_panels.draw_seawater(layout, obj, settings)
        row = layout.row(align=True)
        row.operator("corrode.rust_material", text="Show Rust", icon='SHADING_RENDERED').action = 'SHOW'
        row.operator("corrode.rust_material", text="Hide", icon='HIDE_ON').action = 'HIDE'


# The parent CORRODE_PT_simulation before the models' sub-panels (registration.py).
# Live Preview first: it sits at the top of the tab.
classes = (CORRODE_UL_currents, CORRODE_PT_live_preview, CORRODE_PT_environment, CORRODE_PT_fields,
           CORRODE_PT_simulation)
