"""Node groups from the JSON definitions in shaders/, on Blender 3.x and 4.x.

Definition format (one JSON object per file, shaders/<name>.json):

    name        node-group name; building again rebuilds that group in place (materials that use
                it keep pointing at it), so groups are never duplicated; build_named_group
                leaves a group alone when it was built from the same definition
    tree_type   "ShaderNodeTree" (default) or another node-tree idname
    version     integer, stored on the group as the custom property corrode_definition_version
    inputs, outputs
                [{"name", "type" (base socket idname, e.g. NodeSocketFloat), "default", "min", "max"}]
    nodes       [{"id", "type" (node idname), "label", "location": [x, y],
                  "properties": {attribute: value},            set with setattr, in order
                  "inputs": {"Name|Alternative": default},     unlinked input values
                  "color_ramp": {"interpolation", "stops": [[position, [r, g, b, a]], ...]}}]
                Group input/output nodes are ordinary nodes of type NodeGroupInput/NodeGroupOutput.
    links       [{"from": node id, "output": socket, "to": node id, "input": socket}]

A socket is named by a string ("A|B" lists alternatives) or a list of candidate names, tried in
order against socket names and identifiers, enabled sockets first. That absorbs renames between
versions, e.g. Principled BSDF "Emission" (3.x) / "Emission Color" (4.x).

Group sockets are created with group.interface.new_socket on 4.x and group.inputs/outputs.new
on 3.x, chosen by what the node tree offers (hasattr), never by version number.
"""

import hashlib
import json
import os

import bpy

_PACKAGE_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def shader_dirs():
    """Folders searched for definitions: the packaged add-on's shaders/, then the source tree's."""
    return [os.path.join(_PACKAGE_DIR, "shaders"),
            os.path.normpath(os.path.join(_PACKAGE_DIR, os.pardir, os.pardir, "shaders"))]


def load_definition(name):
    """The parsed shaders/<name>.json."""
    file_name = name if name.endswith(".json") else name + ".json"
    for folder in shader_dirs():
        path = os.path.join(folder, file_name)
        if os.path.isfile(path):
            with open(path, encoding="utf-8") as f:
                return json.load(f)
    raise FileNotFoundError(f"No node-group definition {file_name} in {', '.join(shader_dirs())}")


def candidates(spec):
    """Candidate socket names from "A|B" or ["A", "B"]."""
    if isinstance(spec, str):
        return [s.strip() for s in spec.split("|") if s.strip()]
    return [str(s) for s in spec]


def find_socket(sockets, spec, node_name=""):
    """First socket matching one of the candidate names, enabled sockets preferred."""
    names = candidates(spec)
    for want_enabled in (True, False):
        for name in names:
            for socket in sockets:
                if want_enabled and not getattr(socket, "enabled", True):
                    continue
                if socket.name == name or socket.identifier == name:
                    return socket
    available = ", ".join(s.name for s in sockets)
    raise KeyError(f"None of {names} on node '{node_name}' (it has: {available})")


# --- group interface, 3.x and 4.x ---------------------------------------------------------------

def _clear_interface(group):
    if hasattr(group, "interface"):
        group.interface.clear()
    else:
        group.inputs.clear()
        group.outputs.clear()


def _new_interface_socket(group, in_out, name, socket_type):
    if hasattr(group, "interface"):
        return group.interface.new_socket(name, in_out=in_out, socket_type=socket_type)
    sockets = group.inputs if in_out == 'INPUT' else group.outputs
    return sockets.new(socket_type, name)


def _configure_interface_socket(item, spec):
    for key, attribute in (("default", "default_value"), ("min", "min_value"), ("max", "max_value")):
        if key in spec and hasattr(item, attribute):
            value = spec[key]
            current = getattr(item, attribute)
            if hasattr(current, "__len__") and not isinstance(value, (list, tuple)):
                value = [value] * len(current)
            setattr(item, attribute, value)
    if "description" in spec and hasattr(item, "description"):
        item.description = spec["description"]


