"""corrode._native.noise_texture_fac against Blender's own Noise Texture node: Cycles bakes (EMIT,
1 sample, margin 0) of a flat plane whose material feeds the node's Fac (Object coordinates, 3D,
fBm, normalized, lacunarity 2, distortion 0) into an Emission shader, compared texel by texel with
the native port at the object-space positions of the texel centres. A second bake of the same
plane emits the Object coordinates themselves, so the comparison uses exactly the float position
Cycles shaded (the rasterizer's centre sits ~0.001 texel off the ideal one, which matters at
large coordinates); those positions are checked against the ideal texel-centre map as well.

Blender 3.4 evaluates the noise at the coordinates as they are; 4.x (4.3 measured) first takes
each octave's coordinates modulo 100000 (plus 0.5 from 1000000 on). Both are checked, with the
native call's wrap_coordinates set to the running version's behaviour, on planes whose
coordinates are small, around 100-1000 (the top octave of the 1000 plane crosses 100000) and
beyond 1000000 after scaling."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import corrode_testing as ct  # noqa: E402

import bpy  # noqa: E402
import numpy as np  # noqa: E402

RESOLUTION = 48
TOLERANCE = 1e-4  # float precision; measured differences are below 1e-6
SENTINEL = -7.0   # the image's colour before the bake: marks texels the bake did not write
WRAPS = bpy.app.version >= (4, 0, 0)  # measured: 3.4 does not wrap, 4.3 does


def _native():
    return ct.submodule("_native")


def _setup_cycles():
    scene = bpy.context.scene
    scene.render.engine = 'CYCLES'
    scene.cycles.device = 'CPU'
    scene.cycles.samples = 1
    if hasattr(scene.cycles, "use_denoising"):
        scene.cycles.use_denoising = False
    return scene


def _plane(origin, size):
    """A square [x0, x0 + size] x [y0, y0 + size] at z0, UV = (position - origin) / size."""
    x0, y0, z0 = origin
    verts = [(x0, y0, z0), (x0 + size, y0, z0), (x0 + size, y0 + size, z0), (x0, y0 + size, z0)]
    obj = ct.mesh_object("NoisePlane", verts, [(0, 1, 2, 3)])
    uv = obj.data.uv_layers.new(name="UVMap")
    for loop in obj.data.loops:
        x, y, _ = verts[loop.vertex_index]
        uv.data[loop.index].uv = ((x - x0) / size, (y - y0) / size)
    return obj


def _material(obj, scale, detail, roughness):
    material = bpy.data.materials.new("NoiseMatch")
    material.use_nodes = True
    nodes, links = material.node_tree.nodes, material.node_tree.links
    nodes.clear()
    coords = nodes.new("ShaderNodeTexCoord")
    noise = nodes.new("ShaderNodeTexNoise")
    noise.noise_dimensions = '3D'
    if hasattr(noise, "noise_type"):  # 4.1+
        noise.noise_type = 'FBM'
    if hasattr(noise, "normalize"):  # 4.0+
        noise.normalize = True
    noise.inputs["Scale"].default_value = scale
    noise.inputs["Detail"].default_value = detail
    noise.inputs["Roughness"].default_value = roughness
    noise.inputs["Distortion"].default_value = 0.0
    if "Lacunarity" in noise.inputs:  # 4.0+
        noise.inputs["Lacunarity"].default_value = 2.0
    emission = nodes.new("ShaderNodeEmission")
    emission.inputs["Strength"].default_value = 1.0
    output = nodes.new("ShaderNodeOutputMaterial")
    links.new(coords.outputs["Object"], noise.inputs["Vector"])
    links.new(emission.outputs["Emission"], output.inputs["Surface"])
    target = nodes.new("ShaderNodeTexImage")
    obj.data.materials.append(material)
    return material, coords, noise, emission, target


def _bake_emission(material, target, source, emission, name):
    material.node_tree.links.new(source, emission.inputs["Color"])
    image = bpy.data.images.new(name, RESOLUTION, RESOLUTION, float_buffer=True, alpha=False)
    image.generated_color = (SENTINEL, SENTINEL, SENTINEL, 1.0)
    target.image = image
    material.node_tree.nodes.active = target
    assert bpy.ops.object.bake(type='EMIT', margin=0, use_clear=False) == {'FINISHED'}
    pixels = np.empty(RESOLUTION * RESOLUTION * 4, dtype=np.float32)
    image.pixels.foreach_get(pixels)
    return pixels.reshape(RESOLUTION, RESOLUTION, 4)[..., :3]


def _bake(origin, size, scale, detail, roughness):
    """(positions (K, 3) float32, Blender's Fac (K,)) of the plane's interior texels."""
    _setup_cycles()
    obj = _plane(origin, size)
    material, coords, noise, emission, target = _material(obj, scale, detail, roughness)
    positions = _bake_emission(material, target, coords.outputs["Object"], emission, "NoisePositions")
    fac = _bake_emission(material, target, noise.outputs["Fac"], emission, "NoiseFac")
    written = (positions[..., 0] != SENTINEL) & (fac[..., 0] != SENTINEL)
    interior = np.zeros_like(written)
    interior[1:-1, 1:-1] = True
    keep = written & interior
    assert keep.sum() >= (RESOLUTION - 2) ** 2 * 0.99, f"the bake wrote only {keep.sum()} interior texels"
    # Rows of the image run along +y (v), columns along +x (u); texel centres at (i + 0.5) / N.
    centre = (np.arange(RESOLUTION) + 0.5) / RESOLUTION
    ideal_x = origin[0] + size * centre[None, :]
    ideal_y = origin[1] + size * centre[:, None]
    texel = size / RESOLUTION
    off = max(np.abs(positions[..., 0] - ideal_x)[keep].max(), np.abs(positions[..., 1] - ideal_y)[keep].max(),
              np.abs(positions[..., 2] - origin[2])[keep].max())
    resolution = float(np.spacing(np.float32(max(abs(c) for c in origin) + size)))
    assert off < 0.01 * texel + 2 * resolution, \
        f"baked positions are {off / texel:.4f} texel off the texel centres"
    assert np.allclose(fac[..., 0][keep], fac[..., 1][keep]) and np.allclose(fac[..., 0][keep], fac[..., 2][keep])
    return positions[keep].astype(np.float32), fac[..., 0][keep].astype(np.float64)


def _difference(points, baked, scale, detail, roughness, wrap=WRAPS):
    native = _native().noise_texture_fac(points, scale, detail, roughness, wrap_coordinates=wrap)
    assert native.dtype == np.float64 and native.shape == baked.shape
    return float(np.abs(native - baked).max())


def _check(origin, size, scale, detail, roughness):
    points, baked = _bake(origin, size, scale, detail, roughness)
    assert baked.std() > 0.03, f"the baked noise is nearly flat (std {baked.std():.4f}): wrong setup?"
    diff = _difference(points, baked, scale, detail, roughness)
    print(f"noise match {bpy.app.version_string} origin={origin} scale={scale} detail={detail} "
          f"roughness={roughness}: max |native - Blender| = {diff:.3g} over {len(baked)} texels", flush=True)
    assert diff < TOLERANCE, f"max |native - Blender| = {diff:.3g} >= {TOLERANCE}"
    return points, baked


def test_fractional_detail_near_origin():
    points, baked = _check((-1.3, 0.2, 0.37), 2.0, 7.3, 3.5, 0.6)
    # The comparison must be able to fail: a 1% change of scale, detail or roughness shows.
    for scale, detail, roughness in ((7.3 * 1.01, 3.5, 0.6), (7.3, 3.4, 0.6), (7.3, 3.5, 0.62)):
        diff = _difference(points, baked, scale, detail, roughness)
        assert diff > 20 * TOLERANCE, f"scale {scale}, detail {detail}, roughness {roughness} still match ({diff:.3g})"


def test_detail_zero():
    points, baked = _check((0.5, -2.0, 1.1), 3.0, 2.9, 0.0, 0.5)
    assert _difference(points, baked, 2.9 * 1.01, 0.0, 0.5) > 20 * TOLERANCE


def test_coordinates_in_the_hundreds():
    points, baked = _check((700.0, -350.0, 123.25), 2.0, 7.3, 3.5, 0.6)
    assert _difference(points, baked, 7.3 * 1.01, 3.5, 0.6) > 20 * TOLERANCE


def test_coordinates_where_blender_4_wraps():
    # x * 7.3 * 2^4 ~ 117000: the top octave crosses 100000, where 3.4 and 4.x part ways.
    points, baked = _check((1000.0, -1500.0, 400.0), 2.0, 7.3, 3.5, 0.6)
    other = _difference(points, baked, 7.3, 3.5, 0.6, wrap=not WRAPS)
    assert other > 20 * TOLERANCE, f"3.4's and 4.x's behaviour should differ here ({other:.3g})"


def test_coordinates_beyond_a_million_after_scaling():
    _check((60000.0, -70000.0, 50000.0), 2.0, 30.0, 0.0, 0.6)


def test_binding_refuses_bad_input():
    native = _native()
    points = np.zeros((4, 3), dtype=np.float32)
    for bad, args in (("shape", (np.zeros((4, 2)), 5.0, 2.0, 0.5)),
                      ("float32 or float64", (np.zeros((4, 3), dtype=np.int32), 5.0, 2.0, 0.5)),
                      ("not finite", (np.array([[0.0, np.nan, 0.0]]), 5.0, 2.0, 0.5)),
                      ("scale", (points, float("inf"), 2.0, 0.5)),
                      ("detail", (points, 5.0, 16.0, 0.5)),
                      ("detail", (points, 5.0, -0.5, 0.5)),
                      ("roughness", (points, 5.0, 2.0, 1.5))):
        message = str(ct.raises(ValueError, native.noise_texture_fac, *args))
        assert bad in message, message
    values = native.noise_texture_fac(np.zeros((0, 3)), 5.0, 2.0, 0.5)
    assert values.shape == (0,) and values.dtype == np.float64


ct.main(globals())
