"""Object.corrode: the per-object Corrode settings, saved in the .blend.

CorrodeObjectSettings is the root group. It holds the shared settings here: the environment
(seed, up axis, salt scale, the currents and occluders), the fields (curvature radius,
accessibility, samples; to_sim_kwargs() gives the arguments of corrode.sim.compute_fields), the
model Simulate runs, the preview and Live Preview (live_preview, live_preview_run;
preview_mode.py). The model settings come from two mixins, so every property keeps its flat
path Object.corrode.<name> and saved .blend files load unchanged:
seawater_properties.SeawaterSettings (corrode.sim.simulate_seawater, seed 000) and
atmospheric_properties.AtmosphericSettings (corrode.sim.simulate_atmospheric, seed 001), the
bake settings from bake_properties.BakeSettings (corrode.bake) and the look of the rust from
look_properties.LookSettings (corrode.sim.look: bare steel, relief, feature size, tone).

A current may be linked to an arrow empty: its world +Z axis (the way a SINGLE_ARROW empty
points) is then the current's direction at run time.

Lengths are in metres of world space, like the mesh handed to corrode.sim; 0 in the optional
lengths means "let corrode.sim choose" (None in its API).
"""

import math

import bpy
from bpy.props import (BoolProperty, CollectionProperty, EnumProperty, FloatProperty,
                       FloatVectorProperty, IntProperty, PointerProperty)
from bpy.types import PropertyGroup

from ..blender import naming
from . import atmospheric_properties
from .atmospheric_properties import AtmosphericSettings
from .bake_properties import BakeSettings
from .look_properties import LookSettings
from .seawater_properties import SeawaterSettings

# Kept importable from here: tests/blender/test_atmospheric.py reads ui.properties.METALS.
METALS = atmospheric_properties.METALS

UP_AXES = (
    ('POS_Z', "+Z", "World +Z is up (Blender's default)", (0.0, 0.0, 1.0)),
    ('NEG_Z', "-Z", "World -Z is up", (0.0, 0.0, -1.0)),
    ('POS_Y', "+Y", "World +Y is up", (0.0, 1.0, 0.0)),
    ('NEG_Y', "-Y", "World -Y is up", (0.0, -1.0, 0.0)),
    ('POS_X', "+X", "World +X is up", (1.0, 0.0, 0.0)),
    ('NEG_X', "-X", "World -X is up", (-1.0, 0.0, 0.0)),
)
UP_VECTORS = {item[0]: item[3] for item in UP_AXES}

_FIELD_LABELS = {
    "curvature_max": ("Max Curvature", "Maximum principal curvature (1/m, convex > 0)"),
    "curvature_gaussian": ("Gaussian Curvature", "Gaussian curvature (1/m²)"),
    "curvature_mean": ("Mean Curvature", "Mean curvature (1/m, convex > 0)"),
    "accessibility": ("Accessibility", "Tangent-sphere radius (m), capped at Max Accessibility"),
    "orientation": ("Orientation", "Normal · up: 1 facing up, -1 facing down"),
    "salt": ("Salt", "Salt concentration (solid noise, 0..1)"),
}
# Stable enum numbers: .blend files store the number of a dynamic enum's choice, and an unset
# choice reads as 0, so 0 is the first field (max curvature).
_FIELD_NUMBERS = {name: i for i, name in enumerate(naming.SCALAR_FIELDS)}
_TENDENCY_BASE = 20
_CURRENT_BASE = 100
_items_cache = {}


def _current_count(settings):
    count = len(settings.currents)
    obj = settings.id_data
    if isinstance(obj, bpy.types.Object) and obj.type == 'MESH' and obj.data is not None:
        for attribute in obj.data.attributes:
            number = naming.current_number(attribute.name)
            if number is not None:
                count = max(count, number)
    return count


