"""The atmospheric settings of Object.corrode (corrode.sim.simulate_atmospheric, seed 001).

Years, corrosivity as an ISO 9223 class, a seed 001 Table 3 class, a climate or a custom law,
sheet thickness, start points, uniform or pitting mode, texel resolution, the object's metal in
the galvanic series, partners in contact, k_ext, differential aeration, and how painted scratch
and grease weights scale the start-point probability mirror corrode.sim.simulate_atmospheric;
to_atmospheric_kwargs() turns them into its arguments, while the run reads the UVs, masks and
partners from the scene (blender/atmospheric_run.py). AtmosphericSettings is a mixin of
CorrodeObjectSettings (properties.py), so every property keeps its path Object.corrode.<name>.
"""

import bpy
from bpy.props import BoolProperty, CollectionProperty, EnumProperty, FloatProperty, IntProperty, PointerProperty
from bpy.types import PropertyGroup

from ..blender import naming

# Corrosivity: ISO 9223 categories, seed 001 Table 3's five classes, a climate (ISO 9223
# dose-response) or a custom law w(t) = k t^n. The id maps to the value the API takes.
CORROSIVITIES = (
    ('C1', "C1", "ISO 9223 C1: very low (heated interiors)"),
    ('C2', "C2", "ISO 9223 C2: low (rural, dry)"),
    ('C3', "C3", "ISO 9223 C3: medium (urban, mild coast)"),
    ('C4', "C4", "ISO 9223 C4: high (industrial, coast)"),
    ('C5', "C5", "ISO 9223 C5: very high (industrial humid, salty coast)"),
    ('CX', "CX", "ISO 9223 CX: extreme (offshore, tropical salt spray)"),
    ('VERY_LOW', "Very Low", "Seed 001 Table 3: very low corrosivity"),
    ('LOW', "Low", "Seed 001 Table 3: low corrosivity"),
    ('MEDIUM', "Medium", "Seed 001 Table 3: medium corrosivity"),
    ('HIGH', "High", "Seed 001 Table 3: high corrosivity"),
    ('VERY_HIGH', "Very High", "Seed 001 Table 3: very high corrosivity"),
    ('CLIMATE', "Climate", "From temperature, humidity, SO2 and chloride (ISO 9223 dose-response)"),
    ('CUSTOM', "Custom", "Your own law: k g/m² in the first year, growing as t^n"),
)
_CORROSIVITY_NAMES = {'VERY_LOW': "very low", 'LOW': "low", 'MEDIUM': "medium", 'HIGH': "high",
                      'VERY_HIGH': "very high"}
ATMOSPHERIC_MODES = (
    ('UNIFORM', "Uniform", "General corrosion: the rust spreads over the surface"),
    ('PITTING', "Pitting", "Some texels corrode Pitting Factor times faster and dig pits"),
)
# The galvanic series of seed 001 sect. 3.1, least noble first; corrode.sim.galvanic_series()
# replaces it when the native module loads, so the names are the ones the model knows.
_GALVANIC_FALLBACK = ("magnesium", "zinc", "aluminium", "carbon steel", "cast iron", "lead", "tin",
                      "brass", "copper", "bronze", "stainless steel", "titanium", "gold")
MASK_GROUPS = {'SCRATCH': naming.SCRATCH_GROUP, 'GREASE': naming.GREASE_GROUP}


def _galvanic_series():
    try:
        from ..sim import galvanic_series
        names = tuple(str(n) for n in galvanic_series())
        return names or _GALVANIC_FALLBACK
    except Exception:  # no native module, or an older one without the atmospheric model
        return _GALVANIC_FALLBACK


def _metal_id(name):
    return "".join(c if c.isalnum() else "_" for c in name.upper()).strip("_")


GALVANIC_SERIES = _galvanic_series()
METALS = tuple((_metal_id(name), name.capitalize(), f"{name} (galvanic series position {i + 1})", i)
               for i, name in enumerate(GALVANIC_SERIES))
