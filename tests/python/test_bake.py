"""bake_maps: the layers EXR and the PBR set (docs/baking.md), checked with independent readers
(exrheader from OpenEXR's tools, oiiotool from OpenImageIO): channels, ranges, colours, margin
padding, upright rows, tangent-space normals, packing presets, bad input, determinism."""

import filecmp
import json
import os
import re
import shutil
import subprocess

import numpy as np
import pytest

from corrode import _native, sim

import shapes

pytestmark = pytest.mark.skipif(not (shutil.which("exrheader") and shutil.which("oiiotool")),
                                reason="needs exrheader (openexr) and oiiotool (openimageio-tools)")

PBR_KINDS = ("base_color", "roughness", "metallic", "normal", "height", "opacity")
FLAT = {"relief": 0.0}  # no relief but the layer's mean (docs/look.md)


def plane_with_uvs(cells=8):
    vertices, triangles = shapes.plane(size=1.0, cells=cells)
    # u, v from x, y: the left half of the texture holds the plane (u in [0, 0.5]).
    uv_per_vertex = np.stack([(vertices[:, 0] + 0.5) * 0.5, vertices[:, 1] + 0.5], axis=1)
    return vertices, triangles, uv_per_vertex[triangles].astype(np.float32)


def half_rusted(vertices):
    """Seawater-like layers: rust (hematite over magnetite) where x < 0, bare metal elsewhere."""
    rusted = vertices[:, 0] < -0.01
    return {"rust_hematite": np.where(rusted, 0.8, 0.0), "rust_magnetite": np.where(rusted, 0.2, 0.0),
            "rust_age": np.where(rusted, 3.0, -1.0)}


def dump(path):
    """Every channel as a (height, width) array, row 0 = the file's first row, by name; PNG
    samples as oiiotool normalizes them (0..1)."""
    # Unassociated alpha: the unity mask's A is smoothness, not a coverage to multiply by.
    out = subprocess.run(["oiiotool", "--iconfig", "oiio:UnassociatedAlpha", "1", "-v", "--info", "--dumpdata", path],
                         check=True, capture_output=True, text=True).stdout
    names = [n.strip() for n in re.search(r"channel list: (.*)", out).group(1).split(",")]
    pixels = {}
    for x, y, raw, normalized in re.findall(r"Pixel \((\d+), (\d+)\):\s*([-\d.e+ ]+)(?:\(([-\d.e+ ]+)\))?", out):
        pixels[int(y), int(x)] = [float(value) for value in (normalized or raw).split()]
    h = max(k[0] for k in pixels) + 1
    w = max(k[1] for k in pixels) + 1
    data = np.array([[pixels[y, x] for x in range(w)] for y in range(h)])
    return {name: data[:, :, i] for i, name in enumerate(names)}


def stats(path):
    return subprocess.run(["oiiotool", "--stats", path], check=True, capture_output=True, text=True).stdout


def stat_row(text, name):
    return [float(x) for x in re.search(rf"Stats {name}: ([-\d.e+ ]+)", text).group(1).split()]


def bake(tmp_path, layers=None, name="plate", cells=8, **kwargs):
    vertices, triangles, uvs = plane_with_uvs(cells)
    args = dict(resolution=32, margin=2, directory=str(tmp_path), name=name)
    args.update(kwargs)
    return sim.bake_maps(vertices, triangles, uvs, layers if layers is not None else half_rusted(vertices), **args)


def test_exr_has_every_layer_channel_in_range_and_loads_upright(tmp_path):
    vertices, triangles, uvs = plane_with_uvs()
    layers = {"rust_hematite": vertices[:, 0] + 0.5, "rust_loss": (vertices[:, 1] + 0.5) * 1e-3}
    paths = sim.bake_maps(vertices, triangles, uvs, layers, resolution=16, margin=2, directory=str(tmp_path),
                          name="Plate/01 <steel>")
    path = paths["layers"]
    assert path == str(tmp_path / "Plate_01_steel_rust.exr")
    header = subprocess.run(["exrheader", path], check=True, capture_output=True, text=True).stdout
    assert "hematite, 32-bit floating-point" in header and "loss, 32-bit floating-point" in header
    assert "run-length" in header.lower()  # 32-bit interpolated values: RLE (docs/baking.md)
    stats = subprocess.run(["oiiotool", "--stats", path], check=True, capture_output=True, text=True).stdout
    assert re.search(r":\s+16 x\s+16, 2 channel, float", stats)
    assert "NanCount: 0 0" in stats and "InfCount: 0 0" in stats
    channels = dump(path)
    loss, hematite = channels["loss"], channels["hematite"]
    # The file's first scanline is the top of the texture (v near 1): loss grows with v.
    assert loss[0, 2] > loss[-1, 2] > 0
    assert loss.max() <= 1e-3 + 1e-6
    # hematite = u * 2 inside the island (left half): grows along the row.
    assert hematite[5, 1] < hematite[5, 6]
    # The margin fills two texels beyond the island's right border (x = 8, 9), not more.
    assert (hematite[:, 8] > 0).all() and (hematite[:, 9] > 0).all()
    assert (hematite[:, 11] == 0).all()


