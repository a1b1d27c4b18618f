"""One seawater run (corrode.simulate with the Seawater model), on the machinery of fields_run.

    CORRODE_OT_simulate (ui/operators.py; invoke -> worker thread + modal timer, or execute)
      -> SeawaterRun.prepare()  reads the evaluated mesh + occluders (the blister shape key of an
                                earlier run muted, so a rerun starts from the bare shape)
      -> SeawaterRun.run()      corrode.sim.simulate_seawater (the layers and the look's state),
                                then corrode.sim.look.vertex_look (no bpy: may run on a worker thread)
      -> SeawaterRun.commit()   the history plot (PNG, loaded and packed as the image
                                "Corrode History <object>"), the POINT attributes rust_magnetite,
                                rust_hematite, rust_blister (height, m), rust_deposit, rust_pit,
                                rust_crack, rust_age, rust_loss (m), rust_thickness (m), rust_front
                                (m), rust_color (FLOAT_COLOR, the rust's own colour), rust_roughness,
                                rust_metallic (the look at the vertex), and on request the shape key
                                "Corrode Blisters" (vertex + normal * rust_blister); with a UV map,
                                the layers per texel as the images "Corrode Maps <object> loss|oxides|
                                surface|color" (map_images.py, naming.SEAWATER_MAP_IMAGES).

The model's settings (Object.corrode.to_seawater_kwargs: iterations, frequency, weights, the
trigger thresholds trigger_deviations / pit_trigger_deviations / crack_trigger_deviations,
seeds_by_position, ...) reach simulate_seawater unchanged as sim_kwargs.

A cancelled or failed run writes nothing (no attribute, key, image or file); a rerun replaces
every one of them, and what only an atmospheric run makes (rust_loss, rust_hole, the further
oxides, the texel maps and the report) goes, so the rust on the object is one run's.
"""

import os

import numpy as np

from . import map_images, mesh_io, naming
from .fields_run import SimulationRun

