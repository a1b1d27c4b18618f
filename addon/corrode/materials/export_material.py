"""The engine-ready "Corrode Rust <object> Export" material: the baked maps wired straight into a
Principled BSDF, the layout glTF and FBX exporters read (they do not look inside node groups or
through the Time mixing of the render material in rust.py):

    (render UV map) Image Texture base_color ------------------------> Principled Base Color
           -> Image Texture metallic_roughness (glTF preset) -> Separate RGB: G Roughness, B Metallic
              (or roughness and metallic images of their own)
           -> Image Texture normal -> Normal Map (tangent, UV map) -> Normal
           -> Image Texture opacity ------------------------------> Alpha
    Principled -> Material Output

One per object, rebuilt in place (never duplicated); images shared with the render material.
The textures read the render-active UV map implicitly: an explicit UV Map node makes Blender
3.4's glTF exporter look the map up through the mesh's own (here empty) material list.
"""

import bpy

from . import rust

EXPORT_SUFFIX = " Export"
MARKER = "corrode_rust_export"  # custom property: the object the material belongs to


def export_material_name(obj):
    return rust.baked_material_name(obj) + EXPORT_SUFFIX


def find_export_material(obj):
    for material in bpy.data.materials:
        if material.get(MARKER) == obj.name:
            return material
    return None


def _image_node(tree, kind, path, location):
    node = tree.nodes.new("ShaderNodeTexImage")
    node.name = node.label = f"Corrode {kind}"
    node.image = rust.load_map_image(path, rust._colorspace_for(kind, path))
    node.extension = 'EXTEND'
    node.location = location
    return node


def ensure_export_material(obj, maps):
    """Build (or rebuild) the object's export material on the baked `maps` ({kind: path})."""
    material = find_export_material(obj)
    if material is None:
        material = bpy.data.materials.new(export_material_name(obj))
    material[MARKER] = obj.name
    material.use_nodes = True
    tree = material.node_tree
    tree.nodes.clear()
    principled = tree.nodes.new("ShaderNodeBsdfPrincipled")
    principled.location = (0, 0)
    output = tree.nodes.new("ShaderNodeOutputMaterial")
    output.location = (350, 0)
    tree.links.new(principled.outputs[0], output.inputs["Surface"])
    inputs = principled.inputs
    if maps.get("base_color"):
        node = _image_node(tree, "base_color", maps["base_color"], (-550, 400))
        tree.links.new(node.outputs["Color"], inputs["Base Color"])
    packed = maps.get("gltf")
    if packed:
        node = _image_node(tree, "metallic_roughness", packed, (-550, 100))
        split = tree.nodes.new("ShaderNodeSeparateColor" if hasattr(bpy.types, "ShaderNodeSeparateColor")
                               else "ShaderNodeSeparateRGB")
        split.location = (-250, 100)
        tree.links.new(node.outputs["Color"], split.inputs[0])
        tree.links.new(split.outputs[1], inputs["Roughness"])  # G
        tree.links.new(split.outputs[2], inputs["Metallic"])   # B
    else:
        for i, kind in enumerate(("roughness", "metallic")):
            if maps.get(kind):
                node = _image_node(tree, kind, maps[kind], (-550, 150 - 250 * i))
                tree.links.new(node.outputs["Color"], inputs[kind.capitalize()])
    if maps.get("normal"):
        node = _image_node(tree, "normal", maps["normal"], (-550, -400))
        normal_map = tree.nodes.new("ShaderNodeNormalMap")
        normal_map.space = 'TANGENT'
        normal_map.location = (-250, -400)
        tree.links.new(node.outputs["Color"], normal_map.inputs["Color"])
        tree.links.new(normal_map.outputs["Normal"], inputs["Normal"])
    if maps.get("opacity"):
        node = _image_node(tree, "opacity", maps["opacity"], (-550, -700))
        tree.links.new(node.outputs["Color"], inputs["Alpha"])
        rust._blend_settings(material)
    return material


def show_export(obj, maps):
    material = ensure_export_material(obj, maps)
    rust._assign(obj, material)
    return material
