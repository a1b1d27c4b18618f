"""What a bake reads from Blender: the evaluated mesh in the object's own space (the material's
Object coordinates, so the look's detail lands where the material draws it), the UVs, split
normals and MikkTSpace tangents of every triangle corner, and the rust layers (lengths in metres,
as the runs wrote them; the baker draws at Object coordinates x the object's metres per unit).

Blender computes the tangents itself (Mesh.calc_tangents, MikkTSpace), so a baked normal map is
decoded by Blender's Normal Map node exactly as it was encoded. Split normals come from
Mesh.corner_normals (4.1+) or Mesh.calc_normals_split (3.x), chosen by what the mesh offers.
"""

import numpy as np

from . import map_images, mesh_io, naming

# Per-vertex rust layers a bake uses (attribute -> the baker's layer name); lengths in metres.
BAKE_LAYERS = {f"rust_{name}": name for name in (
    "magnetite", "hematite", "goethite", "lepidocrocite", "maghemite",
    "deposit", "pit", "crack", "blister", "loss", "hole", "age", "thickness", "front")}
# Per-texel channels of a run's packed maps the bake uses (map_images.py); "coverage" keeps the
# texels off the islands out when the bake's resolution is not the maps' (docs/baking.md).
BAKE_TEXEL_LAYERS = ("loss", "hole", "age", "magnetite", "hematite", "goethite", "lepidocrocite", "maghemite",
                     "front", "through", "thickness", "color_r", "color_g", "color_b", "pit", "crack", "blister",
                     "deposit", "coverage")


def _corner_normals(mesh, loops):
    n = len(mesh.loops)
    normals = np.empty(n * 3, dtype=np.float32)
    if hasattr(mesh, "corner_normals"):  # 4.1+
        mesh.corner_normals.foreach_get("vector", normals)
    else:
        mesh.calc_normals_split()
        mesh.loops.foreach_get("normal", normals)
    return normals.reshape(n, 3)[loops]


def _corner_tangents(mesh, uv_name, loops):
    """(M, 3, 4) MikkTSpace tangents + bitangent signs, or None when Blender cannot compute them
    (n-gons with more than four sides); the baker then derives its own."""
    try:
        mesh.calc_tangents(uvmap=uv_name)
    except RuntimeError:
        return None
    n = len(mesh.loops)
    tangents = np.empty(n * 3, dtype=np.float32)
    signs = np.empty(n, dtype=np.float32)
    mesh.loops.foreach_get("tangent", tangents)
    mesh.loops.foreach_get("bitangent_sign", signs)
    out = np.concatenate([tangents.reshape(n, 3), signs.reshape(n, 1)], axis=1)
    return np.ascontiguousarray(out[loops].reshape(-1, 3, 4))


def read_geometry(obj, depsgraph):
    """Object-space float32 vertices (N, 3), int32 triangles (M, 3), uvs (M, 3, 2), corner
    normals (M, 3, 3) and corner tangents (M, 3, 4) or None, and the UV map's name.

    Raises mesh_io.MeshError for a mesh without UVs or faces, or whose modifiers change its
    vertex count (the layers are per original vertex)."""
    mesh_io.check_writable(obj)
    uv_name = mesh_io.uv_map_name(obj.data)
    if uv_name is None:
        raise mesh_io.MeshError(f"'{obj.name}' has no UV map: maps are baked into the UV layout. "
                                "Use Create UV Map in the Corrode panel (or unwrap it) first")
    obj_eval = obj.evaluated_get(depsgraph)
    mesh = obj_eval.to_mesh()
    try:
        if len(mesh.vertices) != len(obj.data.vertices):
            raise mesh_io.MeshError(
                f"The modifiers of '{obj.name}' change its vertex count; the rust layers are per "
                "original vertex, so only deforming modifiers can be baked through")
        vertices, triangles = mesh_io.mesh_arrays(mesh, np.identity(4, dtype=np.float32))
        if len(triangles) == 0:
            raise mesh_io.MeshError(f"'{obj.name}' has no faces to bake")
        m = len(mesh.loop_triangles)
        loops = np.empty(m * 3, dtype=np.int32)
        mesh.loop_triangles.foreach_get("loops", loops)
        uvs = mesh_io.triangle_uvs(mesh, uv_name)
        normals = np.ascontiguousarray(_corner_normals(mesh, loops).reshape(m, 3, 3))
        tangents = _corner_tangents(mesh, uv_name, loops)
    finally:
        obj_eval.to_mesh_clear()
    for what, array in (("vertex positions", vertices), ("UV coordinates", uvs), ("normals", normals)):
        if not np.isfinite(array).all():
            raise mesh_io.MeshError(f"'{obj.name}' has non-finite {what}")
    if tangents is not None and not np.isfinite(tangents).all():
        tangents = None
    return vertices, triangles, uvs, normals, tangents, uv_name


def read_layers(obj):
    """{layer: float32 (N,)} of the rust layers on the object's mesh, and "color" (N, 3), the
    rust's own colour of rust_color."""
    layers = {}
    for attribute, layer in BAKE_LAYERS.items():
        values = mesh_io.read_point_attribute(obj.data, attribute)
        if values is not None:
            layers[layer] = np.asarray(values, dtype=np.float32)
    rgba = mesh_io.read_point_colors(obj.data, naming.COLOR_ATTRIBUTE)
    if rgba is not None and layers:
        layers["color"] = np.ascontiguousarray(rgba[:, :3])
    return layers


def read_texel_maps(obj):
    """{layer: float32 (H, W)} from the packed maps of a run (row 0 at the bottom, as the baker
    takes them); {} when the object has none."""
    return {name: plane for name, plane in map_images.read(obj).items() if name in BAKE_TEXEL_LAYERS}
