"""One atmospheric run (corrode.simulate with the Atmospheric model), on the machinery of fields_run.

    CORRODE_OT_simulate (ui/operators.py; invoke -> worker thread + modal timer, or execute)
      -> AtmosphericRun.prepare()  reads the evaluated mesh with the UVs of every triangle corner
                                   (render UV map), the painted masks (vertex groups
                                   corrode_scratch / corrode_grease -> k_str / k_gr, corrode_wet ->
                                   k_wet, where the steel stays wet), the galvanic
                                   partners and, optionally, the occluders (mesh_io, bpy)
      -> AtmosphericRun.run()      corrode.sim.simulate_atmospheric (seed 001's texel walk and the
                                   look's state), then corrode.sim.look.vertex_look (no bpy)
      -> AtmosphericRun.commit()   POINT attributes rust_loss (m), rust_hole, rust_magnetite,
                                   rust_hematite, rust_goethite, rust_lepidocrocite,
                                   rust_maghemite, rust_age (years, -1 clean), rust_thickness and
                                   rust_front (m), rust_color (FLOAT_COLOR, the rust's own colour),
                                   rust_roughness and rust_metallic (the look at the vertex); the texel maps as three packed float
                                   images "Corrode Maps <object> loss|oxides|surface"; the report
                                   on Object.corrode.

A cancelled or failed run writes nothing; a rerun replaces every one of them, and the layers only
the seawater model makes (blister, deposit, pit, crack, the blister key) go, so the rust on the
object is always one run's.
"""

import numpy as np

from . import map_images, mesh_io, naming
from .fields_run import SimulationRun

OXIDES = ("magnetite", "hematite", "goethite", "lepidocrocite", "maghemite")

# The names this run writes live in naming.py; these aliases keep them importable from here
# (batch.py, seawater_run.py and the tests read them as atmospheric_run.X).
ATMOSPHERIC_LAYERS = naming.ATMOSPHERIC_LAYERS
ATMOSPHERIC_ATTRIBUTES = naming.ATMOSPHERIC_ATTRIBUTES
SEAWATER_ONLY = naming.SEAWATER_ONLY
ATMOSPHERIC_ONLY = naming.ATMOSPHERIC_ONLY
MAP_IMAGES = naming.MAP_IMAGES
MAP_IMAGE_PREFIX = naming.MAP_IMAGE_PREFIX
REPORT_KEY = naming.REPORT_KEY
SCRATCH_GROUP = naming.SCRATCH_GROUP
GREASE_GROUP = naming.GREASE_GROUP
WET_GROUP = naming.WET_GROUP
WETNESS_FACTOR = 4.0  # k_wet at weight 1: a lower edge that stays wet four times as long
map_image_name = naming.map_image_name


def forget_atmospheric_run(bpy, obj):
    """Remove the maps and the report of an earlier atmospheric run (a seawater run replaces it)."""
    map_images.forget(bpy, obj)
    if REPORT_KEY in obj.corrode:
        del obj.corrode[REPORT_KEY]


def scratch_factors(weights, strength):
    """k_str >= 1 per vertex from the painted weights: 1 + w (strength - 1)."""
    w = np.clip(np.asarray(weights, dtype=np.float64), 0.0, 1.0)
    return (1.0 + w * (float(strength) - 1.0)).astype(np.float32)


def wetness_factors(weights, factor=WETNESS_FACTOR):
    """k_wet >= 1 per vertex from the painted weights: 1 + w (factor - 1)."""
    w = np.clip(np.asarray(weights, dtype=np.float64), 0.0, 1.0)
    return (1.0 + w * (float(factor) - 1.0)).astype(np.float32)


def grease_factors(weights, factor):
    """k_gr in (0, 1] per vertex from the painted weights: 1 - w (1 - factor)."""
    w = np.clip(np.asarray(weights, dtype=np.float64), 0.0, 1.0)
    return (1.0 - w * (1.0 - float(factor))).astype(np.float32)


