"""The "Corrode Rust" materials: a run's look in a render, from the attributes or from baked maps.

From the attributes: one material, "Corrode Rust", shared by every rusted object (show):

    Object coordinates x corrode_metres_per_unit (the position in metres), the attributes
      rust_color (+ alpha = coverage), rust_front, rust_thickness, rust_loss, rust_hole, rust_pit,
      rust_crack, rust_blister, rust_deposit, the onset from rust_age (Corrode Rust Time), the
      object's look properties (corrode_look_*, corrode_steel_*)
        -> Corrode Rust Look (shaders/rust_look.json: the look of docs/look.md, with Time)
        -> Corrode Rust Surface (shaders/rust_surface.json) -> Material Output Surface, Displacement
           (Cycles; EEVEE's own output takes the look without its relief, see _eevee_output)

From baked maps: one material per object, "Corrode Rust <object>" (show_baked): Image Texture
nodes on the render UV map (base_color, roughness, metallic, normal through a tangent-space Normal
Map node, height, opacity, age) into Corrode Rust Reveal (shaders/rust_reveal.json: the maps at
Time) and the same Corrode Rust Surface.

Both have a Time input: on the "Corrode Rust Look" node (from the attributes) or the "Corrode Rust
Reveal" node (baked); time_socket(material) gives it. Building again rebuilds the material in
place (never duplicated), the groups only when their definition changed
(node_builder.build_named_group), and keeps the values typed into the group nodes' unlinked inputs
(Time, Displacement, ...) and the keyframes on them, so a rerun does not undo an artist's settings.
Showing a material sets the object's slots to an object-level link, as the Corrode Preview does,
so the mesh's own materials come back when it is hidden.

What is per object (the run's end, whether its age counts back, the layer's growth, the scale to
metres, the look's settings) are object custom properties the runs and show() set
(set_run_properties, set_look_properties), read by Attribute nodes of type OBJECT, so one material
serves objects of any size, either model and any look. The look's settings come from the Look
panel (Object.corrode.look_*, ui/look_properties.py), whose every change rewrites them at once.
docs/material.md has the whole story.
"""

import json
import math
import os

import numpy as np

import bpy

from . import node_builder
from ..blender import naming

GROUP_DEFINITIONS = ("rust_look", "rust_time", "rust_surface")
BAKED_GROUP_DEFINITIONS = ("rust_time", "rust_reveal", "rust_surface")
MATERIAL_NAME = "Corrode Rust"
BAKED_MATERIAL_PREFIX = "Corrode Rust "
MATERIAL_VERSION = 3

LOOK_NODE = "Corrode Rust Look"
TIME_NODE = "Corrode Rust Time"
REVEAL_NODE = "Corrode Rust Reveal"
GROUP_NODE = "Corrode Rust Surface"
OUTPUT_NODE = "Corrode Output"
# The material from attributes gives EEVEE an output of its own, the look without its relief.
EEVEE_GROUP_NODE = "Corrode Rust Surface EEVEE"
EEVEE_OUTPUT_NODE = "Corrode Output EEVEE"

TIME_END_PROPERTY = "corrode_time_end"                # iterations (seawater) or years (atmospheric)
AGE_COUNTS_BACK_PROPERTY = "corrode_age_counts_back"  # 1: rust_age is the time since corrosion
METRES_PROPERTY = "corrode_metres_per_unit"           # object units to metres: the look's lengths
GROWTH_PROPERTY = "corrode_growth_exponent"           # the layer grows as age^n
# The look's settings (corrode.sim.look), per object.
LOOK_PROPERTIES = {"relief": "corrode_look_relief", "feature_scale": "corrode_look_feature_scale",
                   "tone": "corrode_look_tone"}
STEEL_COLOR_PROPERTY = "corrode_steel_color"
STEEL_ROUGHNESS_PROPERTY = "corrode_steel_roughness"
STEEL_METALLIC_PROPERTY = "corrode_steel_metallic"
STEEL_PROPERTY = "corrode_steel"                      # the condition's name, for the panel and the bake

