"""The Corrode Rust materials (addon/corrode/materials/rust.py, shaders/rust_*.json): the groups
and materials build without duplicates, an Attribute node of type OBJECT reads the object custom
properties the runs set (numbers and colours), and small deterministic Cycles renders
(orthographic camera looking down, so every pixel is a known point) show rust only where it is,
clean steel at Time = 0, the final state at Time = End, the Look panel's settings taking effect
at once, holes see-through, and the baked variant loading upright, agreeing with the attribute
variant on the maps the native baker makes of the same rust, and cutting holes where its opacity
map says."""

import math
import os
import struct
import sys
import zlib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import corrode_testing as ct  # noqa: E402

import bpy  # noqa: E402
import numpy as np  # noqa: E402

SIZE = 64
SAMPLES = 16
RUST_RGB = (0.30, 0.075, 0.025)
GREEN = (0.0, 1.0, 0.0)


def _rust():
    return ct.submodule("materials.rust")


# --- scene and renders ----------------------------------------------------------------------------

def _grid(name="Plate", cuts=16, size=2.0):
    """A size x size plane in world XY with a [0, 1]^2 UV map (u along +X, v along +Y)."""
    step = size / cuts
    verts = [(-size / 2 + i * step, -size / 2 + j * step, 0.0) for j in range(cuts + 1) for i in range(cuts + 1)]
    faces = [(j * (cuts + 1) + i, j * (cuts + 1) + i + 1, (j + 1) * (cuts + 1) + i + 1, (j + 1) * (cuts + 1) + i)
             for j in range(cuts) for i in range(cuts)]
    obj = ct.mesh_object(name, verts, faces)
    layer = obj.data.uv_layers.new(name="UVMap")
    co = np.array([obj.data.vertices[l.vertex_index].co[:2] for l in obj.data.loops])
    layer.data.foreach_set("uv", (co / size + 0.5).astype(np.float32).reshape(-1))
    return obj


def _scene(half_width=1.0, height=5.0, backdrop=False):
    """Orthographic camera looking down -Z over [-w, w]^2, grey world, a slanted sun; optionally a
    green emitting backdrop below (what shows through holes)."""
    scene = bpy.context.scene
    camera = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    camera.data.type = 'ORTHO'
    camera.data.ortho_scale = 2 * half_width
    camera.location = (0, 0, height)
    scene.collection.objects.link(camera)
    scene.camera = camera
    sun = bpy.data.objects.new("Sun", bpy.data.lights.new("Sun", 'SUN'))
    sun.data.energy = 3.0
    sun.rotation_euler = (math.radians(35), math.radians(20), 0)
    scene.collection.objects.link(sun)
    world = scene.world or bpy.data.worlds.new("World")
    scene.world = world
    world.use_nodes = True
    background = world.node_tree.nodes.get("Background")
    background.inputs["Color"].default_value = (0.5, 0.5, 0.5, 1.0)
    background.inputs["Strength"].default_value = 1.0
    if backdrop:
        bpy.ops.mesh.primitive_plane_add(size=8 * half_width, location=(0, 0, -0.5))
        plane = bpy.context.object
        plane.name = "Backdrop"
        material = bpy.data.materials.new("Backdrop")
        material.use_nodes = True
        tree = material.node_tree
        tree.nodes.clear()
        emission = tree.nodes.new("ShaderNodeEmission")
        emission.inputs["Color"].default_value = GREEN + (1.0,)
        output = tree.nodes.new("ShaderNodeOutputMaterial")
        tree.links.new(emission.outputs[0], output.inputs["Surface"])
        plane.data.materials.append(material)
    render = scene.render
    render.engine = 'CYCLES'
    render.resolution_x = render.resolution_y = SIZE
    render.resolution_percentage = 100
    render.film_transparent = False
    render.image_settings.file_format = 'OPEN_EXR'
    render.image_settings.color_depth = '32'
    scene.view_settings.view_transform = 'Standard'
    scene.cycles.samples = SAMPLES
    scene.cycles.seed = 7
    scene.cycles.use_animated_seed = False
    scene.cycles.use_denoising = False
    scene.cycles.device = 'CPU'
    if hasattr(scene.cycles, "use_adaptive_sampling"):
        scene.cycles.use_adaptive_sampling = False
    return scene


