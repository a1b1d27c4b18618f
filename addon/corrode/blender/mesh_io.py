"""Mesh data between Blender and numpy: evaluated world-space geometry (with UVs per triangle
corner and painted vertex-group masks) in, POINT attributes out.

Reads go through the dependency graph, so modifiers and shape keys are applied, and the object
matrix is applied too (ARCHITECTURE.md, "World space"). Bulk data crosses with foreach_get /
foreach_set into arrays of the exact dtype Blender stores (float32 positions, int32 indices):
a mismatched dtype makes Blender convert item by item, several times slower
(blender-notes.md, "Mesh data in and out").

Results are written to the ORIGINAL mesh (obj.data), one value per original vertex. That is only
meaningful when the evaluated mesh has the same vertices as the original, which deform-only
modifiers keep and topology-changing ones (Subdivision, Remesh, Decimate, ...) do not: such
meshes are refused before anything is computed.
"""

import numpy as np


class MeshError(ValueError):
    """A mesh that cannot be read or written; the message is meant for the user."""


def check_writable(obj):
    """Raise MeshError unless `obj` is a mesh object whose data can take new attributes."""
    if obj is None:
        raise MeshError("No active object: select a mesh object")
    if obj.type != 'MESH':
        raise MeshError(f"'{obj.name}' is a {obj.type.lower()} object, not a mesh")
    if obj.mode == 'EDIT':
        raise MeshError(f"'{obj.name}' is in Edit Mode: switch to Object Mode first")
    mesh = obj.data
    if mesh.library is not None:
        raise MeshError(f"The mesh of '{obj.name}' is linked from a library and cannot be changed")


def world_matrix(obj):
    """The object's world matrix as a float32 (4, 4) numpy array."""
    return np.array(obj.matrix_world, dtype=np.float32)