# (attribute (GEOMETRY), node name, output socket, group node, group input).
GEOMETRY_ATTRIBUTES = (
    (naming.COLOR_ATTRIBUTE, "Corrode Color", "Color", LOOK_NODE, "Rust Color"),
    (naming.COLOR_ATTRIBUTE, "Corrode Color", "Alpha", TIME_NODE, "Coverage"),
    ("rust_front", "Corrode Front", "Fac|Factor", LOOK_NODE, "Front"),
    ("rust_thickness", "Corrode Thickness", "Fac|Factor", LOOK_NODE, "Thickness"),
    ("rust_loss", "Corrode Loss", "Fac|Factor", LOOK_NODE, "Loss"),
    ("rust_hole", "Corrode Hole", "Fac|Factor", LOOK_NODE, "Through"),
    ("rust_pit", "Corrode Pit", "Fac|Factor", LOOK_NODE, "Pit"),
    ("rust_crack", "Corrode Crack", "Fac|Factor", LOOK_NODE, "Crack"),
    ("rust_blister", "Corrode Blister", "Fac|Factor", LOOK_NODE, "Blister"),
    ("rust_deposit", "Corrode Deposit", "Fac|Factor", LOOK_NODE, "Deposit"),
    ("rust_age", "Corrode Age", "Fac|Factor", TIME_NODE, "Age"),
)
# (object custom property, Attribute (OBJECT) node name, output, [(group node, group input)]).
OBJECT_ATTRIBUTES = (
    (TIME_END_PROPERTY, "Corrode Time End", "Fac|Factor", ((TIME_NODE, "End"), (LOOK_NODE, "End"))),
    (AGE_COUNTS_BACK_PROPERTY, "Corrode Age Counts Back", "Fac|Factor", ((TIME_NODE, "Age Counts Back"),)),
    (GROWTH_PROPERTY, "Corrode Growth", "Fac|Factor", ((LOOK_NODE, "Growth Exponent"),)),
    (LOOK_PROPERTIES["relief"], "Corrode Relief", "Fac|Factor", ((LOOK_NODE, "Relief"),)),
    (LOOK_PROPERTIES["feature_scale"], "Corrode Feature Scale", "Fac|Factor", ((LOOK_NODE, "Feature Scale"),)),
    (LOOK_PROPERTIES["tone"], "Corrode Tone", "Fac|Factor", ((LOOK_NODE, "Tone"),)),
    (STEEL_COLOR_PROPERTY, "Corrode Steel Color", "Color", ((LOOK_NODE, "Steel Color"),)),
    (STEEL_ROUGHNESS_PROPERTY, "Corrode Steel Roughness", "Fac|Factor", ((LOOK_NODE, "Steel Roughness"),)),
    (STEEL_METALLIC_PROPERTY, "Corrode Steel Metallic", "Fac|Factor", ((LOOK_NODE, "Steel Metallic"),)),
)
BAKED_OBJECT_ATTRIBUTES = (
    (TIME_END_PROPERTY, "Corrode Time End", "Fac|Factor", ((TIME_NODE, "End"), (REVEAL_NODE, "End"))),
    (AGE_COUNTS_BACK_PROPERTY, "Corrode Age Counts Back", "Fac|Factor", ((TIME_NODE, "Age Counts Back"),)),
    (STEEL_COLOR_PROPERTY, "Corrode Steel Color", "Color", ((REVEAL_NODE, "Steel Color"),)),
    (STEEL_ROUGHNESS_PROPERTY, "Corrode Steel Roughness", "Fac|Factor", ((REVEAL_NODE, "Steel Roughness"),)),
    (STEEL_METALLIC_PROPERTY, "Corrode Steel Metallic", "Fac|Factor", ((REVEAL_NODE, "Steel Metallic"),)),
)


# --- what a run writes for the material ----------------------------------------------------------

def metres_per_unit(obj):
    """Object units to metres: the object's mean scale (the runs work in world metres)."""
    scale = obj.matrix_world.to_scale()
    value = (abs(scale.x) * abs(scale.y) * abs(scale.z)) ** (1.0 / 3.0)
    return float(value) if value > 0 and math.isfinite(value) else 1.0


def write_color(mesh, rgb, age):
    """rust_color (POINT FLOAT_COLOR, linear RGB: the rust's own colour) with alpha = coverage:
    1 where age >= 0, else 0."""
    from ..blender import mesh_io

    mesh_io.write_point_colors(mesh, naming.COLOR_ATTRIBUTE, rgb)
    rgba = mesh_io.read_point_colors(mesh, naming.COLOR_ATTRIBUTE)
    rgba[:, 3] = (np.asarray(age).reshape(-1) >= 0).astype(np.float32)
    mesh.attributes[naming.COLOR_ATTRIBUTE].data.foreach_set("color", rgba.reshape(-1))
    mesh.update()