def _render(name, png=False):
    """Linear RGB (SIZE, SIZE, 3) float, row 0 at the bottom (y = -w), column 0 at x = -w."""
    scene = bpy.context.scene
    path = os.path.join(ct.outdir(), f"material_{name}.exr")
    scene.render.filepath = path
    bpy.ops.render.render(write_still=True)
    image = bpy.data.images.load(path, check_existing=False)
    pixels = np.empty(SIZE * SIZE * 4, dtype=np.float32)
    image.pixels.foreach_get(pixels)
    bpy.data.images.remove(image)
    return pixels.reshape(SIZE, SIZE, 4)[..., :3]


def _pixel_xy(half_width=1.0):
    """World (x, y) of every pixel centre, as (SIZE, SIZE) arrays indexed [row, column]."""
    centres = (np.arange(SIZE) + 0.5) / SIZE * 2 * half_width - half_width
    return np.meshgrid(centres, centres)  # x varies along columns, y along rows


def _diff(a, b):
    return np.abs(a - b).max(axis=-1)


# --- hand-made rust ---------------------------------------------------------------------------

def _front(xyz, rusted, cap=None):
    """Signed distance (m) to the boundary between rusted and clean vertices, > 0 on rust, as a
    run gives rust_front (here: to the nearest vertex of the other kind, less half a grid step),
    capped as a run's (sim.look.FRONT_CAP)."""
    cap = ct.submodule("sim.look").FRONT_CAP if cap is None else cap
    rusted = np.asarray(rusted, dtype=bool)
    if rusted.all() or not rusted.any():
        return np.where(rusted, cap, -cap).astype(np.float32)
    d = np.linalg.norm(xyz[:, None, :] - xyz[None, :, :], axis=2)
    other = np.where(rusted[:, None] != rusted[None, :], d, np.inf).min(axis=1)
    step = np.sort(d, axis=1)[:, 1].min()
    return np.where(rusted, 1, -1) * np.clip(other - step / 2, 0, cap).astype(np.float32)


def _paint(obj, rusted, age, hole=None, rgb=RUST_RGB, end=10.0, counts_back=False):
    """Write the attributes a run would: the rust's colour, 0.3 mm of layer over 0.1 mm lost, its
    front, its age where `rusted` (fresh rust's colour and age -1 elsewhere); the object properties."""
    rust = _rust()
    mesh_io = ct.submodule("blender.mesh_io")
    n = len(obj.data.vertices)
    rusted = np.asarray(rusted, dtype=bool)
    color = np.tile(np.array((0.4246, 0.14, 0.0312), dtype=np.float32), (n, 1))
    color[rusted] = rgb
    values = {
        "rust_front": _front(_positions(obj), rusted),
        "rust_thickness": np.where(rusted, 3e-4, 0.0).astype(np.float32),
        "rust_loss": np.where(rusted, 1e-4, 0.0).astype(np.float32),
        "rust_age": np.where(rusted, age, -1.0).astype(np.float32),
    }
    if hole is not None:
        values["rust_hole"] = np.where(rusted, hole, 0.0).astype(np.float32)
    mesh_io.write_point_attributes(obj.data, values)
    rust.write_color(obj.data, color, values["rust_age"])
    rust.set_run_properties(obj, end=end, age_counts_back=counts_back)


def _positions(obj):
    return ct.world_positions(obj)


def _time(material, value):
    _rust().time_socket(material).default_value = value


# --- tests ----------------------------------------------------------------------------------------