def mesh_arrays(mesh, matrix):
    """World-space float32 (N, 3) positions and int32 (M, 3) loop triangles of a mesh."""
    n = len(mesh.vertices)
    co = np.empty(n * 3, dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    co = co.reshape(n, 3)
    vertices = co @ matrix[:3, :3].T + matrix[:3, 3]
    mesh.calc_loop_triangles()
    m = len(mesh.loop_triangles)
    triangles = np.empty(m * 3, dtype=np.int32)
    mesh.loop_triangles.foreach_get("vertices", triangles)
    return np.ascontiguousarray(vertices, dtype=np.float32), triangles.reshape(m, 3)


def read_evaluated(obj, depsgraph):
    """World-space (vertices, triangles) of the evaluated `obj`, one row per ORIGINAL vertex.

    Raises MeshError when modifiers change the vertex count (the results could not be mapped
    back to the original vertices) or when the mesh has no faces.
    """
    check_writable(obj)
    original_count = len(obj.data.vertices)
    obj_eval = obj.evaluated_get(depsgraph)
    mesh = obj_eval.to_mesh()
    try:
        evaluated_count = len(mesh.vertices)
        if evaluated_count != original_count:
            raise MeshError(
                f"The modifiers of '{obj.name}' change its vertex count "
                f"({original_count} -> {evaluated_count}); Corrode writes one value per original "
                "vertex, so only deforming modifiers are supported. Apply or disable the "
                "topology-changing modifiers (Subdivision, Remesh, Decimate, ...) first")
        vertices, triangles = mesh_arrays(mesh, world_matrix(obj_eval))
    finally:
        obj_eval.to_mesh_clear()
    if len(vertices) == 0:
        raise MeshError(f"'{obj.name}' has no vertices")
    if len(triangles) == 0:
        raise MeshError(f"'{obj.name}' has no faces: Corrode needs a surface")
    if not np.isfinite(vertices).all():
        raise MeshError(f"'{obj.name}' has non-finite vertex positions")
    return vertices, triangles


def read_occluders(view_layer, depsgraph, exclude=()):
    """World-space (vertices, triangles) of every other visible mesh object in the view layer.

    Evaluated meshes (modifiers applied); objects without faces are skipped. Instances made by
    collection instancing or geometry nodes are not included.
    """
    excluded = {o.name for o in exclude}
    occluders = []
    for obj in view_layer.objects:
        if obj is None or obj.type != 'MESH' or obj.name in excluded:
            continue
        if not obj.visible_get(view_layer=view_layer):
            continue
        obj_eval = obj.evaluated_get(depsgraph)
        mesh = obj_eval.to_mesh()
        try:
            if len(mesh.polygons) == 0:
                continue
            vertices, triangles = mesh_arrays(mesh, world_matrix(obj_eval))
        finally:
            obj_eval.to_mesh_clear()
        if len(triangles) and np.isfinite(vertices).all():
            occluders.append((vertices, triangles))
    return occluders


def _as_point_values(name, values, count):
    array = np.ascontiguousarray(values, dtype=np.float32).reshape(-1)
    if array.shape[0] != count:
        raise MeshError(f"Attribute '{name}' has {array.shape[0]} values for {count} vertices")
    return array


def write_point_attributes(mesh, values_by_name, remove=()):
    """Store float32 (N,) arrays as POINT FLOAT attributes of `mesh`, all or nothing.

    Every array is checked before the first write. An existing attribute of the same name is
    reused when it is already POINT/FLOAT and replaced otherwise, so names never duplicate.
    Attributes named in `remove` (stale outputs of an earlier run) are deleted.
    """
    count = len(mesh.vertices)
    arrays = {name: _as_point_values(name, v, count) for name, v in values_by_name.items()}
    attributes = mesh.attributes
    for name in remove:
        if name in arrays:
            continue
        existing = attributes.get(name)
        if existing is not None:
            attributes.remove(existing)
    for name, array in arrays.items():
        attribute = attributes.get(name)
        if attribute is not None and (attribute.domain != 'POINT' or attribute.data_type != 'FLOAT'):
            attributes.remove(attribute)
            attribute = None
        if attribute is None:
            attribute = attributes.new(name, 'FLOAT', 'POINT')
        # Fetch again by name: adding layers can reallocate and invalidate older references.
        attributes[name].data.foreach_set("value", array)
    mesh.update()


def read_point_attribute(mesh, name):
    """A POINT FLOAT attribute as float32 (N,), or None when the mesh has no such attribute."""
    attribute = mesh.attributes.get(name)
    if attribute is None or attribute.domain != 'POINT' or attribute.data_type != 'FLOAT':
        return None
    values = np.empty(len(mesh.vertices), dtype=np.float32)
    attribute.data.foreach_get("value", values)
    return values


def attribute_names(mesh, prefix=""):
    """Names of the mesh's attributes that start with `prefix`, in storage order."""
    return [a.name for a in mesh.attributes if a.name.startswith(prefix)]


def write_point_colors(mesh, name, rgb):
    """Store float32 (N, 3) linear RGB as a POINT FLOAT_COLOR attribute (alpha 1), replacing any
    attribute of that name that is not POINT/FLOAT_COLOR."""
    count = len(mesh.vertices)
    rgb = np.asarray(rgb, dtype=np.float32).reshape(-1, 3)
    if rgb.shape[0] != count:
        raise MeshError(f"Attribute '{name}' has {rgb.shape[0]} colours for {count} vertices")
    rgba = np.ones((count, 4), dtype=np.float32)
    rgba[:, :3] = rgb
    attributes = mesh.attributes
    attribute = attributes.get(name)
    if attribute is not None and (attribute.domain != 'POINT' or attribute.data_type != 'FLOAT_COLOR'):
        attributes.remove(attribute)
        attribute = None
    if attribute is None:
        attributes.new(name, 'FLOAT_COLOR', 'POINT')
    attributes[name].data.foreach_set("color", rgba.reshape(-1))
    mesh.update()


def read_point_colors(mesh, name):
    """A POINT FLOAT_COLOR attribute as float32 (N, 4), or None."""
    attribute = mesh.attributes.get(name)
    if attribute is None or attribute.domain != 'POINT' or attribute.data_type != 'FLOAT_COLOR':
        return None
    values = np.empty(len(mesh.vertices) * 4, dtype=np.float32)
    attribute.data.foreach_get("color", values)
    return values.reshape(-1, 4)


def local_offsets(obj, world_heights):
    """Per-vertex local-space offsets that move each vertex `world_heights` metres (world space)
    along its world-space normal: what a shape key stores for a displacement along the normal."""
    mesh = obj.data
    n = len(mesh.vertices)
    normals = np.empty(n * 3, dtype=np.float32)
    mesh.vertices.foreach_get("normal", normals)
    normals = normals.reshape(n, 3).astype(np.float64)
    m = np.array(obj.matrix_world, dtype=np.float64)[:3, :3]
    inverse = np.linalg.inv(m)
    world_normals = normals @ inverse  # (M^-T n), row vectors
    length = np.linalg.norm(world_normals, axis=1, keepdims=True)
    world_normals /= np.where(length > 0, length, 1.0)
    world = world_normals * np.asarray(world_heights, dtype=np.float64).reshape(n, 1)
    return (world @ inverse.T).astype(np.float32)


def write_offset_shape_key(obj, name, offsets, value=1.0):
    """Create (or re-create) shape key `name` = basis + offsets (local space, float32 (N, 3)).

    A Basis key is added first when the mesh has none. Returns the key block."""
    mesh = obj.data
    keys = mesh.shape_keys
    if keys is not None:
        old = keys.key_blocks.get(name)
        if old is not None:
            obj.shape_key_remove(old)
    if mesh.shape_keys is None:
        obj.shape_key_add(name="Basis", from_mix=False)
    basis = mesh.shape_keys.reference_key
    n = len(mesh.vertices)
    co = np.empty(n * 3, dtype=np.float32)
    basis.data.foreach_get("co", co)
    key = obj.shape_key_add(name=name, from_mix=False)
    key.data.foreach_set("co", (co.reshape(n, 3) + offsets).reshape(-1))
    key.slider_min, key.slider_max = 0.0, 1.0
    key.value = value
    mesh.update()
    return key


# --- UVs, painted masks and other objects (the atmospheric model) -----------------------------

def uv_map_name(mesh):
    """Name of the UV map a run and the renderer use (the render-active one, else the active
    one), or None when the mesh has no UV map."""
    layers = mesh.uv_layers
    if len(layers) == 0:
        return None
    for layer in layers:
        if getattr(layer, "active_render", False):
            return layer.name
    return layers.active.name if layers.active is not None else layers[0].name


def triangle_uvs(mesh, uv_name):
    """float32 (M, 3, 2): the UV of each loop-triangle corner of `mesh` (loop triangles computed)."""
    m = len(mesh.loop_triangles)
    loops = np.empty(m * 3, dtype=np.int32)
    mesh.loop_triangles.foreach_get("loops", loops)
    layer = mesh.uv_layers.get(uv_name)
    if layer is None:
        raise MeshError(f"UV map '{uv_name}' is missing from the evaluated mesh")
    uv = np.empty(len(mesh.loops) * 2, dtype=np.float32)
    layer.data.foreach_get("uv", uv)
    return np.ascontiguousarray(uv.reshape(-1, 2)[loops].reshape(m, 3, 2))


def read_evaluated_with_uvs(obj, depsgraph):
    """World-space (vertices, triangles, uvs) of the evaluated `obj`: read_evaluated's arrays
    and the float32 (M, 3, 2) UVs of every triangle corner in the render UV map.

    Raises MeshError when the mesh has no UV map (the atmospheric walk runs on the texels of one),
    or for any reason read_evaluated does.
    """
    check_writable(obj)
    uv_name = uv_map_name(obj.data)
    if uv_name is None:
        raise MeshError(f"'{obj.name}' has no UV map: the atmospheric model runs on the UV texels. "
                        "Use Create UV Map in the Corrode panel (or unwrap it) first")
    vertices, triangles = read_evaluated(obj, depsgraph)
    obj_eval = obj.evaluated_get(depsgraph)
    mesh = obj_eval.to_mesh()
    try:
        mesh.calc_loop_triangles()
        if len(mesh.loop_triangles) != len(triangles):
            raise MeshError(f"'{obj.name}' changed while it was read")
        uvs = triangle_uvs(mesh, uv_name)
    finally:
        obj_eval.to_mesh_clear()
    if not np.isfinite(uvs).all():
        raise MeshError(f"'{obj.name}' has non-finite UV coordinates in '{uv_name}'")
    return vertices, triangles, uvs


def read_vertex_weights(obj, group_name):
    """float32 (N,) weights of vertex group `group_name` of the original mesh, 0 where a vertex
    is not in the group; None when the object has no such group."""
    group = obj.vertex_groups.get(group_name)
    if group is None:
        return None
    index = group.index
    weights = np.zeros(len(obj.data.vertices), dtype=np.float32)
    for vertex in obj.data.vertices:
        for element in vertex.groups:
            if element.group == index:
                weights[vertex.index] = element.weight
                break
    return weights


def read_world_geometry(obj, depsgraph):
    """World-space (vertices, triangles) of any evaluated mesh object (modifiers applied, no
    mapping back to original vertices needed): partners in contact, for instance."""
    obj_eval = obj.evaluated_get(depsgraph)
    mesh = obj_eval.to_mesh()
    try:
        vertices, triangles = mesh_arrays(mesh, world_matrix(obj_eval))
    finally:
        obj_eval.to_mesh_clear()
    if len(triangles) == 0:
        raise MeshError(f"'{obj.name}' has no faces")
    if not np.isfinite(vertices).all():
        raise MeshError(f"'{obj.name}' has non-finite vertex positions")
    return vertices, triangles


def world_bounds(obj):
    """(min, max) corners, float64 (3,), of the object's bounding box in world space."""
    m = np.array(obj.matrix_world, dtype=np.float64)
    corners = np.array([tuple(c) for c in obj.bound_box], dtype=np.float64)
    world = corners @ m[:3, :3].T + m[:3, 3]
    return world.min(axis=0), world.max(axis=0)


def bounds_touch(a, b, tolerance):
    """True when two (min, max) boxes overlap or lie within `tolerance` of each other."""
    return bool(np.all(a[0] <= b[1] + tolerance) and np.all(b[0] <= a[1] + tolerance))
