"""Operators under bpy.ops.corrode.* for the environment, the fields and what both models share.

compute_fields (a fields run, blender/fields_run.py) and simulate (a seawater run,
blender/seawater_run.py, or an atmospheric run, blender/atmospheric_run.py, by Object.corrode.model)
are run operators on the driver of operator_base.py; the currents' list and arrows, the field
preview and the Corrode Rust material are plain operators. The seawater-only operators are in
seawater_operators.py, the atmospheric-only ones in atmospheric_operators.py.
"""

import bpy
from bpy.props import EnumProperty, StringProperty
from bpy.types import Operator

from . import operator_base
from .atmospheric_operators import atmospheric_summary
from .operator_base import RunOperator, mesh_poll, remove_active_item, target_object

# Kept importable from here: tests/blender/ui/ui_test.py polls operators.active_runs, batch.py
# imports operators.atmospheric_summary (the same list and function as their home modules').
active_runs = operator_base.active_runs


def _prepare_fields(operator, context):
    """Read the target object; returns a FieldsRun or None after reporting why not."""
    from ..blender import fields_run, mesh_io

    obj = target_object(context)
    try:
        mesh_io.check_writable(obj)
        settings = obj.corrode
        return fields_run.FieldsRun.prepare(
            context, obj, settings.to_sim_kwargs(), tendency_current=settings.tendency_current,
            use_occluders=settings.use_occluders)
    except mesh_io.MeshError as exc:
        operator.report({'ERROR'}, str(exc))
        return None


class CORRODE_OT_compute_fields(RunOperator, Operator):
    """Compute curvature, accessibility, orientation, current and salt fields and the six rust tendencies of the active mesh (seed 000 sect. 4.1) into vertex attributes"""

    bl_idname = "corrode.compute_fields"
    bl_label = "Compute Fields"
    bl_options = {'REGISTER', 'UNDO'}
    what = "computing fields"

    def prepare_run(self, context):
        return _prepare_fields(self, context)

    def finished(self, context, run):
        obj = bpy.data.objects.get(run.object_name)
        if obj is not None:  # fit the preview range (and material, if shown) to the new data
            from ..materials import preview
            preview.retarget(obj)
        self.report({'INFO'}, f"Corrode: wrote {len(run.written)} attributes on '{run.object_name}' "
                              f"({len(run.vertices)} vertices)")
        return {'FINISHED'}


class CORRODE_OT_simulate(RunOperator, Operator):
    """Grow rust on the active mesh with the chosen model (Seawater: seed 000's L-system, with the history plot and, on request, the blister shape key; Atmospheric: seed 001's texel walk on the UV map, with packed texel maps) into rust_* vertex attributes"""

    bl_idname = "corrode.simulate"
    bl_label = "Simulate"
    bl_options = {'REGISTER', 'UNDO'}
    what = "the seawater simulation"

    plot_path: StringProperty(
        name="Plot", subtype='FILE_PATH', default="", options={'SKIP_SAVE'},
        description="Where the history plot PNG goes (empty: Blender's temporary folder)")

    def prepare_run(self, context):
        from ..blender import mesh_io

        obj = target_object(context)
        try:
            mesh_io.check_writable(obj)
            settings = obj.corrode
            if settings.model == 'ATMOSPHERIC':
                return self._prepare_atmospheric(context, obj, settings)
            if settings.model != 'SEAWATER':
                raise mesh_io.MeshError(f"Model {settings.model} is not available")
            return self._prepare_seawater(context, obj, settings)
        except mesh_io.MeshError as exc:
            self.report({'ERROR'}, str(exc))
            return None

    def _prepare_seawater(self, context, obj, settings):
        from ..blender import seawater_run

        self.what = "the seawater simulation"
        return seawater_run.SeawaterRun.prepare(
            context, obj, settings.to_seawater_kwargs(), use_occluders=settings.use_occluders,
            blister_displacement=settings.blister_displacement, plot_path=self.plot_path or None)

    def _prepare_atmospheric(self, context, obj, settings):
        from ..blender import atmospheric_run

        self.what = "the atmospheric simulation"
        return atmospheric_run.AtmosphericRun.prepare(
            context, obj, settings.to_atmospheric_kwargs(), use_occluders=settings.use_occluders,
            partner_objects=settings.partner_objects(),
            scratch_strength=settings.scratch_strength, grease_factor=settings.grease_factor)

    def finished(self, context, run):
        if run.kind == "atmospheric":
            report = run.report_figures()
            self.report({'INFO'}, f"Corrode: {atmospheric_summary(report)} on '{run.object_name}'; "
                                  f"wrote {len(run.written)} attributes and the texel maps")
            return {'FINISHED'}
        summary = run.summary()
        oxide = max(summary["coverage"]["magnetite"], summary["coverage"]["hematite"])
        self.report({'INFO'}, f"Corrode: {summary['iterations']} iterations on '{run.object_name}', "
                              f"oxide on {oxide * 100:.0f}% of {summary['nodes']} graph nodes; "
                              f"wrote {len(run.written)} attributes, plot {run.plot_path}")
        return {'FINISHED'}