def test_groups_and_material_build_once():
    rust = _rust()
    obj = _grid()
    for _ in range(3):
        material = rust.show(obj)
    assert [m.name for m in bpy.data.materials] == ["Corrode Rust"], [m.name for m in bpy.data.materials]
    groups = sorted(g.name for g in bpy.data.node_groups)
    assert groups == ["Corrode Rust Look", "Corrode Rust Surface", "Corrode Rust Time"], groups
    nodes = material.node_tree.nodes
    for name in (rust.LOOK_NODE, rust.TIME_NODE, rust.GROUP_NODE, rust.OUTPUT_NODE):
        assert name in nodes, (name, nodes.keys())
    for node in nodes:
        if node.bl_idname == "ShaderNodeGroup":
            assert node.node_tree is not None and not [s for s in node.inputs if s.name == ""], node.name
    # Every group input the material should feed is linked; Time stays free to keyframe.
    linked = {s.name for s in nodes[rust.LOOK_NODE].inputs if s.is_linked}
    assert {"Position", "Rust Color", "Front", "Thickness", "Loss", "Through", "Pit", "Crack", "Blister", "Deposit",
            "Onset", "End", "Growth Exponent", "Steel Color", "Steel Roughness", "Relief", "Feature Scale",
            "Tone"} <= linked, linked
    assert not rust.time_socket(material).is_linked
    output = nodes[rust.OUTPUT_NODE]
    assert output.inputs["Surface"].is_linked and output.inputs["Displacement"].is_linked
    # Typed values survive a rebuild; keyframes on Time stay attached.
    _time(material, 3.5)
    socket = rust.time_socket(material)
    socket.keyframe_insert("default_value", frame=1)
    rust.show(obj)
    assert math.isclose(rust.time_socket(material).default_value, 3.5)
    action = material.node_tree.animation_data.action
    path = rust.time_socket(material).path_from_id("default_value")
    assert action.fcurves.find(path) is not None, (path, [f.data_path for f in action.fcurves])
    # Every group built from its definition is complete: each link resolved (no KeyError above).
    for group in bpy.data.node_groups:
        assert all(link.is_valid for link in group.links), group.name
    rust.hide(obj)
    assert len(obj.data.materials) == 0


def test_run_writes_coverage_alpha_and_object_properties():
    obj = ct.torus()
    ct.add_current(obj, direction=(1, 0, 0))
    obj.corrode.iterations = 25
    ct.make_active(obj)
    assert bpy.ops.corrode.simulate('EXEC_DEFAULT') == {'FINISHED'}
    rgba = ct.submodule("blender.mesh_io").read_point_colors(obj.data, "rust_color")
    age = ct.values(obj.data, "rust_age")
    assert np.array_equal(rgba[:, 3], (age >= 0).astype(np.float32))
    assert 0 < rgba[:, 3].mean() < 1
    assert obj["corrode_time_end"] == 25 and obj["corrode_age_counts_back"] == 0
    assert obj["corrode_metres_per_unit"] == 1.0 and obj["corrode_growth_exponent"] == 1.0
    assert obj["corrode_steel"] == "weathered" and obj["corrode_look_relief"] == 1.0
    assert len(obj["corrode_steel_color"]) == 3
    # The look's state: the front is positive on rust, negative on clean metal; rust has a layer.
    front, thickness = ct.values(obj.data, "rust_front"), ct.values(obj.data, "rust_thickness")
    rusted = age >= 0
    assert (front[rusted] > 0).all() and (front[~rusted] < 0).all()
    assert (thickness[rusted] > 0).all() and (thickness[~rusted] == 0).all()
    assert (rgba[rusted, 0] > rgba[rusted, 2]).all()  # the rust's own colour: red-brown
    # A rerun replaces the properties.
    obj.corrode.iterations = 12
    assert bpy.ops.corrode.simulate('EXEC_DEFAULT') == {'FINISHED'}
    assert obj["corrode_time_end"] == 12


def test_object_attribute_reads_a_custom_property():
    obj = _grid(cuts=2)
    obj["corrode_test_value"] = 0.25
    material = bpy.data.materials.new("Probe")
    material.use_nodes = True
    tree = material.node_tree
    tree.nodes.clear()
    attribute = tree.nodes.new("ShaderNodeAttribute")
    attribute.attribute_type = 'OBJECT'
    attribute.attribute_name = "corrode_test_value"
    emission = tree.nodes.new("ShaderNodeEmission")
    output = tree.nodes.new("ShaderNodeOutputMaterial")
    tree.links.new(attribute.outputs["Fac"], emission.inputs["Strength"])
    tree.links.new(emission.outputs[0], output.inputs["Surface"])
    obj.data.materials.append(material)
    _scene()
    bpy.context.scene.world.node_tree.nodes["Background"].inputs["Strength"].default_value = 0.0
    pixels = _render("object_attribute")
    assert np.allclose(pixels[8:-8, 8:-8], 0.25, atol=0.01), (pixels.min(), pixels.max())
    # A three-number property reads as a colour (the steel's colour the material takes).
    obj["corrode_test_color"] = [0.1, 0.2, 0.3]
    attribute.attribute_name = "corrode_test_color"
    tree.links.new(attribute.outputs["Color"], emission.inputs["Color"])
    emission.inputs["Strength"].default_value = 1.0
    tree.links.remove(emission.inputs["Strength"].links[0])
    pixels = _render("object_attribute_color")
    assert np.allclose(pixels[8:-8, 8:-8], (0.1, 0.2, 0.3), atol=0.01), pixels[8:-8, 8:-8].mean((0, 1))