def test_every_map_opens_in_independent_readers_with_its_channels_and_range(tmp_path):
    paths = bake(tmp_path, formats=("exr", "png"), preset=("gltf", "unreal", "unity"))
    # [0, 1] maps as half floats, height, age and the layers as 32-bit floats.
    expected_exr = {"base_color_exr": ("B, G, R", 16), "roughness_exr": ("Y", 16), "metallic_exr": ("Y", 16),
                    "normal_exr": ("B, G, R", 16), "height_exr": ("Y", 32), "opacity_exr": ("Y", 16),
                    "age": ("Y", 32), "layers": ("age, hematite, magnetite", 32)}
    for kind, (channels, bits) in expected_exr.items():
        header = subprocess.run(["exrheader", paths[kind]], check=True, capture_output=True, text=True).stdout
        found = ", ".join(sorted(re.findall(rf"^\s+(\w+), {bits}-bit floating-point", header, re.M)))
        assert found == channels, (kind, header)
        assert ("run-length" if kind in ("height_exr", "age", "layers") else "zip") in header.lower(), (kind, header)
        text = stats(paths[kind])
        assert re.search(r":\s+32 x\s+32, \d channel, (float|half)", text), text
        assert max(stat_row(text, "NanCount")) == 0 and max(stat_row(text, "InfCount")) == 0
        if kind not in ("height_exr", "age", "layers"):
            assert min(stat_row(text, "Min")) >= 0 and max(stat_row(text, "Max")) <= 1, (kind, text)
    age = stats(paths["age"])
    assert stat_row(age, "Min") == [-1.0] and stat_row(age, "Max") == [3.0]
    expected_png = {"base_color": 3, "roughness": 1, "metallic": 1, "normal": 3, "height": 1, "opacity": 1,
                    "gltf": 3, "unreal": 3, "unity": 4}
    for kind, count in expected_png.items():
        assert paths[kind].endswith(".png")
        text = stats(paths[kind])
        assert re.search(rf":\s+32 x\s+32, {count} channel, uint16 png", text), (kind, text)
    assert os.path.basename(paths["gltf"]) == "plate_metallic_roughness.png"
    assert os.path.basename(paths["unreal"]) == "plate_orm.png"
    assert os.path.basename(paths["unity"]) == "plate_mask.png"
    report = json.load(open(paths["report"]))
    assert report["resolution"] == [32, 32] and report["margin"] == 2
    assert {f["file"] for f in report["files"]} == {os.path.basename(p) for p in paths.values()}
    assert sorted(os.listdir(tmp_path)) == sorted({os.path.basename(p) for p in paths.values()})
    assert paths["exr"] == paths["layers"]


def test_rust_is_rust_coloured_rougher_and_less_metallic(tmp_path):
    paths = bake(tmp_path, formats=("png",))
    colour = dump(paths["base_color"])
    roughness = dump(paths["roughness"])["Y"]
    metallic = dump(paths["metallic"])["Y"]
    # The island spans x in [0, 16); rust where x < 0 on the metal, u < 0.25: texels 0..7.
    rust, clean = (slice(2, 30), slice(1, 5)), (slice(2, 30), slice(11, 15))
    red, green, blue = colour["R"], colour["G"], colour["B"]
    assert (red[rust] > blue[rust] + 0.05).all(), (red[rust] - blue[rust]).min()  # rust brown
    assert (red[rust] > green[rust]).all() and (green[rust] > blue[rust]).all()
    assert np.abs(red[clean] - blue[clean]).max() < 0.05  # bare steel is grey
    assert roughness[rust].min() > roughness[clean].max()
    assert metallic[rust].max() < metallic[clean].min()


