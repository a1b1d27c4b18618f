"""A bmesh under construction whose faces each belong to a UV chart, and its conversion into a
Blender mesh object: outward normals, sharp creases, smooth shading and one packed "UVMap"."""

import math

import bmesh
import bpy
import numpy as np

from . import uv_packing

# Flat faces meet each other or a curved surface at 30 degrees or more; the facets of every
# curved surface here turn by less than 21 degrees from one to the next.
SHARP_ANGLE = math.radians(25.0)
UV_NAME = "UVMap"


class ChartedMesh:
    """Faces are added with the chart they belong to. A chart is either a mapping object (its
    `map(points, face_ids)` gives true-scale UVs in metres from the corners' positions) or None,
    for faces whose true-scale UVs are given corner by corner when they are made."""

    def __init__(self):
        self.bm = bmesh.new()
        self.charts = []
        self._chart_layer = self.bm.faces.layers.int.new("chart")
        self._uv_layer = self.bm.loops.layers.uv.new(UV_NAME)

    def add_chart(self, mapping=None):
        self.charts.append(mapping)
        return len(self.charts) - 1

    def vert(self, co):
        return self.bm.verts.new(co)

    def face(self, verts, chart, uvs=None):
        face = self.bm.faces.new(verts)
        face[self._chart_layer] = chart
        if uvs is not None:
            for loop, uv in zip(face.loops, uvs):
                loop[self._uv_layer].uv = uv
        return face


def to_object(charted, name, location=(0.0, 0.0, 0.0), rotation=(0.0, 0.0, 0.0), collection=None):
    """Finish `charted` (which is consumed) as a new object linked to `collection`."""
    bm = charted.bm
    bmesh.ops.recalc_face_normals(bm, faces=bm.faces[:])
    _mark_sharp_creases(bm)
    mesh = bpy.data.meshes.new(name)
    bm.to_mesh(mesh)
    bm.free()
    _lay_out_uvs(mesh, charted.charts)
    _shade_smooth(mesh)
    obj = bpy.data.objects.new(name, mesh)
    obj.location = location
    obj.rotation_euler = rotation
    (collection or bpy.context.scene.collection).objects.link(obj)
    return obj


def _mark_sharp_creases(bm):
    for edge in bm.edges:
        if edge.is_manifold and edge.calc_face_angle(0.0) > SHARP_ANGLE:
            edge.smooth = False


def _shade_smooth(mesh):
    mesh.polygons.foreach_set("use_smooth", np.ones(len(mesh.polygons), dtype=bool))
    # Blender < 4.1 splits normals at sharp edges only with auto smooth; later versions always do.
    if hasattr(mesh, "use_auto_smooth"):
        mesh.use_auto_smooth = True
        mesh.auto_smooth_angle = SHARP_ANGLE


def _lay_out_uvs(mesh, charts):
    vertex_co = np.empty(3 * len(mesh.vertices))
    mesh.vertices.foreach_get("co", vertex_co)
    loop_vertex = np.empty(len(mesh.loops), dtype=np.int64)
    mesh.loops.foreach_get("vertex_index", loop_vertex)
    loop_start = np.empty(len(mesh.polygons), dtype=np.int64)
    loop_total = np.empty(len(mesh.polygons), dtype=np.int64)
    mesh.polygons.foreach_get("loop_start", loop_start)
    mesh.polygons.foreach_get("loop_total", loop_total)
    face_chart = np.empty(len(mesh.polygons), dtype=np.int64)
    chart_attribute = mesh.attributes["chart"]
    chart_attribute.data.foreach_get("value", face_chart)
    mesh.attributes.remove(chart_attribute)

    layer = mesh.uv_layers[UV_NAME]
    uv = np.empty(2 * len(mesh.loops))
    layer.data.foreach_get("uv", uv)
    uv = uv.reshape(-1, 2)

    loop_face = np.repeat(np.arange(len(mesh.polygons)), loop_total)
    loop_chart = face_chart[loop_face]
    points = vertex_co.reshape(-1, 3)[loop_vertex]
    for chart_id, mapping in enumerate(charts):
        if mapping is None:
            continue
        selected = loop_chart == chart_id
        uv[selected] = mapping.map(points[selected], loop_face[selected])

    packed = uv_packing.pack(uv, loop_chart, loop_start, loop_total)
    layer.data.foreach_set("uv", packed.astype(np.float32).reshape(-1))