class CORRODE_OT_current_add(Operator):
    """Add an ocean current to the active object's environment"""

    bl_idname = "corrode.current_add"
    bl_label = "Add Current"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        return mesh_poll(context)

    def execute(self, context):
        settings = target_object(context).corrode
        current = settings.currents.add()
        current.name = f"Current {len(settings.currents)}"
        settings.active_current = len(settings.currents) - 1
        return {'FINISHED'}


class CORRODE_OT_current_remove(Operator):
    """Remove the selected ocean current"""

    bl_idname = "corrode.current_remove"
    bl_label = "Remove Current"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        return mesh_poll(context) and len(target_object(context).corrode.currents) > 0

    def execute(self, context):
        remove_active_item(target_object(context).corrode, "currents", "active_current")
        return {'FINISHED'}


class CORRODE_OT_current_arrow_add(Operator):
    """Add a single-arrow empty along the selected current and link it: rotate the arrow in the viewport to steer the current (its world +Z axis is the direction at run time)"""

    bl_idname = "corrode.current_arrow_add"
    bl_label = "Add Arrow"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        return mesh_poll(context) and len(target_object(context).corrode.currents) > 0

    def execute(self, context):
        from mathutils import Vector

        obj = target_object(context)
        settings = obj.corrode
        index = min(settings.active_current, len(settings.currents) - 1)
        current = settings.currents[index]
        direction = Vector(current.world_direction())
        if direction.length == 0.0:
            self.report({'ERROR'}, f"{current.name}: the direction is zero")
            return {'CANCELLED'}
        direction.normalize()
        arrow = bpy.data.objects.new(f"{obj.name} {current.name}", None)
        arrow.empty_display_type = 'SINGLE_ARROW'
        radius = max(obj.dimensions) * 0.5 if max(obj.dimensions) > 0 else 1.0
        arrow.empty_display_size = radius * 0.8
        centre = obj.matrix_world.translation
        arrow.location = centre - direction * (radius * 1.6)  # upstream, pointing at the object
        arrow.rotation_mode = 'QUATERNION'
        arrow.rotation_quaternion = direction.to_track_quat('Z', 'Y')
        collection = obj.users_collection[0] if obj.users_collection else context.scene.collection
        collection.objects.link(arrow)
        current.arrow = arrow  # an arrow linked before stays in the scene, unlinked
        context.view_layer.update()
        return {'FINISHED'}


class CORRODE_OT_preview(Operator):
    """Show or hide the Corrode Preview heat map of the chosen field or tendency"""

    bl_idname = "corrode.preview"
    bl_label = "Corrode Preview"
    bl_options = {'REGISTER', 'UNDO'}

    action: EnumProperty(items=(
        ('SHOW', "Show", "Build the preview material and show it on the object"),
        ('HIDE', "Hide", "Give the object's material slots back to its own materials"),
        ('FIT', "Fit Range", "Set Min and Max from the attribute's values"),
    ), default='SHOW')

    @classmethod
    def poll(cls, context):
        return mesh_poll(context)

    def execute(self, context):
        from ..materials import preview

        obj = target_object(context)
        try:
            if self.action == 'SHOW':
                preview.show(obj)
                if obj.data.attributes.get(obj.corrode.preview) is None:
                    self.report({'WARNING'}, f"'{obj.name}' has no attribute {obj.corrode.preview} "
                                             "yet: compute fields first")
            elif self.action == 'HIDE':
                preview.hide(obj)
            elif preview.retarget(obj) is None:
                self.report({'WARNING'}, f"'{obj.name}' has no attribute {obj.corrode.preview}")
        except (KeyError, ValueError, FileNotFoundError) as exc:
            self.report({'ERROR'}, f"Corrode preview: {exc}")
            return {'CANCELLED'}
        return {'FINISHED'}


class CORRODE_OT_rust_material(Operator):
    """Show or hide the Corrode Rust material (colour, roughness and metallic of the last run)"""

    bl_idname = "corrode.rust_material"
    bl_label = "Corrode Rust"
    bl_options = {'REGISTER', 'UNDO'}

    action: EnumProperty(items=(
        ('SHOW', "Show", "Build the Corrode Rust material and show it on the object"),
        ('HIDE', "Hide", "Give the object's material slots back to its own materials"),
    ), default='SHOW')

    @classmethod
    def poll(cls, context):
        return mesh_poll(context)

    def execute(self, context):
        from ..blender import naming
        from ..materials import rust

        obj = target_object(context)
        try:
            if self.action == 'SHOW':
                rust.show(obj)
                if obj.data.attributes.get(naming.COLOR_ATTRIBUTE) is None:
                    self.report({'WARNING'}, f"'{obj.name}' has no {naming.COLOR_ATTRIBUTE} yet: "
                                             "simulate first")
            else:
                rust.hide(obj)
        except (KeyError, ValueError, FileNotFoundError) as exc:
            self.report({'ERROR'}, f"Corrode Rust: {exc}")
            return {'CANCELLED'}
        return {'FINISHED'}


classes = (CORRODE_OT_compute_fields, CORRODE_OT_simulate, CORRODE_OT_current_add,
           CORRODE_OT_current_remove, CORRODE_OT_current_arrow_add, CORRODE_OT_preview,
           CORRODE_OT_rust_material)