def object_look(obj):
    """The look's settings of `obj` (corrode.sim.look.look_settings keys): Object.corrode's look_*
    settings where they were given, else the object's look properties (a file saved before those
    settings), else corrode.sim.look.LOOK_DEFAULTS."""
    from ..sim import look

    settings = dict(look.LOOK_DEFAULTS)
    settings.update(_property_look(obj))
    settings.update(obj.corrode.assigned_look())
    return settings


def _property_look(obj):
    """The look settings held in the object's custom properties (those it has)."""
    from ..sim import look

    settings = {key: float(obj[prop]) for key, prop in LOOK_PROPERTIES.items() if prop in obj}
    if obj.get(STEEL_PROPERTY) in look.STEEL_CONDITIONS:
        settings["steel"] = obj[STEEL_PROPERTY]
    return settings


def set_look_properties(obj, settings):
    """The object properties the material reads for the look (settings: look_settings keys);
    Object.corrode's look_* settings follow, so the panel shows what the material draws."""
    from ..sim import look

    settings = look.look_settings(settings)
    for key, prop in LOOK_PROPERTIES.items():
        obj[prop] = float(settings[key])
    color, roughness, metallic = look.steel_appearance(settings["steel"])
    obj[STEEL_PROPERTY] = settings["steel"]
    obj[STEEL_COLOR_PROPERTY] = list(color)
    obj[STEEL_ROUGHNESS_PROPERTY] = roughness
    obj[STEEL_METALLIC_PROPERTY] = metallic
    obj.corrode.set_look(settings)


def _ensure_object_properties(obj):
    if METRES_PROPERTY not in obj:
        obj[METRES_PROPERTY] = metres_per_unit(obj)
    if GROWTH_PROPERTY not in obj:
        obj[GROWTH_PROPERTY] = 0.5
    if STEEL_COLOR_PROPERTY not in obj or any(prop not in obj for prop in LOOK_PROPERTIES.values()):
        set_look_properties(obj, object_look(obj))


def set_run_properties(obj, end, age_counts_back, growth_exponent=0.5):
    """The object custom properties the material reads; a rerun replaces them."""
    obj[TIME_END_PROPERTY] = float(end)
    obj[AGE_COUNTS_BACK_PROPERTY] = 1.0 if age_counts_back else 0.0
    obj[GROWTH_PROPERTY] = float(growth_exponent)
    obj[METRES_PROPERTY] = metres_per_unit(obj)
    set_look_properties(obj, object_look(obj))


# --- building ----------------------------------------------------------------------------------------

def ensure_groups(definitions=GROUP_DEFINITIONS):
    """The node groups of `definitions` (default: all three), built or rebuilt when their
    definition changed; {definition: group}. Only groups a material uses are built: a group
    nobody uses would be dropped from the saved file."""
    return {name: node_builder.build_named_group(name) for name in definitions}


def _socket(node, spec, outputs=False):
    return node_builder.find_socket(node.outputs if outputs else node.inputs, spec, node.name)


def _link(tree, source, output, target, input_):
    tree.links.new(_socket(source, output, True), _socket(target, input_))


def _saved_inputs(tree):
    """(node, socket) -> value of the unlinked inputs of the Corrode group nodes."""
    saved = {}
    if tree is None:
        return saved
    for node in tree.nodes:
        if node.bl_idname != "ShaderNodeGroup" or not node.name.startswith("Corrode"):
            continue
        for socket in node.inputs:
            if not socket.is_linked and hasattr(socket, "default_value"):
                value = socket.default_value
                saved[(node.name, socket.name)] = tuple(value) if hasattr(value, "__len__") else value
    return saved


def _restore(material, saved):
    _restore_animation(material, saved["animation"])
    tree = material.node_tree
    for (node_name, socket_name), value in saved["inputs"].items():
        node = tree.nodes.get(node_name)
        socket = node.inputs.get(socket_name) if node is not None else None
        if socket is not None and not socket.is_linked:
            try:
                socket.default_value = value
            except (TypeError, ValueError):
                pass


