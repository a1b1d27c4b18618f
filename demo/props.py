"""What the demo scenes stand on and are seen through: ground, concrete and stainless materials,
cameras. bpy only; used by make_scene.py and make_atmospheric_scene.py."""

import bpy
from mathutils import Vector


def _principled(name, color, roughness, metallic=0.0):
    material = bpy.data.materials.new(name)
    material.use_nodes = True
    bsdf = material.node_tree.nodes["Principled BSDF"]
    bsdf.inputs["Base Color"].default_value = (*color, 1.0)
    bsdf.inputs["Roughness"].default_value = roughness
    bsdf.inputs["Metallic"].default_value = metallic
    return material, bsdf


def concrete(name="Concrete"):
    """Grey concrete: mottled at centimetres, grainy at millimetres (object coordinates in metres)."""
    material, bsdf = _principled(name, (0.25, 0.24, 0.23), 0.9)
    nodes, links = material.node_tree.nodes, material.node_tree.links
    coordinates = nodes.new("ShaderNodeTexCoord")
    mottle = nodes.new("ShaderNodeTexNoise")
    mottle.inputs["Scale"].default_value = 12.0
    mottle.inputs["Detail"].default_value = 4.0
    grain = nodes.new("ShaderNodeTexNoise")
    grain.inputs["Scale"].default_value = 900.0
    grain.inputs["Detail"].default_value = 2.0
    ramp = nodes.new("ShaderNodeValToRGB")
    ramp.color_ramp.elements[0].color = (0.11, 0.105, 0.10, 1.0)
    ramp.color_ramp.elements[1].color = (0.26, 0.25, 0.235, 1.0)
    mix = nodes.new("ShaderNodeMath")
    mix.operation = 'MULTIPLY_ADD'
    mix.inputs[1].default_value = 0.35
    bump = nodes.new("ShaderNodeBump")
    bump.inputs["Distance"].default_value = 0.002
    bump.inputs["Strength"].default_value = 0.4
    for noise in (mottle, grain):
        links.new(coordinates.outputs["Object"], noise.inputs["Vector"])
    links.new(grain.outputs["Fac"], mix.inputs[0])
    links.new(mottle.outputs["Fac"], mix.inputs[2])
    links.new(mix.outputs["Value"], ramp.inputs["Fac"])
    links.new(ramp.outputs["Color"], bsdf.inputs["Base Color"])
    links.new(grain.outputs["Fac"], bump.inputs["Height"])
    links.new(bump.outputs["Normal"], bsdf.inputs["Normal"])
    return material


def stainless():
    """Brushed stainless steel: bright, a little rough."""
    material, _ = _principled("Stainless Steel", (0.56, 0.55, 0.54), 0.38, metallic=1.0)
    return material


def assign(obj, material):
    obj.data.materials.clear()
    obj.data.materials.append(material)


def ground(name, location, size=2.0):
    """A square concrete slab's top at z = location.z."""
    mesh = bpy.data.meshes.new(name)
    h = size / 2
    mesh.from_pydata([(-h, -h, 0), (h, -h, 0), (h, h, 0), (-h, h, 0)], [], [(0, 1, 2, 3)])
    obj = bpy.data.objects.new(name, mesh)
    obj.location = location
    bpy.context.scene.collection.objects.link(obj)
    assign(obj, bpy.data.materials.get("Ground Concrete") or concrete("Ground Concrete"))
    return obj


def camera(name, location, target, lens):
    data = bpy.data.cameras.new(name)
    data.lens = lens
    data.clip_start = 0.002
    obj = bpy.data.objects.new(name, data)
    obj.location = location
    obj.rotation_euler = (Vector(target) - Vector(location)).to_track_quat('-Z', 'Y').to_euler()
    bpy.context.scene.collection.objects.link(obj)
    return obj