def _painted_plate(**paint):
    obj = _grid()
    xyz = _positions(obj)
    rusted = (xyz[:, 0] < -0.01) & (xyz[:, 1] > -0.51)
    age = np.where(xyz[:, 1] > 0, 2.0, 8.0)
    _paint(obj, rusted, age, **paint)
    return obj, rusted


def _regions():
    x, y = _pixel_xy()
    inside = (x < -0.3) & (y > -0.2)       # well inside the rust (its boundary band avoided)
    outside = (x > 0.3) | (y < -0.8)       # well outside
    return x, y, inside, outside


def test_rust_renders_where_it_is_and_time_sweeps_it():
    rust = _rust()
    obj, rusted = _painted_plate()
    _scene()
    material = rust.show(obj)
    final = _render("plate_final")
    _time(material, 0.0)
    at_zero = _render("plate_time_0")
    _time(material, 10.0)
    at_end = _render("plate_time_end")
    _time(material, 5.0)
    halfway = _render("plate_time_5")
    _time(material, 1.0e6)
    # The clean plate: same mesh, nothing rusted.
    _paint(obj, np.zeros(len(obj.data.vertices), dtype=bool), -1.0)
    clean = _render("plate_clean")
    x, y, inside, outside = _regions()
    d = _diff(final, clean)
    assert d[inside].mean() > 0.1, d[inside].mean()
    assert np.percentile(d[outside], 99) < 0.02, np.percentile(d[outside], 99)
    # Rust looks like rust: redder than the iron around it.
    assert (final[inside, 0] - final[inside, 2]).mean() > 0.05, final[inside].mean(0)
    assert _diff(at_zero, clean).max() < 1e-3, _diff(at_zero, clean).max()
    assert _diff(at_end, final).max() < 1e-3, _diff(at_end, final).max()
    # At 5 the rust that formed at 2 (y > 0) is there, younger and thinner than at the end; the
    # rust that formed at 8 (y < 0) is not there yet.
    early, late = inside & (y > 0.2), (x < -0.3) & (y < -0.2) & (y > -0.3)
    assert _diff(halfway, clean)[early].mean() > 0.05
    assert _diff(halfway, final)[early].mean() > 0.005
    assert _diff(halfway, clean)[late].max() < 1e-3


def test_look_settings_change_the_render_at_once():
    """The Look panel's settings reach the render through the shown material, with no rebuild:
    older tone darkens the rust, mill scale darkens the bare steel."""
    rust = _rust()
    obj, rusted = _painted_plate()
    _scene()
    rust.show(obj)
    as_run = _render("look_as_run")
    obj.corrode.look_tone = 1.0
    older = _render("look_tone_older")
    obj.corrode.look_steel = 'MILL_SCALE'
    mill_scale = _render("look_mill_scale")
    x, y, inside, outside = _regions()
    assert older[inside].mean() < 0.8 * as_run[inside].mean(), (older[inside].mean(), as_run[inside].mean())
    assert _diff(older, as_run)[outside].max() < 1e-3
    assert mill_scale[outside].mean() < 0.5 * older[outside].mean(), (mill_scale[outside].mean(),
                                                                       older[outside].mean())