def _group_node(tree, name, group, location, width=220):
    node = tree.nodes.new("ShaderNodeGroup")
    node.name = node.label = name
    node.node_tree = group
    node.location = location
    node.width = width
    return node


def _blend_settings(material):
    """See-through holes in EEVEE too (Cycles honours Principled Alpha as it is)."""
    if hasattr(material, "surface_render_method"):
        material.surface_render_method = 'DITHERED'
    elif hasattr(material, "blend_method"):
        material.blend_method = 'HASHED'
    if hasattr(material, "shadow_method"):
        material.shadow_method = 'HASHED'


def _remember(material):
    """The group nodes' typed values of an existing material of the current layout. Called before
    the groups are rebuilt: rebuilding a group's interface resets the sockets of its nodes."""
    if material is None or material.node_tree is None or \
            material.get("corrode_material_version") != MATERIAL_VERSION:
        return {"inputs": {}, "animation": []}
    return {"inputs": _saved_inputs(material.node_tree), "animation": _remember_animation(material)}


_KEY_FIELDS = ("co", "interpolation", "easing", "handle_left", "handle_right", "handle_left_type",
               "handle_right_type")


def _plain(value):
    return value if isinstance(value, (str, int, float)) else tuple(value)


def _remember_animation(material):
    """The keyframes on the Corrode group nodes' inputs (removing a node removes its F-curves)."""
    tree = material.node_tree if material is not None else None
    action = tree.animation_data.action if tree is not None and tree.animation_data else None
    if action is None:
        return []
    curves = []
    for curve in action.fcurves:
        if curve.data_path.startswith('nodes["Corrode'):
            keys = [{f: _plain(getattr(k, f)) for f in _KEY_FIELDS} for k in curve.keyframe_points]
            curves.append((curve.data_path, curve.array_index, curve.group.name if curve.group else "",
                           curve.extrapolation, keys))
    return curves


def _restore_animation(material, curves):
    if not curves:
        return
    tree = material.node_tree
    if tree.animation_data is None:
        tree.animation_data_create()
    action = tree.animation_data.action
    if action is None:
        action = tree.animation_data.action = bpy.data.actions.new(tree.name + "Action")
    for data_path, index, group, extrapolation, keys in curves:
        try:
            tree.path_resolve(data_path)
        except ValueError:
            continue  # that input is gone
        curve = action.fcurves.find(data_path, index=index)
        if curve is None:
            curve = action.fcurves.new(data_path, index=index, action_group=group)
        curve.keyframe_points.clear()
        curve.keyframe_points.add(len(keys))
        for point, key in zip(curve.keyframe_points, keys):
            for field in _KEY_FIELDS:
                setattr(point, field, key[field])
        curve.extrapolation = extrapolation
        curve.update()


def _prepare_tree(material):
    """Clear the material's tree for a rebuild."""
    material.use_nodes = True
    tree = material.node_tree
    tree.nodes.clear()
    material["corrode_material_version"] = MATERIAL_VERSION
    _blend_settings(material)
    return tree


def _surface_and_output(tree, groups, location_x):
    surface = _group_node(tree, GROUP_NODE, groups["rust_surface"], (location_x, 0))
    output = tree.nodes.new("ShaderNodeOutputMaterial")
    output.name = OUTPUT_NODE
    output.location = (location_x + 300, 0)
    _link(tree, surface, "Shader", output, "Surface")
    _link(tree, surface, "Displacement", output, "Displacement")
    return surface, output


def _eevee_output(tree, groups, look, geometry, output):
    """EEVEE draws the look without its relief: its Bump node compiles the height's whole graph
    three times over, and with the look's noise loops that shader takes many minutes to compile on
    LLVM-based OpenGL (Mesa's llvmpipe); without the height it compiles in seconds. Cycles keeps
    the output with the relief; the baked maps' normal map gives EEVEE the relief too."""
    output.target = 'CYCLES'
    surface = _group_node(tree, EEVEE_GROUP_NODE, groups["rust_surface"], (150, -500))
    eevee = tree.nodes.new("ShaderNodeOutputMaterial")
    eevee.name = EEVEE_OUTPUT_NODE
    eevee.target = 'EEVEE'
    eevee.location = (450, -500)
    for name in ("Base Color", "Roughness", "Metallic", "Specular", "Alpha"):
        _link(tree, look, name, surface, name)
    _link(tree, geometry, "Normal", surface, "Normal")
    _link(tree, surface, "Shader", eevee, "Surface")