def preview_items(settings, context):
    """Fields, then one entry per current, then the six tendencies (attribute names as ids)."""
    count = _current_count(settings)
    items = _items_cache.get(count)
    if items is None:
        items = []
        for name in naming.SCALAR_FIELDS[:5]:
            label, description = _FIELD_LABELS[name]
            items.append((naming.field_attribute(name), label, description, 'NONE', _FIELD_NUMBERS[name]))
        for i in range(1, count + 1):
            items.append((naming.current_attribute(i), f"Current {i}",
                          f"Current tendency F of current {i} (< 0 in still water)", 'NONE',
                          _CURRENT_BASE + i))
        label, description = _FIELD_LABELS["salt"]
        items.append((naming.field_attribute("salt"), label, description, 'NONE', _FIELD_NUMBERS["salt"]))
        for i, name in enumerate(naming.RUST_TYPES):
            items.append((naming.tendency_attribute(name), f"Tendency: {name.capitalize()}",
                          f"Tendency distribution of {name} (seed 000 sect. 4.1, Table 2)", 'NONE',
                          _TENDENCY_BASE + i))
        _items_cache[count] = items  # Blender needs the strings kept alive
    return items


def _preview_changed(settings, context):
    from ..materials import preview
    preview.retarget(settings.id_data)


def _live_preview_changed(settings, context):
    from . import preview_mode
    preview_mode.toggled(settings.id_data)


LIVE_PREVIEW_RUNS = (
    ('SIMULATION', "Simulation", "The model Simulate runs (Seawater or Atmospheric)"),
    ('FIELDS', "Fields", "The fields and tendencies of Compute Fields, on the Corrode Preview heat map"),
)


def _range_changed(settings, context):
    from ..materials import preview
    preview.sync_material(settings.id_data)


class CorrodeCurrent(PropertyGroup):
    """One ocean current: an area light of seed 000 sect. 4.1 (intensity = flow speed)."""

    direction: FloatVectorProperty(
        name="Direction", size=3, subtype='XYZ', default=(1.0, 0.0, 0.0),
        description="World-space direction the water flows to")
    intensity: FloatProperty(
        name="Intensity", default=1.0, min=0.0, soft_max=10.0,
        description="Current speed, the light intensity I_f of seed 000")
    spread: FloatProperty(
        name="Spread", subtype='ANGLE', default=math.radians(15.0), min=0.0,
        max=math.radians(89.9), description="Half-angle of the disk the current comes from")

    arrow: PointerProperty(
        type=bpy.types.Object, name="Arrow", poll=lambda self, obj: obj.type == 'EMPTY',
        description="Empty whose world +Z axis gives the direction (rotate it in the viewport); "
                    "without one, Direction is used")

    def world_direction(self):
        """The direction in force: the arrow's world +Z axis when linked, else Direction."""
        if self.arrow is not None:
            m = self.arrow.matrix_world
            axis = (m[0][2], m[1][2], m[2][2])
            if any(abs(c) > 1e-12 for c in axis):
                return tuple(float(c) for c in axis)
        return tuple(self.direction)

    def to_sim(self):
        return {"direction": self.world_direction(), "intensity": float(self.intensity),
                "spread": math.degrees(self.spread)}


MODELS = (
    ('SEAWATER', "Seawater", "Chang & Shih's L-system model of rust in seawater (seed 000)"),
    ('ATMOSPHERIC', "Atmospheric", "Mérillou et al.'s texel walk of rust in air (seed 001), "
                                   "on the UV map"),
)