def test_time_counts_back_for_the_atmospheric_age():
    rust = _rust()
    obj, rusted = _painted_plate(counts_back=True)
    _scene()
    material = rust.show(obj)
    final = _render("back_final")
    _time(material, 5.0)
    halfway = _render("back_time_5")
    _time(material, 0.0)
    at_zero = _render("back_time_0")
    x, y, inside, outside = _regions()
    # Age counts back from End = 10: the age-8 rust (y < 0) began at 2, the age-2 rust at 8.
    began_early, began_late = (x < -0.3) & (y < -0.2) & (y > -0.3), inside & (y > 0.2)
    assert _diff(halfway, at_zero)[began_early].mean() > 0.05
    assert _diff(halfway, at_zero)[began_late].max() < 1e-3
    assert _diff(at_zero, final)[inside].mean() > 0.1


def test_hole_is_see_through():
    rust = _rust()
    obj = _grid()
    xyz = _positions(obj)
    rusted = xyz[:, 0] < -0.01
    hole = (xyz[:, 0] < -0.4).astype(np.float32)
    _paint(obj, rusted, 3.0, hole=hole)
    _scene(backdrop=True)
    material = rust.show(obj)
    pixels = _render("hole")
    x, y = _pixel_xy()
    frame = (np.abs(x) < 0.95) & (np.abs(y) < 0.95)  # the plate's own edge shows the backdrop
    through, solid = frame & (x < -0.7), frame & (x > 0.2)
    assert (pixels[through, 1] > 0.9).all() and (pixels[through, 0] < 0.05).all(), pixels[through].mean(0)
    assert (pixels[solid, 1] - pixels[solid, 0]).max() < 0.1, pixels[solid].mean(0)
    _time(material, 0.0)  # no rust yet, no hole yet
    closed = _render("hole_time_0")
    assert (closed[through, 1] - closed[through, 0]).max() < 0.1


def test_seawater_run_renders_rust_only_where_rusted():
    rust = _rust()
    obj = ct.torus(segments=64, rings=24)
    ct.add_current(obj, direction=(1, 0, 0))
    ct.add_current(obj, direction=(0, 1, -0.5), intensity=0.7)
    obj.corrode.iterations = 30
    obj.corrode.blister_displacement = False  # the clean render below keeps the same geometry
    ct.make_active(obj)
    assert bpy.ops.corrode.simulate('EXEC_DEFAULT') == {'FINISHED'}
    _scene(half_width=1.3)
    material = rust.show(obj)
    rusted_render = _render("torus_final")
    _time(material, 0.0)
    at_zero = _render("torus_time_0")
    _time(material, float(obj["corrode_time_end"]))
    at_end = _render("torus_time_end")
    _time(material, 1.0e6)
    age = ct.values(obj.data, "rust_age").copy()
    # The clean torus: the same object with its rust removed.
    mesh_io = ct.submodule("blender.mesh_io")
    n = len(obj.data.vertices)
    mesh_io.write_point_attributes(obj.data, {
        "rust_age": np.full(n, -1.0, np.float32), "rust_front": np.full(n, -ct.submodule("sim.look").FRONT_CAP, np.float32),
        "rust_thickness": np.zeros(n, np.float32), "rust_loss": np.zeros(n, np.float32),
        "rust_blister": np.zeros(n, np.float32), "rust_pit": np.zeros(n, np.float32),
        "rust_crack": np.zeros(n, np.float32), "rust_deposit": np.zeros(n, np.float32)})
    clean = _render("torus_clean")
    # Which pixels see rust: the top surface point of every pixel, and its nearest vertices.
    x, y = _pixel_xy(1.3)
    r = np.hypot(x, y)
    on_torus = np.abs(r - 1.0) < 0.2
    z = np.sqrt(np.clip(0.25 ** 2 - (r - 1.0) ** 2, 0, None))
    points = np.stack([x[on_torus], y[on_torus], z[on_torus]], axis=1)
    xyz = ct.world_positions(obj)
    distance = np.linalg.norm(points[:, None, :] - xyz[None, :, :], axis=2)
    nearest = np.argsort(distance, axis=1)[:, :6]
    all_rust = (age[nearest] >= 0).all(axis=1)
    all_clean = (age[nearest] < 0).all(axis=1)
    assert all_rust.sum() > 20 and all_clean.sum() > 20, (all_rust.sum(), all_clean.sum())
    d = _diff(rusted_render, clean)[on_torus]
    assert np.median(d[all_rust]) > 0.05, np.median(d[all_rust])
    assert np.median(d[all_clean]) < 0.01 and (d[all_clean] > 0.05).mean() < 0.1, \
        (np.median(d[all_clean]), (d[all_clean] > 0.05).mean())
    assert _diff(at_zero, clean).max() < 1e-3, _diff(at_zero, clean).max()
    assert _diff(at_end, rusted_render).max() < 1e-3, _diff(at_end, rusted_render).max()