def test_margin_texels_outside_the_islands_are_filled(tmp_path):
    paths = bake(tmp_path, margin=3, formats=("exr", "png"))
    for kind in ("roughness", "roughness_exr"):
        roughness = dump(paths[kind])["Y"]
        assert (roughness[:, :16] > 0).all()
        assert (roughness[:, 16:19] > 0).all()   # three texels of padding
        assert (roughness[:, 19:] == 0).all()    # nothing beyond the margin
        # Padding repeats the island's border: within the range of its last columns.
        border = roughness[:, 13:16]
        assert (roughness[:, 16] >= border.min() - 1e-4).all() and (roughness[:, 16] <= border.max() + 1e-4).all()


def test_maps_load_upright_a_top_half_layer_is_in_the_first_rows(tmp_path):
    vertices, triangles, uvs = plane_with_uvs()
    top = np.zeros((16, 16), dtype=np.float32)
    top[8:, :] = 1.0  # texel map rows 8.. are v > 0.5 (row 0 at the bottom)
    layers = {"hematite": top, "age": np.where(top > 0, 0.2, -1.0).astype(np.float32)}  # young: orange
    paths = sim.bake_maps(vertices, triangles, uvs, layers, resolution=32, margin=2, directory=str(tmp_path),
                          name="upright", formats=("exr", "png"), look=FLAT)
    for kind in ("base_color", "base_color_exr"):
        colour = dump(paths[kind])
        redness = colour["R"] - colour["B"]
        assert (redness[:16, 2:14] > 0.05).all(), kind   # first rows of the file: the top
        assert (np.abs(redness[16:, 2:14]) < 0.05).all(), kind
    layer = dump(paths["layers"])["hematite"]
    assert (layer[:15, 2:14] == 1).all() and (layer[17:, 2:14] == 0).all()  # bilinear between


def test_height_ramp_along_u_tilts_normals_towards_minus_x_and_flat_height_is_straight_up(tmp_path):
    vertices, triangles, uvs = plane_with_uvs()
    slope = 0.5  # metres of height per metre along x (= along u)
    everywhere = np.zeros(len(vertices), dtype=np.float32)
    ramp = {"blister": (vertices[:, 0] + 0.5) * slope, "age": everywhere}
    expected_x = -slope / np.sqrt(1 + slope ** 2)
    flat = sim.bake_maps(vertices, triangles, uvs, {"loss": everywhere + 1e-4, "age": everywhere}, resolution=32,
                         margin=2, directory=str(tmp_path), name="flat", formats=("exr", "png"), look=FLAT)
    normal = dump(flat["normal"])
    for channel, value in zip("RGB", (0.5, 0.5, 1.0)):
        assert np.allclose(normal[channel][:, :16], value, atol=1e-4), channel
    tangents = np.zeros((len(triangles), 3, 4), dtype=np.float32)
    tangents[..., 0] = 1
    tangents[..., 3] = 1
    for given in (None, tangents):
        paths = sim.bake_maps(vertices, triangles, uvs, ramp, resolution=32, margin=2, directory=str(tmp_path),
                              name="ramp", formats=("exr",), look=FLAT, corner_tangents=given)
        normal = dump(paths["normal"])
        inside = (slice(1, 31), slice(1, 15))
        assert np.allclose(normal["R"][inside], 0.5 + 0.5 * expected_x, atol=2e-3)
        assert np.allclose(normal["G"][inside], 0.5, atol=2e-3)
        height = dump(paths["height"])["Y"]
        assert height[5, 12] > height[5, 3]  # the ramp itself, rising along u


def test_packing_presets_hold_the_right_channels(tmp_path):
    paths = bake(tmp_path, formats=("png",), preset=("gltf", "unreal", "unity"))
    roughness = dump(paths["roughness"])["Y"]
    metallic = dump(paths["metallic"])["Y"]
    island = (slice(0, 32), slice(0, 16))
    for kind in ("gltf", "unreal"):
        packed = dump(paths[kind])
        assert np.all(packed["R"] == 1)
        assert np.array_equal(packed["G"], roughness) and np.array_equal(packed["B"], metallic)
    unity = dump(paths["unity"])
    assert np.array_equal(unity["R"], metallic) and np.all(unity["G"] == 1)
    assert np.allclose(unity["A"][island], 1 - roughness[island], atol=2e-5)
    mask = unity["B"][island]
    assert set(np.unique(mask)) == {0.0, 1.0}
    assert mask[:, :6].min() == 1 and mask[:, 10:16].max() == 0  # rust where x < 0