class AtmosphericRun(SimulationRun):
    kind = "atmospheric"

    def __init__(self, object_name, vertices, triangles, sim_kwargs, occluders, uvs,
                 scratch=None, grease=None, partners=(), wetness=None):
        super().__init__(object_name, vertices, triangles, sim_kwargs, occluders)
        self.uvs = uvs
        self.scratch = scratch
        self.grease = grease
        self.wetness = wetness
        self.partners = list(partners)
        self.result = None
        self.appearance = None
        self.look = None  # the object's look settings (materials.rust.object_look), for the vertex look

    # --- main thread ---------------------------------------------------------------------

    @classmethod
    def prepare(cls, context, obj, sim_kwargs, use_occluders=True, partner_objects=(),
                scratch_strength=20.0, grease_factor=0.1):
        """Read `obj` (evaluated, world space, UVs per corner), its masks and its partners.

        partner_objects: mesh objects in contact; each one's Object.corrode nobility is its metal.
        Raises mesh_io.MeshError with a message for the user (no UV map, for instance).
        """
        depsgraph = context.evaluated_depsgraph_get()
        vertices, triangles, uvs = mesh_io.read_evaluated_with_uvs(obj, depsgraph)
        scratch = mesh_io.read_vertex_weights(obj, SCRATCH_GROUP)
        grease = mesh_io.read_vertex_weights(obj, GREASE_GROUP)
        wet = mesh_io.read_vertex_weights(obj, WET_GROUP)
        partners = []
        for partner in partner_objects:
            if partner.type != 'MESH' or partner == obj:
                continue
            p_vertices, p_triangles = mesh_io.read_world_geometry(partner, depsgraph)
            partners.append({"vertices": p_vertices, "triangles": p_triangles,
                             "nobility": partner.corrode.nobility_name(), "name": partner.name})
        occluders = []
        if use_occluders:
            occluders = mesh_io.read_occluders(context.view_layer, depsgraph, exclude=(obj,))
        run = cls(obj.name, vertices, triangles, sim_kwargs, occluders, uvs,
                  scratch=None if scratch is None else scratch_factors(scratch, scratch_strength),
                  grease=None if grease is None else grease_factors(grease, grease_factor),
                  wetness=None if wet is None else wetness_factors(wet),
                  partners=partners)
        from ..materials import rust

        run.look = rust.object_look(obj)
        return run

    def commit(self, objects):
        """Write the attributes, the map images and the report; returns the attribute names."""
        import bpy

        obj = self._target(objects)
        values = {attribute: self.result[key] for attribute, key in ATMOSPHERIC_LAYERS.items()}
        values.update({attribute: self.appearance[key] for attribute, key in naming.LOOK_ATTRIBUTES.items()})
        from ..materials import rust
        count = len(obj.data.vertices)
        for name, array in values.items():  # check everything before the first write
            if np.shape(array) != (count,):
                raise mesh_io.MeshError(f"'{name}' has shape {np.shape(array)}, expected ({count},)")
        images = map_images.write(bpy, obj, self.result["maps"], MAP_IMAGES)
        mesh_io.write_point_attributes(obj.data, values, remove=SEAWATER_ONLY)
        rust.write_color(obj.data, self.result["color"], self.result["age"])  # alpha: coverage
        # Age: years since it corroded; the layer grows as the laws do, about as the square root.
        rust.set_run_properties(obj, end=self.sim_kwargs["years"], age_counts_back=True, growth_exponent=0.5)
        keys = obj.data.shape_keys
        stale_key = keys.key_blocks.get(naming.BLISTER_SHAPE_KEY) if keys is not None else None
        if stale_key is not None:
            obj.shape_key_remove(stale_key)
        report = self.report_figures()
        report["images"] = ",".join(image.name for image in images)
        obj.corrode[REPORT_KEY] = report
        return list(values) + [naming.COLOR_ATTRIBUTE]

    def report_figures(self):
        """The scalar entries of the run's report (numbers, booleans and strings)."""
        out = {}
        for key, value in self.result.get("report", {}).items():
            if isinstance(value, (bool, np.bool_)):
                out[key] = bool(value)
            elif isinstance(value, (int, np.integer)):
                out[key] = int(value)
            elif isinstance(value, (float, np.floating)):
                out[key] = float(value)
            elif isinstance(value, str):
                out[key] = value
        return out

    # --- any thread ------------------------------------------------------------------------

    def _simulate(self, sim):
        partners = [{k: p[k] for k in ("vertices", "triangles", "nobility")} for p in self.partners]
        result = sim.simulate_atmospheric(
            self.vertices, self.triangles, self.uvs, scratch=self.scratch, grease=self.grease, wetness=self.wetness,
            partners=partners, occluders=self.occluders, progress=self._progress, **self.sim_kwargs)
        if self._cancel.is_set():
            raise sim.Cancelled("cancelled")
        self.stage = "appearance"
        n = len(self.vertices)
        for key in ATMOSPHERIC_LAYERS.values():
            array = np.asarray(result[key])
            if array.shape != (n,) or not np.isfinite(array).all():
                raise ValueError(f"layer {key} has shape {array.shape} or non-finite values")
        map_images.check(result.get("maps", {}), MAP_IMAGES)
        if np.shape(result["color"]) != (n, 3):
            raise ValueError(f"colour has shape {np.shape(result['color'])}, expected ({n}, 3)")
        appearance = sim.look.vertex_look(self.vertices, result, look=self.look)
        self.result, self.appearance = result, appearance

    def _discard(self):
        self.result = self.appearance = None