# --- baked maps -------------------------------------------------------------------------------------

def _write_png16(path, rows_top_first):
    """A 16-bit PNG (grey or RGB) of values in [0, 1]; rows_top_first[0] is the top row."""
    data = np.clip(np.asarray(rows_top_first, dtype=np.float64), 0, 1)
    height, width = data.shape[:2]
    channels = 1 if data.ndim == 2 else data.shape[2]
    raw = b"".join(b"\x00" + np.round(row * 65535).astype(">u2").tobytes() for row in data.reshape(height, width * channels))

    def chunk(kind, payload):
        return struct.pack(">I", len(payload)) + kind + payload + struct.pack(">I", zlib.crc32(kind + payload) & 0xFFFFFFFF)

    header = struct.pack(">IIBBBBB", width, height, 16, 0 if channels == 1 else 2, 0, 0, 0)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def _write_exr(path, rows_bottom_first):
    """A float EXR through Blender's image API (row 0 of the array is Blender's bottom row)."""
    data = np.asarray(rows_bottom_first, dtype=np.float32)
    height, width = data.shape[:2]
    rgba = np.ones((height, width, 4), dtype=np.float32)
    rgba[..., :3] = data[..., None] if data.ndim == 2 else data
    image = bpy.data.images.new("exr_writer", width, height, alpha=True, float_buffer=True)
    image.colorspace_settings.name = 'Non-Color'
    image.pixels.foreach_set(rgba.reshape(-1))
    scene = bpy.context.scene
    settings = scene.render.image_settings
    settings.file_format, settings.color_depth, settings.color_mode = 'OPEN_EXR', '32', 'RGBA'
    image.save_render(path, scene=scene)
    bpy.data.images.remove(image)


def _srgb(linear):
    linear = np.asarray(linear, dtype=np.float64)
    return np.where(linear <= 0.0031308, 12.92 * linear, 1.055 * np.power(linear, 1 / 2.4) - 0.055)


STEEL_RGB, STEEL_ROUGHNESS = (0.23, 0.215, 0.20), 0.55


def _maps(folder, rust_rgb=RUST_RGB, hole_left=False):
    """Hand-made maps of the painted plate: rust where u < 0.5 and v > 0.245 (x < 0, y > -0.51)."""
    os.makedirs(folder, exist_ok=True)
    res = 64
    v, u = np.meshgrid((np.arange(res) + 0.5) / res, (np.arange(res) + 0.5) / res, indexing="ij")  # row 0: v low
    rusted = (u < 0.5) & (v > 0.245)
    young = v > 0.5
    color = np.where(rusted[..., None], rust_rgb, STEEL_RGB)
    roughness = np.where(rusted, 0.85, STEEL_ROUGHNESS)
    metallic = np.where(rusted, 0.0, 1.0)
    age = np.where(rusted, np.where(young, 2.0, 8.0), -1.0)
    opacity = np.where(rusted & (u < 0.3) & hole_left, 0.0, 1.0)
    normal = np.broadcast_to((0.5, 0.5, 1.0), (res, res, 3))
    paths = {}
    for kind, values in (("base_color", _srgb(color)), ("roughness", roughness), ("metallic", metallic),
                         ("normal", normal), ("opacity", opacity)):
        paths[kind] = os.path.join(folder, f"Plate_{kind}.png")
        _write_png16(paths[kind], values[::-1])  # PNG rows top first: Blender's last row first
    paths["age"] = os.path.join(folder, "Plate_age.exr")
    _write_exr(paths["age"], age)
    return paths


