"""Operators of the atmospheric model (seed 001): galvanic partners (add, remove, find the
touching ones), painting the scratch and grease masks, and a UV map for the texel walk; and the
one-line summary of a run's report that simulate and batch.py print."""

import bpy
from bpy.props import EnumProperty
from bpy.types import Operator

from .atmospheric_properties import MASK_GROUPS
from .operator_base import mesh_poll, remove_active_item, target_object


def atmospheric_summary(report):
    """One line of an atmospheric run's report: lost/target mass, area, galvanic factor, holes."""
    lost, target = report.get("lost_mass_g", 0.0), report.get("target_mass_g", 0.0)
    text = (f"lost {lost:.4g} of {target:.4g} g over {report.get('area_m2', 0.0):.4g} m², "
            f"galvanic factor {report.get('galvanic_factor', 1.0):.3g}, "
            f"{report.get('holes', 0)} holes")
    if report.get("is_protected"):
        text += " (protected by a less noble partner)"
    return text


class CORRODE_OT_partner_add(Operator):
    """Add an empty partner slot: pick an object in contact (a galvanic couple, seed 001 sect. 3.1)"""

    bl_idname = "corrode.partner_add"
    bl_label = "Add Partner"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        return mesh_poll(context)

    def execute(self, context):
        settings = target_object(context).corrode
        settings.partners.add()
        settings.active_partner = len(settings.partners) - 1
        return {'FINISHED'}


class CORRODE_OT_partner_remove(Operator):
    """Remove the selected partner"""

    bl_idname = "corrode.partner_remove"
    bl_label = "Remove Partner"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        return mesh_poll(context) and len(target_object(context).corrode.partners) > 0

    def execute(self, context):
        remove_active_item(target_object(context).corrode, "partners", "active_partner")
        return {'FINISHED'}


class CORRODE_OT_partners_find(Operator):
    """Add every visible mesh object whose bounding box touches or overlaps the active object's to its partners"""

    bl_idname = "corrode.partners_find"
    bl_label = "Find Touching Objects"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        return mesh_poll(context)

    def execute(self, context):
        from ..blender import mesh_io

        obj = target_object(context)
        settings = obj.corrode
        box = mesh_io.world_bounds(obj)
        # Boxes that just touch count: a bolt sits exactly on its plate.
        tolerance = max(settings.contact_tolerance, 1e-4 * float(((box[1] - box[0]) ** 2).sum()) ** 0.5, 1e-6)
        known = {o.name for o in settings.partner_objects()}
        found = []
        for other in context.view_layer.objects:
            if other == obj or other.type != 'MESH' or other.name in known:
                continue
            if not other.visible_get(view_layer=context.view_layer):
                continue
            if mesh_io.bounds_touch(box, mesh_io.world_bounds(other), tolerance):
                found.append(other)
        empty = [p for p in settings.partners if p.object is None]
        for other in found:
            slot = empty.pop(0) if empty else settings.partners.add()
            slot.object = other
        if found:
            self.report({'INFO'}, f"Corrode: {len(found)} touching object(s) added: "
                                  + ", ".join(o.name for o in found))
        else:
            self.report({'INFO'}, f"Corrode: no other object touches '{obj.name}'")
        return {'FINISHED'}


class CORRODE_OT_paint_mask(Operator):
    """Paint where the metal is scratched (rust starts more often) or greased (less often): creates the vertex group if missing, makes it active and enters Weight Paint"""

    bl_idname = "corrode.paint_mask"
    bl_label = "Paint Mask"
    bl_options = {'REGISTER', 'UNDO'}

    mask: EnumProperty(name="Mask", items=(
        ('SCRATCH', "Scratches", "Vertex group corrode_scratch: weight 1 gives k_str = Scratch Strength"),
        ('GREASE', "Grease", "Vertex group corrode_grease: weight 1 gives k_gr = Grease Factor"),
    ), default='SCRATCH')

    @classmethod
    def poll(cls, context):
        return mesh_poll(context)

    def execute(self, context):
        obj = target_object(context)
        if obj.data.library is not None:
            self.report({'ERROR'}, f"The mesh of '{obj.name}' is linked from a library")
            return {'CANCELLED'}
        if not obj.visible_get(view_layer=context.view_layer):
            self.report({'ERROR'}, f"'{obj.name}' is hidden: show it to paint it")
            return {'CANCELLED'}
        name = MASK_GROUPS[self.mask]
        group = obj.vertex_groups.get(name)
        if group is None:
            group = obj.vertex_groups.new(name=name)
        obj.vertex_groups.active_index = group.index
        view_layer = context.view_layer
        if view_layer.objects.active != obj:
            view_layer.objects.active = obj
        if obj.mode != 'WEIGHT_PAINT':
            bpy.ops.object.mode_set(mode='WEIGHT_PAINT')
        return {'FINISHED'}


class CORRODE_OT_uv_create(Operator):
    """Give the active mesh a UV map by Smart UV Project (the atmospheric model runs on UV texels)"""

    bl_idname = "corrode.uv_create"
    bl_label = "Create UV Map"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        return mesh_poll(context)

    def execute(self, context):
        import math

        obj = target_object(context)
        mesh = obj.data
        if mesh.library is not None:
            self.report({'ERROR'}, f"The mesh of '{obj.name}' is linked from a library")
            return {'CANCELLED'}
        if len(mesh.polygons) == 0:
            self.report({'ERROR'}, f"'{obj.name}' has no faces to unwrap")
            return {'CANCELLED'}
        if not obj.visible_get(view_layer=context.view_layer):
            self.report({'ERROR'}, f"'{obj.name}' is hidden: show it to unwrap it")
            return {'CANCELLED'}
        view_layer = context.view_layer
        previous_active, previous_mode = view_layer.objects.active, obj.mode
        view_layer.objects.active = obj
        if len(mesh.uv_layers) == 0:
            mesh.uv_layers.new(name="UVMap")
        # Smart UV Project works on the selected faces in Edit Mode: unwrap all of them, then
        # give the selection and the mode back.
        selection = [p.select for p in mesh.polygons]
        try:
            bpy.ops.object.mode_set(mode='EDIT')
            bpy.ops.mesh.select_all(action='SELECT')
            bpy.ops.uv.smart_project(angle_limit=math.radians(66.0), island_margin=0.02)
        finally:
            bpy.ops.object.mode_set(mode='OBJECT')
            mesh.polygons.foreach_set("select", selection)
            if previous_mode != 'OBJECT':
                bpy.ops.object.mode_set(mode=previous_mode)
            view_layer.objects.active = previous_active
        mesh.update()
        self.report({'INFO'}, f"Corrode: UV map '{mesh.uv_layers.active.name}' made for '{obj.name}'")
        return {'FINISHED'}


classes = (CORRODE_OT_partner_add, CORRODE_OT_partner_remove, CORRODE_OT_partners_find,
           CORRODE_OT_paint_mask, CORRODE_OT_uv_create)
