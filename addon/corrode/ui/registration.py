"""Registers every Corrode class with Blender, in dependency order, and Object.corrode."""

import bpy

from . import (atmospheric_operators, atmospheric_panels, atmospheric_properties, bake_operators, bake_panels,
               look_operators, look_panels, operators, panels, preview_mode, properties, seawater_operators,
               seawater_panels)

# Property groups first, CorrodePartner and CorrodeCurrent before CorrodeObjectSettings, which
# holds collections of them (the seawater settings are plain properties of a mixin: no class).
# Panels in the order they show, the parent CORRODE_PT_simulation before the models' sub-panels,
# Look between the simulation and the bake it goes into.
classes = (atmospheric_properties.classes + properties.classes
           + operators.classes + seawater_operators.classes + atmospheric_operators.classes
           + look_operators.classes + bake_operators.classes
           + panels.classes + seawater_panels.classes + atmospheric_panels.classes + look_panels.classes
           + bake_panels.classes)


def register():
    for cls in classes:
        bpy.utils.register_class(cls)
    properties.register_properties()
    preview_mode.register()  # Live Preview's file and undo handlers


def unregister():
    preview_mode.unregister()
    properties.unregister_properties()
    for cls in reversed(classes):
        bpy.utils.unregister_class(cls)