def test_texel_maps_at_another_resolution_are_resampled_and_give_opacity_and_height(tmp_path):
    vertices, triangles, uvs = plane_with_uvs()
    loss = np.zeros((8, 8), dtype=np.float32)
    loss[:, :2] = 2e-4
    hole = np.zeros((8, 8), dtype=np.float32)
    hole[:, 0] = 1
    layers = {"loss": loss, "hole": hole, "hematite": (loss > 0).astype(np.float32),
              "coverage": np.ones((8, 8), dtype=np.float32)}
    paths = sim.bake_maps(vertices, triangles, uvs, layers, resolution=32, margin=2, directory=str(tmp_path),
                          name="maps", formats=("exr",), look=FLAT)
    opacity = dump(paths["opacity_exr" if "opacity_exr" in paths else "opacity"])["Y"]
    assert (opacity[:, :4] == 0).all() and (opacity[:, 4:16] == 1).all()
    height = dump(paths["height"])["Y"]
    # The rust's top stands proud of the steel by the layer (hematite: 2.15 / 0.7 x the loss)
    # less the metal lost.
    assert np.isclose(height[10, 2], 2e-4 * (2.15 / 0.7 - 1), rtol=1e-3) and height[10, 14] == 0
    header = subprocess.run(["exrheader", paths["layers"]], check=True, capture_output=True, text=True).stdout
    assert "coverage" not in header and "loss, 32-bit" in header


def test_look_defaults_are_the_native_ones():
    native = _native.look_defaults()
    for key, value in sim.LOOK_DEFAULTS.items():
        assert native[key] == value, key
    assert native["metres_per_unit"] == 1.0


def test_the_report_gives_the_settings_in_force_and_the_png_height_range(tmp_path):
    vertices, _, _ = plane_with_uvs()
    layers = half_rusted(vertices)
    layers["loss"] = np.where(vertices[:, 0] < -0.01, 1e-4, 0.0)
    paths = bake(tmp_path, layers=layers, formats=("exr", "png"), look={"steel": "mill_scale", "tone": 0.5},
                 metres_per_unit=0.5)
    report = json.load(open(paths["report"]))
    assert report["settings"]["look"] == {"steel": "mill_scale", "relief": 1.0, "feature_scale": 1.0, "tone": 0.5,
                                          "growth_exponent": 0.5, "metres_per_unit": 0.5}
    lo, hi = report["height_range"]
    assert lo < hi and hi > 1e-4  # the rust stands proud of the steel
    exr = dump(paths["height_exr"])["Y"][:, :16]
    png = dump(paths["height"])["Y"][:, :16]
    assert np.allclose(lo + png * (hi - lo), exr, atol=(hi - lo) * 1e-4)


def test_a_cancelled_bake_leaves_no_file(tmp_path):
    def stop(fraction, stage):
        return fraction < 0.5

    with pytest.raises(sim.Cancelled):
        bake(tmp_path, formats=("exr", "png"), progress=stop)
    assert os.listdir(tmp_path) == []


def test_the_same_files_on_one_and_two_threads(tmp_path):
    one, two = tmp_path / "one", tmp_path / "two"
    one.mkdir()
    two.mkdir()
    vertices, triangles, uvs = plane_with_uvs(cells=20)
    layers = half_rusted(vertices)
    layers["rust_pit"] = np.where(vertices[:, 1] > 0.2, 0.5, 0.0) * (vertices[:, 0] < 0)
    kwargs = dict(resolution=96, margin=4, name="det", formats=("exr", "png"), preset="unity")
    a = sim.bake_maps(vertices, triangles, uvs, layers, directory=str(one), threads=1, **kwargs)
    b = sim.bake_maps(vertices, triangles, uvs, layers, directory=str(two), threads=2, **kwargs)
    assert a.keys() == b.keys()
    for kind in a:
        if kind != "report":
            assert filecmp.cmp(a[kind], b[kind], shallow=False), kind