def find_material():
    for material in bpy.data.materials:
        if material.get("corrode_rust"):
            return material
    return None


def _object_attribute_nodes(tree, table, location):
    """Attribute (OBJECT) nodes of `table` linked into their group inputs."""
    x, y = location
    for i, (prop, node_name, output, targets) in enumerate(table):
        node = tree.nodes.new("ShaderNodeAttribute")
        node.name = node.label = node_name
        node.attribute_type = 'OBJECT'
        node.attribute_name = prop
        node.location = (x, y - 130 * i)
        for group_name, group_input in targets:
            _link(tree, node, output, tree.nodes[group_name], group_input)


def ensure_material():
    """The Corrode Rust material from attributes, created or rebuilt in place (never duplicated)."""
    material = find_material()
    saved = _remember(material)
    groups = ensure_groups()
    if material is None:
        material = bpy.data.materials.new(MATERIAL_NAME)
        material["corrode_rust"] = True
    tree = _prepare_tree(material)
    look = _group_node(tree, LOOK_NODE, groups["rust_look"], (-350, 250))
    time_node = _group_node(tree, TIME_NODE, groups["rust_time"], (-700, -700))
    _link(tree, time_node, "Onset", look, "Onset")
    surface, _ = _surface_and_output(tree, groups, 150)
    for name in ("Base Color", "Roughness", "Metallic", "Specular", "Height", "Alpha"):
        _link(tree, look, name, surface, name)
    geometry = tree.nodes.new("ShaderNodeNewGeometry")
    geometry.name = "Corrode Geometry"
    geometry.location = (-50, -450)
    _link(tree, geometry, "Normal", surface, "Normal")
    _eevee_output(tree, groups, look, geometry, tree.nodes[OUTPUT_NODE])
    # The position in metres: Object coordinates (what the native baker reads too) x the scale.
    coordinates = tree.nodes.new("ShaderNodeTexCoord")
    coordinates.name = "Corrode Coordinates"
    coordinates.location = (-1100, 700)
    metres = tree.nodes.new("ShaderNodeAttribute")
    metres.name = metres.label = "Corrode Metres Per Unit"
    metres.attribute_type = 'OBJECT'
    metres.attribute_name = METRES_PROPERTY
    metres.location = (-1100, 500)
    position = tree.nodes.new("ShaderNodeVectorMath")
    position.name = position.label = "Corrode Position"
    position.operation = 'SCALE'
    position.location = (-850, 650)
    _link(tree, coordinates, "Object", position, "Vector")
    _link(tree, metres, "Fac|Factor", position, "Scale")
    _link(tree, position, "Vector", look, "Position")

    attributes = {}
    for attribute_name, node_name, output, group_name, group_input in GEOMETRY_ATTRIBUTES:
        node = attributes.get(node_name)
        if node is None:
            node = tree.nodes.new("ShaderNodeAttribute")
            node.name = node.label = node_name
            node.attribute_name = attribute_name
            if hasattr(node, "attribute_type"):
                node.attribute_type = 'GEOMETRY'
            node.location = (-1100, 300 - 130 * len(attributes))
            attributes[node_name] = node
        _link(tree, node, output, tree.nodes[group_name], group_input)
    _object_attribute_nodes(tree, OBJECT_ATTRIBUTES, (-1400, 300))
    _restore(material, saved)
    return material


def _assign(obj, material, added_flag="rust_added_slot"):
    if len(obj.material_slots) == 0:
        obj.data.materials.append(None)
        setattr(obj.corrode, added_flag, True)
    for slot in obj.material_slots:
        slot.link = 'OBJECT'
        slot.material = material
    obj.data.update()


def show(obj):
    """Build the material and show it on every material slot of the object."""
    material = ensure_material()
    _ensure_object_properties(obj)  # rusted before the properties existed
    _assign(obj, material)
    return material


# --- baked maps --------------------------------------------------------------------------------------

BAKED_KINDS = ("base_color", "roughness", "metallic", "normal", "height", "opacity", "age")
_NON_COLOR = ("Non-Color",)
_LINEAR = ("Linear Rec.709", "Linear", "Non-Color")
_SRGB = ("sRGB",)