class SeawaterRun(SimulationRun):
    kind = "seawater"

    def __init__(self, object_name, vertices, triangles, sim_kwargs, occluders,
                 blister_displacement=False, plot_path=None):
        super().__init__(object_name, vertices, triangles, sim_kwargs, occluders)
        self.blister_displacement = bool(blister_displacement)
        self.plot_path = plot_path
        self.result = None
        self.appearance = None
        self.look = None  # the object's look settings (materials.rust.object_look), for the vertex look

    # --- main thread ---------------------------------------------------------------------

    @classmethod
    def prepare(cls, context, obj, sim_kwargs, use_occluders=True, blister_displacement=False,
                plot_path=None):
        """Read `obj` and the occluders as FieldsRun.prepare does. plot_path: where the history
        PNG goes (None: Blender's temporary folder). Raises mesh_io.MeshError."""
        mesh_io.check_writable(obj)
        key = _blister_key(obj)
        muted = key is not None and not key.mute
        if muted:
            key.mute = True
            context.view_layer.update()
        try:
            depsgraph = context.evaluated_depsgraph_get()
            uvs = None
            if mesh_io.uv_map_name(obj.data) is not None:
                # With a UV map the run gives maps too, at the graph's own resolution (the bake's).
                vertices, triangles, uvs = mesh_io.read_evaluated_with_uvs(obj, depsgraph)
            else:
                vertices, triangles = mesh_io.read_evaluated(obj, depsgraph)
            occluders = []
            if use_occluders:
                occluders = mesh_io.read_occluders(context.view_layer, depsgraph, exclude=(obj,))
        finally:
            if muted:
                key.mute = False
                context.view_layer.update()
        if uvs is not None:
            sim_kwargs = dict(sim_kwargs, uvs=uvs, map_resolution=int(obj.corrode.resolution))
        run = cls(obj.name, vertices, triangles, sim_kwargs, occluders,
                  blister_displacement=blister_displacement, plot_path=plot_path)
        run.look = _object_look(obj)
        return run

    def commit(self, objects):
        """Write the plot, the attributes and the shape key; returns the attribute names."""
        import bpy

        obj = self._target(objects)
        values = {attribute: self.result[layer] for attribute, layer in naming.SEAWATER_LAYERS.items()}
        values.update({attribute: self.appearance[key] for attribute, key in naming.LOOK_ATTRIBUTES.items()})
        from ..materials import rust
        count = len(obj.data.vertices)
        for name, array in values.items():  # check everything before the first write
            if np.shape(array) != (count,):
                raise mesh_io.MeshError(f"'{name}' has shape {np.shape(array)}, expected ({count},)")
        from .atmospheric_run import ATMOSPHERIC_ONLY, forget_atmospheric_run

        image = self._write_plot(bpy, obj)
        mesh_io.write_point_attributes(obj.data, values, remove=ATMOSPHERIC_ONLY)
        forget_atmospheric_run(bpy, obj)
        if "maps" in self.result:
            map_images.write(bpy, obj, self.result["maps"], naming.SEAWATER_MAP_IMAGES)
        rust.write_color(obj.data, self.result["color"], self.result["age"])  # alpha: coverage
        # Age: the iteration it rusted at; the layer grows about linearly under water (physics.md).
        rust.set_run_properties(obj, end=self.sim_kwargs.get("iterations", self.summary()["iterations"]),
                                age_counts_back=False, growth_exponent=1.0)
        key = _blister_key(obj)
        if self.blister_displacement:
            offsets = mesh_io.local_offsets(obj, self.result["blister_height"])
            mesh_io.write_offset_shape_key(obj, naming.BLISTER_SHAPE_KEY, offsets)
        elif key is not None:  # a stale key of an earlier run with displacement
            obj.shape_key_remove(key)
        obj.corrode.history_image = image
        return list(values) + [naming.COLOR_ATTRIBUTE]

    def history(self):
        """The run's history with the graph's node count, as corrode.sim.history_plot takes it."""
        history = dict(self.result["history"])
        history.setdefault("nodes", int(self.result["graph_nodes"]))
        return history

    def summary(self):
        """Key figures of the finished run: iterations, graph nodes, spacing, final coverage."""
        rusted = np.asarray(self.result["history"]["rusted_nodes"], dtype=np.float64)
        nodes = max(1, int(self.result["graph_nodes"]))
        last = rusted[-1] / nodes if rusted.size else np.zeros(len(naming.RUST_TYPES))
        return {"iterations": int(rusted.shape[0]), "nodes": nodes,
                "spacing": float(self.result["spacing"]),
                "coverage": {name: float(v) for name, v in zip(naming.RUST_TYPES, last)}}

    def _write_plot(self, bpy, obj):
        from ..sim import history_plot

        path = self.plot_path
        if not path:
            safe = "".join(c if c.isalnum() or c in "-_" else "_" for c in obj.name)
            path = os.path.join(bpy.app.tempdir or os.path.abspath("."), f"corrode_history_{safe}.png")
        path = os.path.abspath(bpy.path.abspath(path))
        folder = os.path.dirname(path)
        if folder:
            os.makedirs(folder, exist_ok=True)
        history_plot.write_png(self.history(), path)
        name = naming.history_image_name(obj.name)
        # The earlier run's plot by the object's pointer (a long object name makes a name Blender
        # cuts to 63 bytes, which the lookup by name would not find), then by name.
        previous = obj.corrode.history_image
        obj.corrode.history_image = None
        if previous is not None and previous.users == 0:
            bpy.data.images.remove(previous)
        old = bpy.data.images.get(name)
        if old is not None:
            bpy.data.images.remove(old)
        image = bpy.data.images.load(path, check_existing=False)
        image.name = name
        image.pack()
        summary = self.summary()
        image["corrode_iterations"] = summary["iterations"]
        image["corrode_nodes"] = summary["nodes"]
        image["corrode_spacing"] = summary["spacing"]
        for rust_type, share in summary["coverage"].items():
            image[f"corrode_coverage_{rust_type}"] = share
        self.plot_path = path
        return image

    # --- any thread ------------------------------------------------------------------------

    def _simulate(self, sim):
        result = sim.simulate_seawater(self.vertices, self.triangles, occluders=self.occluders,
                                       progress=self._progress, **self.sim_kwargs)
        if self._cancel.is_set():
            raise sim.Cancelled("cancelled")
        self.stage = "appearance"
        n = len(self.vertices)
        for layer in naming.SEAWATER_LAYERS.values():
            array = np.asarray(result[layer])
            if array.shape != (n,) or not np.isfinite(array).all():
                raise ValueError(f"layer {layer} has shape {array.shape} or non-finite values")
        if np.shape(result["color"]) != (n, 3):
            raise ValueError(f"colour has shape {np.shape(result['color'])}, expected ({n}, 3)")
        if "maps" in result:
            map_images.check(result["maps"], naming.SEAWATER_MAP_IMAGES)
        appearance = sim.look.vertex_look(self.vertices, result, look=self.look)
        self.result, self.appearance = result, appearance

    def _discard(self):
        self.result = self.appearance = None


def _object_look(obj):
    from ..materials import rust

    return rust.object_look(obj)


def _blister_key(obj):
    keys = obj.data.shape_keys if obj.type == 'MESH' else None
    return keys.key_blocks.get(naming.BLISTER_SHAPE_KEY) if keys is not None else None