# --- nodes ------------------------------------------------------------------------------------

def _set_value(socket, value):
    current = socket.default_value
    if hasattr(current, "__len__") and not isinstance(value, (list, tuple)):
        value = [value] * len(current)
    socket.default_value = value


def _apply_color_ramp(node, spec):
    ramp = node.color_ramp
    if "interpolation" in spec:
        ramp.interpolation = spec["interpolation"]
    stops = sorted(spec.get("stops", []), key=lambda s: s[0])
    if len(stops) < 1:
        return
    elements = ramp.elements
    while len(elements) > 1:
        elements.remove(elements[-1])
    elements[0].position = float(stops[0][0])
    elements[0].color = stops[0][1]
    for position, color in stops[1:]:
        element = elements.new(float(position))
        element.color = color


def _build_node(tree, spec):
    node = tree.nodes.new(spec["type"])
    node.name = spec["id"]
    if "label" in spec:
        node.label = spec["label"]
    if "location" in spec:
        node.location = spec["location"]
    for attribute, value in spec.get("properties", {}).items():
        setattr(node, attribute, value)
    for socket_spec, value in spec.get("inputs", {}).items():
        _set_value(find_socket(node.inputs, socket_spec, node.name), value)
    if "color_ramp" in spec:
        _apply_color_ramp(node, spec["color_ramp"])
    return node


def build_group(definition):
    """Create or rebuild the node group a definition describes; returns it."""
    name = definition["name"]
    tree_type = definition.get("tree_type", "ShaderNodeTree")
    group = bpy.data.node_groups.get(name)
    if group is not None and group.bl_idname != tree_type:
        raise ValueError(f"Node group '{name}' exists but is a {group.bl_idname}, not a {tree_type}")
    if group is None:
        group = bpy.data.node_groups.new(name, tree_type)
    group.nodes.clear()
    _clear_interface(group)
    # 4.x lists outputs first in the interface; creating them first keeps the same order in 3.x.
    for in_out, key in (('OUTPUT', "outputs"), ('INPUT', "inputs")):
        for spec in definition.get(key, []):
            item = _new_interface_socket(group, in_out, spec["name"], spec["type"])
            _configure_interface_socket(item, spec)
    nodes = {}
    for spec in definition.get("nodes", []):
        if spec["id"] in nodes:
            raise ValueError(f"{name}: node id '{spec['id']}' is used twice")
        nodes[spec["id"]] = _build_node(group, spec)
    for link in definition.get("links", []):
        try:
            source, target = nodes[link["from"]], nodes[link["to"]]
        except KeyError as exc:
            raise ValueError(f"{name}: link refers to unknown node {exc}") from None
        group.links.new(find_socket(source.outputs, link["output"], source.name),
                        find_socket(target.inputs, link["input"], target.name))
    if "description" in definition and hasattr(group, "description"):
        group.description = definition["description"]
    group["corrode_definition_version"] = int(definition.get("version", 1))
    return group


def definition_digest(definition):
    """A digest of a definition's content: equal digests build equal groups."""
    text = json.dumps(definition, sort_keys=True, separators=(",", ":"))
    return hashlib.sha1(text.encode("utf-8")).hexdigest()


def build_named_group(name):
    """The group defined in shaders/<name>.json: the existing one when it was built from this very
    definition, else built (or rebuilt in place). Rebuilding resets the sockets of every group
    node that uses the group, so an up-to-date group is left alone: the materials of other
    objects that use it keep their links and values."""
    definition = load_definition(name)
    digest = definition_digest(definition)
    group = bpy.data.node_groups.get(definition["name"])
    if group is not None and group.get("corrode_definition_digest") == digest and \
            group.bl_idname == definition.get("tree_type", "ShaderNodeTree"):
        return group
    group = build_group(definition)
    group["corrode_definition_digest"] = digest
    return group