def baked_material_name(obj):
    return BAKED_MATERIAL_PREFIX + obj.name


def find_baked_material(obj):
    name = baked_material_name(obj)
    material = bpy.data.materials.get(name)
    if material is not None and material.get("corrode_rust_baked") is not None:
        return material
    for material in bpy.data.materials:
        if material.get("corrode_rust_baked") == obj.name:
            return material
    return None


def _colorspace_names():
    prop = bpy.types.ColorManagedInputColorspaceSettings.bl_rna.properties["name"]
    return set(prop.enum_items.keys())


def _set_colorspace(image, candidates):
    available = _colorspace_names()
    for name in candidates:
        if name in available:
            if image.colorspace_settings.name != name:
                image.colorspace_settings.name = name
            return name
    return image.colorspace_settings.name


def load_map_image(path, colorspace):
    """The image of `path`, reused (and reloaded from disk) when already loaded, never duplicated."""
    path = os.path.abspath(path)
    image = None
    for candidate in bpy.data.images:
        if candidate.source == 'FILE' and candidate.filepath and \
                os.path.normpath(bpy.path.abspath(candidate.filepath)) == os.path.normpath(path):
            image = candidate
            break
    if image is None:
        image = bpy.data.images.load(path, check_existing=True)
    _set_colorspace(image, colorspace)
    image.reload()
    return image


def _colorspace_for(kind, path):
    if kind == "base_color":
        return _SRGB if path.lower().endswith(".png") else _LINEAR
    return _NON_COLOR


def _height_range(maps):
    """(low, high) of a PNG height map, from the report's height_range; None when absent."""
    report = maps.get("report")
    if not report or not os.path.isfile(report):
        return None
    try:
        with open(report, encoding="utf-8") as f:
            data = json.load(f)
    except (OSError, ValueError):
        return None
    value = data.get("height_range")
    if isinstance(value, dict):
        value = (value.get("min", value.get("low")), value.get("max", value.get("high")))
    try:
        low, high = float(value[0]), float(value[1])
    except (TypeError, ValueError, IndexError):
        return None
    return (low, high) if math.isfinite(low) and math.isfinite(high) else None