METAL_NAMES = {item[0]: name for item, name in zip(METALS, GALVANIC_SERIES)}
_DEFAULT_METAL = _metal_id("carbon steel") if "carbon steel" in GALVANIC_SERIES else METALS[0][0]


def _is_partner_candidate(partner, obj):
    return obj.type == 'MESH' and obj != partner.id_data


class CorrodePartner(PropertyGroup):
    """Another object in contact: a galvanic couple (seed 001 sect. 3.1) if it is nobler."""

    object: PointerProperty(
        type=bpy.types.Object, name="Object", poll=_is_partner_candidate,
        description="Mesh in contact with this one; its own Nobility gives its metal")


class AtmosphericSettings:
    """The atmospheric part of Object.corrode (a mixin: to_atmospheric_kwargs() uses the seed of
    CorrodeObjectSettings)."""

    atmospheric_years: FloatProperty(
        name="Years", default=10.0, min=0.01, soft_max=100.0, max=1000.0, precision=1,
        description="Exposure time of the atmospheric model (years)")
    corrosivity: EnumProperty(name="Corrosivity", items=CORROSIVITIES, default='C3',
                              description="How corrosive the air is: the law w(t) = k t^n")
    climate_temperature: FloatProperty(name="Temperature", default=10.0, min=-50.0, max=60.0,
                                       description="Annual mean air temperature (°C)")
    climate_humidity: FloatProperty(name="Humidity", default=75.0, min=0.0, max=100.0,
                                    subtype='PERCENTAGE', description="Annual mean relative humidity (%)")
    climate_so2: FloatProperty(name="SO₂", default=10.0, min=0.0, soft_max=200.0,
                               description="SO₂ deposition rate (mg/(m²·day))")
    climate_chloride: FloatProperty(name="Chloride", default=5.0, min=0.0, soft_max=1500.0,
                                    description="Chloride deposition rate (mg/(m²·day))")
    custom_k: FloatProperty(name="k", default=200.0, min=0.0, soft_max=2000.0,
                            description="Mass lost in the first year (g/m²)")
    custom_n: FloatProperty(name="n", default=0.52, min=0.01, max=2.0, precision=3,
                            description="Time exponent of the law (below 1: the rust slows the attack)")
    thickness: FloatProperty(
        name="Thickness", default=1.2e-3, min=1e-6, soft_max=0.05, subtype='DISTANCE', unit='LENGTH',
        precision=5, step=0.01,
        description="Metal sheet thickness; a texel that loses all of it becomes a hole")
    start_points: IntProperty(name="Start Points", default=5, min=1, soft_max=100, max=100000,
                              description="Where the rust starts (seed 001 sect. 3.1: n0)")
    add_start_points: BoolProperty(
        name="New Start Points", default=True,
        description="Add up to Start Points new starts from time to time (surface-state variation)")
    atmospheric_mode: EnumProperty(name="Mode", items=ATMOSPHERIC_MODES, default='UNIFORM',
                                   description="General corrosion or pitting")
    pitting_factor: FloatProperty(name="Pitting Factor", default=10.0, min=1.0, soft_max=100.0,
                                  description="How much faster pitting texels corrode")
    pit_share: FloatProperty(name="Pit Share", default=0.05, min=0.0, max=1.0, subtype='FACTOR',
                             description="Share of the texels that pit")
    resolution: IntProperty(name="Resolution", default=1024, min=16, soft_max=4096, max=16384,
                            description="Texels along each side of the UV map the walk runs on")
    nobility: EnumProperty(name="Nobility", items=METALS, default=_DEFAULT_METAL,
                           description="This object's metal in the galvanic series (seed 001)")
    partners: CollectionProperty(type=CorrodePartner, name="Partners")
    active_partner: IntProperty(name="Active Partner", default=0, min=0)
    k_ext: FloatProperty(name="k ext", default=50.0, min=1.0, soft_max=500.0,
                         description="Start-point weight on contact and aeration faces (seed 001)")
    contact_tolerance: FloatProperty(
        name="Contact Tolerance", default=0.0, min=0.0, subtype='DISTANCE', unit='LENGTH', precision=5,
        description="Surfaces closer than this touch (0: automatic)")
    max_galvanic_factor: FloatProperty(
        name="Max Galvanic Factor", default=20.0, min=1.0, soft_max=1000.0,
        description="Clamp of the acceleration by the protected/corroded area ratio")
    aeration: BoolProperty(name="Differential Aeration", default=True,
                           description="Faces sheltered unlike their neighbours start rust more often")
    aeration_distance: FloatProperty(
        name="Aeration Distance", default=0.0, min=0.0, subtype='DISTANCE', unit='LENGTH',
        description="How far sheltering geometry counts (0: automatic)")
    scratch_strength: FloatProperty(
        name="Scratch Strength", default=20.0, min=1.0, soft_max=100.0,
        description="k_str where the corrode_scratch weight is 1 (1 + w (strength - 1))")
    grease_factor: FloatProperty(
        name="Grease Factor", default=0.1, min=0.001, max=1.0,
        description="k_gr where the corrode_grease weight is 1 (1 - w (1 - factor))")
    # The texel maps of the last run (blender/map_images.py: naming.MAP_IMAGES for the atmospheric
    # model, SEAWATER_MAP_IMAGES for the seawater one); the pointers are also the images' users,
    # so they are saved with the file.
    maps_loss: PointerProperty(type=bpy.types.Image, name="Loss Map",
                               description="Texel maps: loss (m), hole or thickness, coverage, age")
    maps_oxides: PointerProperty(type=bpy.types.Image, name="Oxide Map",
                                 description="Texel maps: magnetite, hematite, goethite or pit, lepidocrocite or crack")
    maps_surface: PointerProperty(type=bpy.types.Image, name="Surface Map",
                                  description="Texel maps: maghemite, front, through (atmospheric) or "
                                              "blister, deposit, front (seawater)")
    maps_color: PointerProperty(type=bpy.types.Image, name="Colour Map",
                                description="Texel maps: the rust's own colour (seawater)")

    def corrosivity_value(self):
        """The corrosivity argument of simulate_atmospheric for these settings."""
        if self.corrosivity == 'CUSTOM':
            return (float(self.custom_k), float(self.custom_n))
        if self.corrosivity == 'CLIMATE':
            return {"temperature": float(self.climate_temperature),
                    "humidity": float(self.climate_humidity),
                    "so2": float(self.climate_so2), "chloride": float(self.climate_chloride)}
        return _CORROSIVITY_NAMES.get(self.corrosivity, self.corrosivity)

    def nobility_name(self):
        return METAL_NAMES[self.nobility]

    def to_atmospheric_kwargs(self):
        """Keyword arguments of corrode.sim.simulate_atmospheric for these settings, without the
        geometry (UVs, masks, partners, occluders), which the run reads from the scene."""
        return {
            "years": float(self.atmospheric_years),
            "corrosivity": self.corrosivity_value(),
            "thickness": float(self.thickness),
            "start_points": int(self.start_points),
            "add_start_points": bool(self.add_start_points),
            "mode": self.atmospheric_mode.lower(),
            "pitting_factor": float(self.pitting_factor),
            "pit_share": float(self.pit_share),
            "resolution": int(self.resolution),
            "nobility": self.nobility_name(),
            "k_ext": float(self.k_ext),
            "contact_tolerance": self.contact_tolerance or None,
            "max_galvanic_factor": float(self.max_galvanic_factor),
            "aeration": bool(self.aeration),
            "aeration_distance": self.aeration_distance or None,
            "seed": int(self.seed),
        }

    def partner_objects(self):
        """Distinct partner objects, in list order, without empty slots or this object."""
        seen, out = set(), []
        for partner in self.partners:
            obj = partner.object
            if obj is not None and obj != self.id_data and obj.name not in seen:
                seen.add(obj.name)
                out.append(obj)
        return out


# Registered before CorrodeObjectSettings, which holds a collection of it.
classes = (CorrodePartner,)