class CorrodeObjectSettings(SeawaterSettings, AtmosphericSettings, BakeSettings, LookSettings, PropertyGroup):
    """Everything Corrode keeps on an object: the shared settings here, the models' in the mixins."""

    seed: IntProperty(name="Seed", default=0, min=0, description="Seed of the salt noise and sample jitter")
    up_axis: EnumProperty(name="Up", items=[i[:3] for i in UP_AXES], default='POS_Z',
                          description="World up: orientation is normal · up, gravity points down")
    currents: CollectionProperty(type=CorrodeCurrent, name="Currents")
    active_current: IntProperty(name="Active Current", default=0, min=0)
    salt_scale: FloatProperty(
        name="Salt Scale", default=0.0, min=0.0, subtype='DISTANCE', unit='LENGTH',
        description="Feature size of the salt noise (0: a quarter of the bounding-box diagonal)")
    curvature_radius: FloatProperty(
        name="Curvature Radius", default=0.0, min=0.0, subtype='DISTANCE', unit='LENGTH',
        description="Distance over which curvature is measured (0: per vertex, one ring)")
    max_accessibility: FloatProperty(
        name="Max Accessibility", default=0.0, min=0.0, subtype='DISTANCE', unit='LENGTH',
        description="Cap of the tangent-sphere radius (0: 5% of the bounding-box diagonal)")
    accessibility_rays: IntProperty(name="Accessibility Rays", default=32, min=1, max=4096,
                                    description="Rays per vertex for accessibility")
    current_samples: IntProperty(name="Current Samples", default=16, min=1, max=4096,
                                 description="Samples per vertex and current over the current's disk")
    share_rays: BoolProperty(
        name="Share Rays", default=True,
        description="On dense meshes neighbouring vertices share their rays: two to four times "
                    "faster, the same fields to within their noise. Off: every vertex traces all "
                    "of its rays")
    use_occluders: BoolProperty(
        name="Other Objects Occlude", default=True,
        description="Other visible mesh objects shadow currents and bound accessibility")
    tendency_current: IntProperty(
        name="Tendency Current", default=1, min=1,
        description="Which current the tendencies use (seed 000: the current in force)")

    model: EnumProperty(name="Model", items=MODELS, default='SEAWATER',
                        description="Corrosion model that Simulate runs")

    preview: EnumProperty(name="Preview", items=preview_items, update=_preview_changed,
                          description="Field or tendency shown by the Corrode Preview material")
    preview_min: FloatProperty(name="Min", default=0.0, precision=4, update=_range_changed,
                               description="Value shown dark blue")
    preview_max: FloatProperty(name="Max", default=1.0, precision=4, update=_range_changed,
                               description="Value shown yellow")
    preview_material: PointerProperty(type=bpy.types.Material, name="Preview Material")

    # Live Preview (ui/preview_mode.py): rerun at preview quality as settings change, then in full.
    live_preview: BoolProperty(
        name="Live Preview", default=False, update=_live_preview_changed, options=set(),
        description="Rerun as you change settings: a quick preview-quality run 0.3 s after the last "
                    "change, replaced by the full-quality run once nothing has changed for 1.5 s")
    live_preview_run: EnumProperty(
        name="Run", items=LIVE_PREVIEW_RUNS, default='SIMULATION', update=_live_preview_changed,
        options=set(),
        description="What Live Preview runs")
    preview_added_slot: BoolProperty(default=False, options={'HIDDEN'})
    rust_added_slot: BoolProperty(default=False, options={'HIDDEN'})

    def up_vector(self):
        return UP_VECTORS[self.up_axis]

    def to_sim_kwargs(self):
        """Keyword arguments of corrode.sim.compute_fields for these settings."""
        return {
            "up": self.up_vector(),
            "currents": [c.to_sim() for c in self.currents],
            "salt_scale": self.salt_scale or None,
            "seed": int(self.seed),
            "curvature_radius": self.curvature_radius or None,
            "max_accessibility": self.max_accessibility or None,
            "accessibility_rays": int(self.accessibility_rays),
            "current_samples": int(self.current_samples),
            "share_rays": bool(self.share_rays),
        }


# CorrodeCurrent before the settings that hold a collection of it (registration.py).
classes = (CorrodeCurrent, CorrodeObjectSettings)


def register_properties():
    bpy.types.Object.corrode = PointerProperty(type=CorrodeObjectSettings, name="Corrode")


def unregister_properties():
    del bpy.types.Object.corrode