def ensure_baked_material(obj, maps):
    """The object's "Corrode Rust <object>" material on the baked maps; created or rebuilt."""
    from ..blender import mesh_io

    material = find_baked_material(obj)
    saved = _remember(material)
    groups = ensure_groups(BAKED_GROUP_DEFINITIONS)
    if material is None:
        material = bpy.data.materials.new(baked_material_name(obj))
    elif material.name != baked_material_name(obj):
        material.name = baked_material_name(obj)
    material["corrode_rust_baked"] = obj.name
    _ensure_object_properties(obj)
    tree = _prepare_tree(material)

    uv_name = mesh_io.uv_map_name(obj.data) or ""
    uv = tree.nodes.new("ShaderNodeUVMap")
    uv.name = "Corrode UV"
    uv.uv_map = uv_name
    uv.location = (-1300, 0)
    images = {}
    for i, kind in enumerate(BAKED_KINDS):
        path = maps.get(kind)
        if not path:
            continue
        node = tree.nodes.new("ShaderNodeTexImage")
        node.name = node.label = f"Corrode {kind}"
        node.image = load_map_image(path, _colorspace_for(kind, path))
        # Ages are not blended across the rust's edge (a texel is rusted at its own age or clean).
        node.interpolation = 'Closest' if kind == "age" else 'Linear'
        node.extension = 'EXTEND'  # no wrapping across the UV square's edges
        node.location = (-1050, 700 - 260 * i)
        _link(tree, uv, "UV", node, "Vector")
        images[kind] = node

    reveal = _group_node(tree, REVEAL_NODE, groups["rust_reveal"], (-450, 100))
    time_node = _group_node(tree, TIME_NODE, groups["rust_time"], (-750, -700))
    surface, _ = _surface_and_output(tree, groups, 150)
    for name in ("Base Color", "Roughness", "Metallic", "Specular", "Height", "Alpha"):
        _link(tree, reveal, name, surface, name)
    for kind, group_input in (("base_color", "Base Color"), ("roughness", "Roughness"), ("metallic", "Metallic"),
                              ("opacity", "Opacity")):
        if kind in images:
            _link(tree, images[kind], "Color", reveal, group_input)
    if "age" in images:
        # Rust where age >= 0, at the texel's own age; the time group gives when it formed.
        rusted = tree.nodes.new("ShaderNodeMath")
        rusted.name = rusted.label = "Corrode Rusted"
        rusted.operation = 'GREATER_THAN'
        rusted.inputs[1].default_value = -0.5
        rusted.location = (-750, -500)
        _link(tree, images["age"], "Color", rusted, "Value")
        _link(tree, images["age"], "Color", time_node, "Age")
        _link(tree, rusted, "Value", time_node, "Coverage")
        _link(tree, rusted, "Value", reveal, "Rusted")
        _link(tree, time_node, "Onset", reveal, "Onset")
    if "height" in images:
        source, output = images["height"], "Color"
        value_range = _height_range(maps) if maps["height"].lower().endswith(".png") else None
        if value_range is not None:
            scale = tree.nodes.new("ShaderNodeMath")
            scale.name = scale.label = "Corrode Height Range"
            scale.operation = 'MULTIPLY_ADD'
            scale.inputs[1].default_value = value_range[1] - value_range[0]
            scale.inputs[2].default_value = value_range[0]
            scale.location = (-750, 250)
            _link(tree, source, output, scale, "Value")
            source, output = scale, "Value"
        _link(tree, source, output, reveal, "Height")
    geometry = tree.nodes.new("ShaderNodeNewGeometry")
    geometry.name = "Corrode Geometry"
    geometry.location = (-500, -300)
    if "normal" in images:
        normal_map = tree.nodes.new("ShaderNodeNormalMap")
        normal_map.name = "Corrode Normal Map"
        normal_map.space = 'TANGENT'
        normal_map.uv_map = uv_name
        normal_map.location = (-250, -300)
        _link(tree, images["normal"], "Color", normal_map, "Color")
        _link(tree, reveal, "Shown", normal_map, "Strength")  # flat where the rust is not there yet
        _link(tree, normal_map, "Normal", surface, "Normal")
    else:
        _link(tree, geometry, "Normal", surface, "Normal")
    _object_attribute_nodes(tree, BAKED_OBJECT_ATTRIBUTES, (-1400, -700))
    _restore(material, saved)
    # The normal map holds the height's detail; without one the height is a bump.
    _socket(surface, "Bump Strength").default_value = 0.0 if "normal" in images else 1.0
    return material


def show_baked(obj, maps):
    """Show the object's baked Corrode Rust material; maps: {kind: path} of corrode.sim.bake_maps."""
    material = ensure_baked_material(obj, maps)
    _assign(obj, material)
    return material


# --- both --------------------------------------------------------------------------------------------

def _corrode_materials(obj):
    from .export_material import find_export_material

    materials = {find_material(), find_baked_material(obj), find_export_material(obj)}
    materials.discard(None)
    return materials


def _shows_one_of(obj, materials):
    materials = set(materials) - {None}
    return bool(materials) and any(s.link == 'OBJECT' and s.material in materials for s in obj.material_slots)


def is_shown(obj):
    return _shows_one_of(obj, _corrode_materials(obj))


def shows_baked_maps(obj):
    """Whether the object shows its baked maps (the Corrode Rust material on them or the export one)."""
    from .export_material import find_export_material

    return _shows_one_of(obj, (find_baked_material(obj), find_export_material(obj)))


def time_socket(material):
    """The material's Time input (on its Corrode Rust Look or Reveal node), e.g. to keyframe it."""
    nodes = material.node_tree.nodes
    return _socket(nodes[LOOK_NODE] if LOOK_NODE in nodes else nodes[REVEAL_NODE], "Time")


def hide(obj):
    """Give the slots back to the mesh's own materials; the materials are kept."""
    materials = _corrode_materials(obj)
    for slot in obj.material_slots:
        if slot.link == 'OBJECT' and slot.material in materials:
            slot.material = None
            slot.link = 'DATA'
    if obj.corrode.rust_added_slot:
        mesh = obj.data
        if len(mesh.materials) and mesh.materials[-1] is None:
            mesh.materials.pop(index=len(mesh.materials) - 1)
        obj.corrode.rust_added_slot = False
    obj.data.update()