def test_baked_variant_loads_upright_and_matches_the_attributes():
    """The maps the native baker makes of the painted plate, on the baked material, render as the
    attribute material does: the same look, evaluated by the baker and by Blender's nodes."""
    rust = _rust()
    obj, rusted = _painted_plate()
    _scene()
    material = rust.show(obj)
    attribute_final = _render("attr_final")
    _time(material, 5.0)
    at_five = _render("attr_time_5")
    _time(material, 1.0e6)
    folder = os.path.join(ct.outdir(), "material_maps")
    ct.make_active(obj)
    for _ in range(2):
        assert bpy.ops.corrode.bake(directory=folder, resolution=1024) == {'FINISHED'}
    baked = obj.material_slots[0].material
    assert baked.name == "Corrode Rust Plate"
    assert [m.name for m in bpy.data.materials].count("Corrode Rust Plate") == 1
    nodes = baked.node_tree.nodes
    for kind in ("roughness", "metallic", "normal", "opacity", "age"):
        assert nodes[f"Corrode {kind}"].image.colorspace_settings.name == "Non-Color", kind
    assert nodes["Corrode Normal Map"].space == 'TANGENT' and nodes["Corrode Normal Map"].uv_map == "UVMap"
    assert all(s.material == baked and s.link == 'OBJECT' for s in obj.material_slots)
    baked_final = _render("baked_final")
    x, y, inside, outside = _regions()
    away = (inside | outside) & (np.abs(x) < 0.95) & (np.abs(y) < 0.95)  # not the plate's own edge
    d = _diff(baked_final, attribute_final)[away]
    # A pixel sees 16 samples of millimetre detail: the two agree on average and pixel by pixel
    # within the samples' spread (the normal map against the bump of the same height).
    assert abs(baked_final[inside].mean() - attribute_final[inside].mean()) < 0.01, \
        (baked_final[inside].mean(0), attribute_final[inside].mean(0))
    assert np.percentile(d, 90) < 0.03, np.percentile(d, 90)
    # Upright: the rust region's bottom edge is at y = -0.51 (a flipped map would put it at +0.51).
    band = (x < -0.3) & (y > -0.45) & (y < 0.4)
    assert (baked_final[band, 0] - baked_final[band, 2]).mean() > 0.02
    # ... and the steel outside it is the steel the attributes draw there (no rust moved onto it).
    warmth = lambda image: image[outside, 0] - image[outside, 2]  # noqa: E731
    assert abs(warmth(baked_final).mean() - warmth(attribute_final).mean()) < 0.005, \
        (warmth(baked_final).mean(), warmth(attribute_final).mean())
    # Time on the baked maps: the rust that formed at 8 (y < 0) is not there at 5; the steel shows
    # (plain steel of the object's condition, without the grain the look draws on it).
    rust.time_socket(baked).default_value = 5.0
    baked_five = _render("baked_time_5")
    late = (x < -0.3) & (y < -0.2) & (y > -0.3)
    assert _diff(baked_five, at_five)[late].mean() < 0.015, _diff(baked_five, at_five)[late].mean()
    assert _diff(baked_five, baked_final)[late].mean() > 0.05
    rust.time_socket(baked).default_value = 1.0e6
    # A re-bake after another run replaces the pixels of the loaded images, no new images.
    images = len([i for i in bpy.data.images if i.filepath])
    _paint(obj, rusted, 3.0, rgb=(0.02, 0.02, 0.2))
    assert bpy.ops.corrode.bake(directory=folder, resolution=1024) == {'FINISHED'}
    assert len([i for i in bpy.data.images if i.filepath]) == images
    rebaked = _render("rebaked")
    assert (rebaked[inside, 2] - rebaked[inside, 0]).mean() > 0.01, rebaked[inside].mean(0)
    rust.hide(obj)
    assert len(obj.data.materials) == 0


def test_baked_opacity_cuts_holes():
    rust = _rust()
    obj, _ = _painted_plate()
    _scene(backdrop=True)
    rust.show_baked(obj, _maps(os.path.join(ct.outdir(), "material_maps_hole"), hole_left=True))
    pixels = _render("baked_hole")
    x, y = _pixel_xy()
    frame = (np.abs(x) < 0.95) & (np.abs(y) < 0.95)
    through = frame & (x < -0.5) & (y > -0.4)
    solid = frame & (x > 0.2)
    assert (pixels[through, 1] > 0.9).all() and (pixels[through, 0] < 0.05).all(), pixels[through].mean(0)
    assert (pixels[solid, 1] - pixels[solid, 0]).max() < 0.1


ct.main(globals())
