"""The bake settings of Object.corrode (corrode.bake -> corrode.sim.bake_maps).

Folder, resolution, margin, file formats, an engine packing preset and the material shown on
the maps; BakeSettings is a mixin
of CorrodeObjectSettings (properties.py), so each setting is saved in the .blend as
Object.corrode.bake_<name>.
"""

from bpy.props import BoolProperty, EnumProperty, IntProperty, StringProperty

BAKE_RESOLUTIONS = tuple((str(r), f"{r}²", f"{r} × {r} texels") for r in (256, 512, 1024, 2048, 4096, 8192))
BAKE_PRESETS = (
    ('NONE', "None", "Only the separate maps"),
    ('GLTF', "glTF", "Also R occlusion, G roughness, B metallic (glTF 2.0 metallicRoughness)"),
    ('UNREAL', "Unreal (ORM)", "Also R ambient occlusion, G roughness, B metallic"),
    ('UNITY', "Unity (Mask Map)", "Also R metallic, G occlusion, B rust mask, A smoothness (HDRP)"),
)
BAKE_MATERIALS = (
    ('RENDER', "Render", "The Corrode Rust material on the maps: Time playback, bump, holes, optional displacement"),
    ('EXPORT', "Export", "A plain Principled BSDF on the maps, the layout glTF and FBX exporters read"),
)
PRESET_NAMES = {'NONE': None, 'GLTF': "gltf", 'UNREAL': "unreal", 'UNITY': "unity"}


class BakeSettings:
    bake_directory: StringProperty(
        name="Folder", subtype='DIR_PATH', default="//corrode_maps/",
        description="Where the maps go ('//' is the .blend file's folder); nothing is written elsewhere")
    bake_resolution: EnumProperty(name="Resolution", items=BAKE_RESOLUTIONS, default='2048',
                                  description="Texels along each side of the maps")
    bake_margin: IntProperty(name="Margin", default=16, min=0, max=256, subtype='PIXEL',
                             description="Padding in texels around UV islands, so mip-maps show no seams")
    bake_exr: BoolProperty(name="OpenEXR", default=True,
                           description="Every layer in one multi-channel EXR, and the PBR set as float EXR")
    bake_png: BoolProperty(name="PNG 16-bit", default=True,
                           description="The PBR set as 16-bit PNG (sRGB base colour, linear data)")
    bake_preset: EnumProperty(name="Packing", items=BAKE_PRESETS, default='NONE',
                              description="Channel packing for a game engine")
    bake_material: EnumProperty(name="Material", items=BAKE_MATERIALS, default='RENDER',
                                description="Which material the object shows on the baked maps")
    bake_use_texel_maps: BoolProperty(
        name="Use Texel Maps", default=True,
        description="After an atmospheric run, bake from its texel maps (pits and holes at their own "
                    "resolution) rather than from the vertex attributes")

    def bake_formats(self):
        return tuple(f for f, on in (("exr", self.bake_exr), ("png", self.bake_png)) if on)

    def to_bake_kwargs(self):
        """Keyword arguments of blender.bake_run.BakeRun.prepare (all but the folder)."""
        return {"resolution": int(self.bake_resolution), "margin": int(self.bake_margin),
                "formats": self.bake_formats(), "preset": PRESET_NAMES[self.bake_preset],
                "use_texel_maps": bool(self.bake_use_texel_maps), "material": self.bake_material}
