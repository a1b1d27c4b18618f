"""One bake (corrode.bake), on the machinery of fields_run.

    CORRODE_OT_bake (ui/bake_operators.py; invoke -> worker thread + modal timer, or execute)
      -> BakeRun.prepare()  reads the evaluated mesh in object space with the UVs, split normals
                            and MikkTSpace tangents of every corner, the rust_* layers and, after
                            an atmospheric run, its texel maps (bake_geometry, bpy)
      -> BakeRun.run()      corrode.sim.bake_maps into the chosen folder (no bpy)
      -> BakeRun.commit()   loads the maps and switches the object to the baked Corrode Rust
                            material (or the plain export material) on them; the report goes
                            on Object.corrode[BAKE_REPORT_KEY].

Files go only into the folder the user chose, named from the object's name made safe; a folder
holding the last bake of another object whose name makes the same file names is refused. The
native baker writes each file only once it is complete, so a cancelled or failed bake changes
neither the object nor the maps of an earlier bake that were already loaded.
"""

import os
import time

from . import bake_geometry, mesh_io
from .fields_run import SimulationRun

BAKE_REPORT_KEY = "bake_report"  # ID property on Object.corrode: the last bake's files and figures


def resolve_directory(path, blend_path):
    """The absolute folder for `path` ('//' is relative to the saved .blend). Raises MeshError."""
    text = str(path or "").strip()
    if not text:
        raise mesh_io.MeshError("Choose a folder for the baked maps")
    if text.startswith("//"):
        if not blend_path:
            raise mesh_io.MeshError(f"The folder '{text}' is relative to the .blend file, which has "
                                    "never been saved: save it first or choose an absolute folder")
        text = os.path.join(os.path.dirname(blend_path), text[2:])
    return os.path.normpath(os.path.abspath(text))


def _check_no_other_maps(obj, directory):
    """Raise MeshError when another object's last bake went into `directory` under the same file
    names (names such as "Pipe/1" and "Pipe:1" make the same safe file name): baking would
    overwrite the maps that object's material shows."""
    import bpy

    from ..sim.bake import safe_file_name

    stem, folder = safe_file_name(obj.name), os.path.realpath(directory)
    for other in bpy.data.objects:
        if other == obj or other.type != 'MESH' or safe_file_name(other.name) != stem:
            continue
        report = other.corrode.get(BAKE_REPORT_KEY)
        if report is not None and os.path.realpath(str(report.get("folder", ""))) == folder:
            raise mesh_io.MeshError(
                f"'{directory}' holds the maps of '{other.name}', whose files are named like "
                f"those of '{obj.name}' ({stem}_*): choose another folder")


class BakeRun(SimulationRun):
    kind = "bake"

    def __init__(self, object_name, vertices, triangles, bake_kwargs, uvs, normals, tangents, layers,
                 material='RENDER'):
        super().__init__(object_name, vertices, triangles, bake_kwargs, occluders=[])
        self.material = material
        self.uvs = uvs
        self.normals = normals
        self.tangents = tangents
        self.layers = layers
        self.maps = None
        self.seconds = 0.0

    # --- main thread ---------------------------------------------------------------------

    @classmethod
    def prepare(cls, context, obj, directory, resolution=1024, margin=8, formats=("exr",), preset=None,
                use_texel_maps=True, material='RENDER'):
        """Read `obj` for a bake into `directory` (absolute, see resolve_directory; created when
        missing). material: 'RENDER' (the Corrode Rust material on the maps) or 'EXPORT' (a plain
        Principled BSDF for exporters). Raises mesh_io.MeshError with a message for the user."""
        if material not in ('RENDER', 'EXPORT'):
            raise mesh_io.MeshError(f"Unknown bake material {material!r}")
        depsgraph = context.evaluated_depsgraph_get()
        vertices, triangles, uvs, normals, tangents, _ = bake_geometry.read_geometry(obj, depsgraph)
        layers = bake_geometry.read_layers(obj)
        if use_texel_maps:
            texel_maps = bake_geometry.read_texel_maps(obj)
            if texel_maps:  # per texel, or derived texel by texel from them: not the vertices'
                layers.pop("color", None)
                layers.pop("thickness", None)
                if "blister" in texel_maps:  # a seawater run's maps hold its layers and state
                    for name in ("front", "pit", "crack", "deposit", "blister", "loss", "age"):
                        layers.pop(name, None)
            layers.update(texel_maps)
        if not any(name != "age" for name in layers):
            raise mesh_io.MeshError(f"'{obj.name}' has no rust to bake: run Simulate first")
        if os.path.exists(directory) and not os.path.isdir(directory):
            raise mesh_io.MeshError(f"'{directory}' is a file, not a folder")
        _check_no_other_maps(obj, directory)
        try:
            os.makedirs(directory, exist_ok=True)
        except OSError as exc:
            raise mesh_io.MeshError(f"Cannot create the folder '{directory}': {exc.strerror}") from None
        from ..materials import rust

        # The look the material draws (the object's settings and scale), so both show the same rust.
        kwargs = {"resolution": int(resolution), "margin": int(margin), "directory": directory,
                  "name": obj.name, "formats": tuple(formats), "preset": preset, "look": rust.object_look(obj),
                  "metres_per_unit": rust.metres_per_unit(obj)}
        return cls(obj.name, vertices, triangles, kwargs, uvs, normals, tangents, layers, material)

    def commit(self, objects):
        """Load the maps and show the baked material; returns the kinds of the files written."""
        from ..materials import export_material, rust

        obj = self._target(objects)
        if self.material == 'EXPORT':
            export_material.show_export(obj, self.maps)
        else:
            rust.show_baked(obj, self.maps)
        # The look baked into the maps: the Look panel says when the object's has changed since.
        report = {"seconds": round(self.seconds, 3), "resolution": int(self.sim_kwargs["resolution"]),
                  "folder": self.sim_kwargs["directory"], "look": dict(self.sim_kwargs["look"])}
        seen = set()
        for kind, path in self.maps.items():  # one entry per file ("exr" aliases "layers")
            if path not in seen:
                seen.add(path)
                report[f"file_{kind}"] = os.path.basename(path)
        obj.corrode[BAKE_REPORT_KEY] = report
        return list(self.maps)

    # --- any thread ------------------------------------------------------------------------

    def _simulate(self, sim):
        start = time.perf_counter()
        maps = sim.bake_maps(self.vertices, self.triangles, self.uvs, self.layers,
                             corner_normals=self.normals, corner_tangents=self.tangents,
                             progress=self._progress, **self.sim_kwargs)
        if self._cancel.is_set():
            raise sim.Cancelled("cancelled")
        folder = os.path.realpath(self.sim_kwargs["directory"])
        for kind, path in maps.items():
            if os.path.dirname(os.path.realpath(path)) != folder or not os.path.isfile(path):
                raise ValueError(f"the bake returned '{path}' for {kind}, outside {folder} or missing")
        self.maps = dict(maps)
        self.seconds = time.perf_counter() - start

    def _discard(self):
        self.maps = None

