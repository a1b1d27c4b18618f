"""The look settings of Object.corrode (corrode.sim.look): the bare steel, the relief, the feature
size and the rust's tone that the Corrode Rust material and the bake draw.

LookSettings is a mixin of CorrodeObjectSettings (properties.py), so each setting is saved in the
.blend as Object.corrode.look_<name>. These are the look's source of truth: a change writes the
object custom properties the material reads (materials.rust.set_look_properties), so the rust
in the viewport follows at once; the bake reads them through materials.rust.object_look.
"""

from bpy.props import EnumProperty, FloatProperty

# (id, label, description); the id is corrode.sim.look's name in capitals.
STEEL_ITEMS = (
    ('WEATHERED', "Weathered", "Exposed, corroded steel: grey and matte"),
    ('MACHINED', "Machined", "Bright machined or ground steel: iron's own reflectance, the smoothest"),
    ('MILL_SCALE', "Mill Scale", "Hot-rolled steel's blue-black oxide skin: rough, half metallic"),
)
# The look's settings (corrode.sim.look.LOOK_DEFAULTS keys) -> Object.corrode property names.
LOOK_SETTING_NAMES = {"steel": "look_steel", "relief": "look_relief", "feature_scale": "look_feature_scale",
                      "tone": "look_tone"}
# Typical sizes at Feature Size 1 (the noise lengths of shaders/source/rust_look.py), for the
# panel's hint of what the factor makes of them.
FEATURE_LENGTHS = (("specks", 0.0014), ("blotches", 0.022))


def _look_changed(settings, context):
    from ..materials import rust

    obj = settings.id_data
    # object_look: the settings given here, and for those never given the ones the material
    # draws now (a file saved before these settings), so one change leaves the others as shown.
    rust.set_look_properties(obj, rust.object_look(obj))
    obj.update_tag()  # the material's Attribute nodes read the properties: redraw with them


def _as_typed(value):
    """A float property's value as typed: RNA keeps floats as float32 (1.4 reads 1.39999998)."""
    return float(f"{value:.7g}")


# Not animatable (options=set()): keyframes are evaluated without update callbacks, so they would
# never reach the material; keyframe the object's corrode_look_* properties instead.
class LookSettings:
    look_steel: EnumProperty(
        name="Bare Steel", items=STEEL_ITEMS, default='WEATHERED', update=_look_changed, options=set(),
        description="The steel where there is no rust yet, or where it shows through")
    look_relief: FloatProperty(
        name="Relief", default=1.0, min=0.0, max=4.0, precision=2, step=10, subtype='FACTOR',
        update=_look_changed, options=set(),
        description="How far the rust stands up and pits dig in: 0 flat, 1 as measured, up to 4 times that "
                    "(height, normal and displacement)")
    look_feature_scale: FloatProperty(
        name="Feature Size", default=1.0, min=0.05, max=20.0, soft_max=5.0, precision=2, step=10,
        update=_look_changed, options=set(),
        description="Multiplies every feature length of the rust (1: as measured: specks 0.3-2 mm, pit "
                    "craters 0.3-3 mm, plates 2-20 mm, blotches 5-30 mm, gradients 10-50 cm)")
    look_tone: FloatProperty(
        name="Rust Tone", default=0.0, min=-1.0, max=1.0, precision=2, step=10, subtype='FACTOR',
        update=_look_changed, options=set(),
        description="Shifts the rust's colour: -1 fresher and orange, 0 as the run made it, +1 older and "
                    "darker brown")

    def look_settings(self):
        """These settings as corrode.sim.look.look_settings keys (steel, relief, feature_scale, tone)."""
        return {"steel": self.look_steel.lower(), "relief": _as_typed(self.look_relief),
                "feature_scale": _as_typed(self.look_feature_scale), "tone": _as_typed(self.look_tone)}

    def assigned_look(self):
        """The look settings given on this object, without the ones never set (files saved before
        them, objects nobody changed)."""
        every = self.look_settings()
        return {key: every[key] for key, name in LOOK_SETTING_NAMES.items() if self.is_property_set(name)}

    def set_look(self, settings):
        """Set the properties that differ from `settings` (look_settings keys); each change
        updates the material."""
        current = self.look_settings()
        for key, value in settings.items():
            if key == "steel":
                if current["steel"] != value:
                    self.look_steel = value.upper()
            elif abs(current[key] - value) > 1e-6:
                setattr(self, LOOK_SETTING_NAMES[key], value)


def preset_id(name):
    """The enum id of a corrode.sim.look.LOOK_PRESETS name ("Fresh rust" -> 'FRESH_RUST')."""
    return "".join(c if c.isalnum() else "_" for c in name.upper())


def _preset_description(settings):
    steel = {item[0]: item[1] for item in STEEL_ITEMS}[settings["steel"].upper()]
    return (f"{steel} steel, relief {settings['relief']:g}, feature size {settings['feature_scale']:g}×, "
            f"tone {settings['tone']:+g}")


_preset_items_cache = []


def preset_items(_self=None, _context=None):
    """Enum items of corrode.sim.look.LOOK_PRESETS: (id, name, what it sets). Empty without the
    native module, so registration works anyway."""
    if not _preset_items_cache:
        try:
            from ..sim.look import LOOK_PRESETS
        except ImportError:
            return []
        for name, settings in LOOK_PRESETS.items():
            _preset_items_cache.append((preset_id(name), name, _preset_description(settings)))
    return _preset_items_cache  # Blender needs the strings kept alive
