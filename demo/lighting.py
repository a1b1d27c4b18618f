"""Image-based lighting and render settings shared by the demo renders, so rust is judged under a
real sky rather than a flat grey world.

The HDRIs come from scripts/fetch-hdri.sh (Poly Haven, CC0). From a demo script:

    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import lighting
    lighting.use_hdri(scene, "/path/to/city.exr", strength=1.25, rotation_deg=90.0)
    lighting.render_settings(scene, samples=64, resolution=(960, 600))

Works on Blender 3.4 and 4.x.
"""

import math
import os

import bpy


def use_hdri(scene, path, strength=1.0, rotation_deg=0.0):
    """Lights `scene` with the equirectangular EXR at `path`, in a World of its own (so other
    scenes sharing the old one are left alone). `rotation_deg` turns the environment about +Z
    (counter-clockwise seen from above); returns the World."""
    image = bpy.data.images.load(os.path.abspath(path), check_existing=True)
    world = bpy.data.worlds.new("HDRI " + os.path.splitext(os.path.basename(path))[0])
    world.use_nodes = True
    nodes, links = world.node_tree.nodes, world.node_tree.links
    nodes.clear()

    coords = nodes.new("ShaderNodeTexCoord")
    mapping = nodes.new("ShaderNodeMapping")
    mapping.vector_type = "TEXTURE"  # inverse of POINT: a positive angle turns the sky, not the lookup
    mapping.inputs["Rotation"].default_value = (0.0, 0.0, math.radians(rotation_deg))
    env = nodes.new("ShaderNodeTexEnvironment")
    env.image = image
    # The files are DWA-compressed (lossy), which leaves negative pixels, down to -3900 around the
    # sun; unclamped they show as a black dot in mirror reflections and darken diffuse lighting.
    clamp = nodes.new("ShaderNodeVectorMath")
    clamp.operation = "MAXIMUM"
    clamp.inputs[1].default_value = (0.0, 0.0, 0.0)
    background = nodes.new("ShaderNodeBackground")
    background.inputs["Strength"].default_value = strength
    output = nodes.new("ShaderNodeOutputWorld")

    links.new(coords.outputs["Generated"], mapping.inputs["Vector"])
    links.new(mapping.outputs["Vector"], env.inputs["Vector"])
    links.new(env.outputs["Color"], clamp.inputs[0])
    links.new(clamp.outputs["Vector"], background.inputs["Color"])
    links.new(background.outputs["Background"], output.inputs["Surface"])
    for i, node in enumerate((coords, mapping, env, clamp, background, output)):
        node.location = (i * 220 - 600, 0)
    scene.world = world
    return world


def _set_first(settings, attr, choices):
    """Sets the first of `choices` that the enum accepts: its items depend on the colour
    management config (AgX only exists from 4.0), and bpy lists no items for such enums."""
    for choice in choices:
        try:
            setattr(settings, attr, choice)
            return choice
        except TypeError:
            continue
    return getattr(settings, attr)


def render_settings(scene, samples=64, resolution=(960, 600), contrast=None):
    """Cycles on the CPU without denoising (Debian's Blender has no OpenImageDenoise), PNG out,
    AgX where it exists else Filmic. `contrast` names a look such as "Medium High Contrast";
    None keeps the neutral look, best for judging colour."""
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = samples
    scene.cycles.use_denoising = False
    for layer in scene.view_layers:
        layer.cycles.use_denoising = False
    scene.render.resolution_x, scene.render.resolution_y = resolution
    scene.render.resolution_percentage = 100
    scene.render.image_settings.file_format = "PNG"

    view = scene.view_settings
    transform = _set_first(view, "view_transform", ("AgX", "Filmic"))
    # Looks are per transform; 4.x names them "<transform> - <look>", 3.4 plainly.
    looks = [f"{transform} - {contrast}", contrast] if contrast else []
    _set_first(view, "look", looks + ["None"])
    view.exposure = 0.0
    view.gamma = 1.0


def add_sun(scene, elevation_deg=35.0, azimuth_deg=-40.0, strength=2.5, angle_deg=1.5):
    """A sun lamp skimming the scene at `elevation_deg` above the horizon: a harder key than the
    sky alone, so the rust's relief casts its small shadows. Returns the lamp object."""
    sun = bpy.data.lights.new("Key Sun", 'SUN')
    sun.energy = strength
    sun.angle = math.radians(angle_deg)
    obj = bpy.data.objects.new("Key Sun", sun)
    obj.rotation_euler = (math.radians(90.0 - elevation_deg), 0.0, math.radians(azimuth_deg))
    scene.collection.objects.link(obj)
    return obj