@pytest.mark.parametrize("kwargs, message", [
    (dict(resolution=0), "resolution"),
    (dict(resolution=65536), "resolution"),
    (dict(resolution=(16, 16, 16)), "resolution"),
    (dict(margin=-1), "margin"),
    (dict(formats=("tiff",)), "formats"),
    (dict(formats=()), "formats"),
    (dict(preset="unreal5"), "preset"),
    (dict(layers={}), "non-empty"),
    (dict(layers={"rust_hematite": np.zeros(3)}), "shape"),
    (dict(layers={"bad name!": None}), "float array"),
    (dict(layers={"rust_loss": np.zeros(81), "loss": np.zeros(81)}), "twice"),
    (dict(layers={"loss": np.full((4, 4), np.nan)}), "non-finite"),
    (dict(layers={"loss": np.zeros((81, 1))}), "shape"),
    (dict(layers={"coverage": np.ones((4, 4))}), "coverage"),
    (dict(uvs=np.zeros((2, 3, 2))), "uvs"),
    (dict(corner_normals=np.zeros((128, 3, 4))), "corner_normals"),
    (dict(corner_tangents=np.zeros((128, 3, 3))), "corner_tangents"),
    (dict(look={"edge_wiggle": 1}), "unknown keys"),
    (dict(look={"relief": 9}), "relief"),
    (dict(look={"steel": "chrome"}), "steel"),
    (dict(look="strong"), "dict"),
    (dict(metres_per_unit=0), "metres_per_unit"),
    (dict(layers={"rust_color": np.zeros((81, 2))}), "shape"),
    (dict(directory="/nonexistent/folder"), "existing folder"),
])
def test_bad_input(tmp_path, kwargs, message):
    vertices, triangles, uvs = plane_with_uvs()
    args = dict(uvs=uvs, layers={"rust_hematite": vertices[:, 0] + 0.5}, resolution=16, directory=str(tmp_path),
                name="x")
    args.update(kwargs)
    with pytest.raises(ValueError, match=message):
        sim.bake_maps(vertices, triangles, args.pop("uvs"), args.pop("layers"), **args)


def test_a_bake_too_large_for_the_memory_is_refused_before_allocating(tmp_path):
    vertices, triangles, uvs = plane_with_uvs()
    # 16384^2 texels with 200 layer planes: ~215 GB, beyond any machine these tests run on.
    layers = {f"layer{i}": np.zeros(len(vertices), dtype=np.float32) + 0.5 for i in range(200)}
    with pytest.raises(ValueError, match="MiB"):
        sim.bake_maps(vertices, triangles, uvs, layers, resolution=16384, directory=str(tmp_path), name="huge")


def test_safe_file_names():
    assert sim.safe_file_name("../../etc/passwd") == "etc_passwd"
    assert sim.safe_file_name("Bolt.001") == "Bolt.001"
    assert sim.safe_file_name("") == "object"
    assert sim.safe_file_name("...") == "object"


def small_plate(size=0.2, cells=16):
    """A plate `size` metres across whose UVs fill the square."""
    vertices, triangles = shapes.plane(size=size, cells=cells)
    uv = (vertices[:, :2] + size / 2) / size
    return vertices, triangles, uv[triangles].astype(np.float32)


def test_the_look_has_the_same_statistics_at_two_resolutions_and_varies_over_millimetres(tmp_path):
    """A 0.2 m plate of six-year-old rust baked at 256² (0.8 mm texels) and 512² (0.4 mm): seen
    at 1 mm (both resized to 200²), the colour and the roughness have the same mean and spread,
    and they vary over millimetres and inside the rust."""
    vertices, triangles, uvs = small_plate()
    n = len(vertices)
    layers = {"rust_goethite": np.full(n, 0.6), "rust_lepidocrocite": np.full(n, 0.3),
              "rust_magnetite": np.full(n, 0.1), "rust_age": np.full(n, 6.0), "rust_loss": np.full(n, 8e-5)}
    seen = {}
    for resolution in (256, 512):
        (tmp_path / str(resolution)).mkdir()
        paths = sim.bake_maps(vertices, triangles, uvs, layers, resolution=resolution, margin=2,
                              directory=str(tmp_path / str(resolution)), name="plate", formats=("png",))
        at_mm = {}
        for kind in ("base_color", "roughness"):
            small = str(tmp_path / f"{kind}_{resolution}_mm.exr")
            subprocess.run(["oiiotool", paths[kind], "--resize", "200x200", "-d", "float", "-o", small], check=True)
            text = stats(small)
            at_mm[kind] = (np.array(stat_row(text, "Avg")), np.array(stat_row(text, "StdDev")))
        seen[resolution] = at_mm
    for kind in ("base_color", "roughness"):
        (mean_a, spread_a), (mean_b, spread_b) = seen[256][kind], seen[512][kind]
        assert np.allclose(mean_a, mean_b, rtol=0.03, atol=0.005), (kind, mean_a, mean_b)
        assert np.allclose(spread_a, spread_b, rtol=0.2, atol=0.003), (kind, spread_a, spread_b)
    mean, spread = seen[512]["base_color"]
    # Blotches and specks: lightness varies 15-35 % (rust-look.md), about 7-16 % of the sRGB value.
    assert (spread > 0.07 * mean).all(), (mean, spread)
    assert mean[0] > mean[1] > mean[2]                      # rust brown, not grey
    mean, spread = seen[512]["roughness"]
    assert 0.8 < mean[0] < 0.95 and spread[0] > 0.01, (mean, spread)   # matte, and not one constant
