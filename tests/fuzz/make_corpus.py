#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets (corpus/<target>/): a handful of small valid
inputs each, in the byte layouts the targets read (fuzz_input.h ByteReader, front to back).

    python3 tests/fuzz/make_corpus.py   # rewrites tests/fuzz/corpus/
"""
import pathlib
import shutil
import struct

HERE = pathlib.Path(__file__).resolve().parent


class Bytes:
    """Mirror of ByteReader: each method appends what the matching read consumes."""

    def __init__(self):
        self.data = bytearray()

    def u8(self, v):
        self.data += struct.pack("<B", v)
        return self

    def u16(self, v):
        self.data += struct.pack("<H", v)
        return self

    def u64(self, v):
        self.data += struct.pack("<Q", v)
        return self

    def f32(self, v):
        self.data += struct.pack("<f", v)
        return self

    def flag(self, v):
        return self.u8(1 if v else 0)

    def in_range(self, v, lo, hi):
        assert lo <= v <= hi
        return self.u16(v - lo)

    def parameter(self, v, lo, hi):
        """The sane branch of ByteReader::parameter: mode byte 0, then one step of 256."""
        step = round((v - lo) / (hi - lo) * 255)
        return self.u8(0).u8(max(0, min(255, step)))

    def raw_parameter(self, v):
        """The raw branch: mode byte 255, then a float32 (NaN, inf, anything)."""
        return self.u8(255).f32(v)

    def mesh(self, positions, triangles):
        """read_mesh_arrays: grid coordinates (x16 as int8) and indices in range."""
        self.u8(0).u8(len(positions)).u8(len(triangles))
        for p in positions:
            for c in p:
                self.data += struct.pack("<b", round(c * 16))
        for t in triangles:
            for i in t:
                self.u8(i)
        return self

    def uvs(self, corner_uvs):
        """read_uvs on its grid: u, v in steps of 1/32."""
        self.flag(False)
        for tri in corner_uvs:
            for u, v in tri:
                self.u8(round(u * 32)).u8(round(v * 32))
        return self


# Small shapes, coordinates in [-1, 1] on a 1/16 grid.
TETRA = ([(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)], [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)])
CUBE_V = [(x, y, z) for z in (-0.5, 0.5) for y in (-0.5, 0.5) for x in (-0.5, 0.5)]
CUBE_T = [(0, 2, 1), (1, 2, 3), (4, 5, 6), (5, 7, 6), (0, 1, 4), (1, 5, 4),
          (2, 6, 3), (3, 6, 7), (0, 4, 2), (2, 4, 6), (1, 3, 5), (3, 7, 5)]
CUBE = (CUBE_V, CUBE_T)
GRID_V = [(x * 0.5, y * 0.5, 0) for y in range(3) for x in range(3)]
GRID_T = [t for y in range(2) for x in range(2)
          for t in (((y * 3 + x), (y * 3 + x + 1), (y * 3 + x + 4)), ((y * 3 + x), (y * 3 + x + 4), (y * 3 + x + 3)))]
GRID = (GRID_V, GRID_T)
OCTA_V = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]
OCTA_T = [(0, 2, 4), (2, 1, 4), (1, 3, 4), (3, 0, 4), (2, 0, 5), (1, 2, 5), (3, 1, 5), (0, 3, 5)]
OCTA = (OCTA_V, OCTA_T)
# Two triangles sharing an edge folded up, and a bow-tie (two fans on one vertex).
FOLD = ([(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0.5)], [(0, 1, 2), (1, 3, 2)])
BOWTIE = ([(0, 0, 0), (1, 0, 0), (0, 1, 0), (-1, 0, 0), (0, -1, 0)], [(0, 1, 2), (0, 3, 4)])
SHAPES = {"tetra": TETRA, "cube": CUBE, "grid": GRID, "octa": OCTA, "fold": FOLD, "bowtie": BOWTIE}


def planar_uvs(shape, scale=0.45):
    """Per-corner UVs from x, y, each triangle its own small island (distinct, in the square)."""
    vs, ts = shape
    out = []
    n = len(ts)
    cols = 1
    while cols * cols < n:
        cols += 1
    cell = 1.0 / cols
    for i, t in enumerate(ts):
        ox, oy = (i % cols) * cell, (i // cols) * cell
        out.append([(ox + 0.05 * cell, oy + 0.05 * cell), (ox + 0.9 * cell, oy + 0.05 * cell),
                    (ox + 0.05 * cell, oy + 0.9 * cell)])
    return out


def grid_uvs(shape):
    """Per-corner UVs from x, y mapped into [0, 1]: one island for the grid, overlaps elsewhere."""
    vs, ts = shape
    return [[(min(1, max(0, vs[i][0] * 0.9 + 0.05)), min(1, max(0, vs[i][1] * 0.9 + 0.05))) for i in t] for t in ts]


def fields_inputs():
    for name, shape, currents, occluder in [("tetra", TETRA, 0, None), ("cube", CUBE, 1, None),
                                            ("grid_occluded", GRID, 2, TETRA), ("octa", OCTA, 1, None),
                                            ("bowtie", BOWTIE, 0, None)]:
        b = Bytes().mesh(*shape)
        b.flag(occluder is not None)
        if occluder:
            b.mesh(*occluder)
        b.parameter(0, -1, 1).parameter(0, -1, 1).parameter(1, -1, 1)
        b.u8(currents)
        for k in range(currents):
            b.parameter(1 if k == 0 else 0, -1, 1).parameter(0 if k == 0 else 1, -1, 1).parameter(0, -1, 1)
            b.parameter(1, 0, 2).parameter(15, 0, 89)
        b.in_range(2, -1, 4).in_range(3, -1, 4)
        b.flag(False).flag(False).flag(False).u64(7)
        yield name, b.data


def seawater_inputs():
    for name, shape, iterations, currents in [("cube", CUBE, 4, 1), ("octa", OCTA, 6, 2), ("grid", GRID, 3, 0),
                                              ("tetra", TETRA, 8, 1)]:
        b = Bytes().mesh(*shape)
        b.in_range(iterations, -1, 8).u64(3)
        b.parameter(1 / 12, 1 / 24, 1 / 3)
        b.u8(currents)
        for k in range(currents):
            b.parameter(1, -1, 1).parameter(0.5 * k, -1, 1).parameter(0, -1, 1).parameter(1, 0, 2).parameter(15, 0, 60)
        b.in_range(2, 1, 3).in_range(2, 1, 3)
        b.parameter(0, -1, 1).parameter(0, -1, 1).parameter(1, -1, 1)
        b.in_range(1, 0, 4).in_range(-1, -2, 2).in_range(4, 0, 8)
        b.parameter(0.5, 0, 1).flag(True).parameter(4, 1, 8)
        b.parameter(1.5, -1, 3).parameter(2.5, -1, 3).parameter(2, -1, 3)
        b.parameter(0.003, 0, 0.1).flag(False).flag(False)
        b.in_range(0, -4, 0).in_range(2, -1, 6).in_range(4, -1, 10).in_range(2, -1, 3).in_range(10, 0, 12)
        b.flag(False)
        yield name, b.data


def atmospheric_inputs():
    cases = [("grid", GRID, grid_uvs(GRID), None, None, (0, 8), False),
             ("cube_islands", CUBE, planar_uvs(CUBE), None, None, (1, (100.0, 0.5)), True),
             ("grid_partner", GRID, grid_uvs(GRID), TETRA, None, (2, (50.0, 0.523)), False),
             ("octa_occluded", OCTA, planar_uvs(OCTA), None, TETRA, (0, 3), True),
             ("tetra", TETRA, planar_uvs(TETRA), None, None, (0, 1), False)]
    for name, shape, uvs, partner, occluder, law, pitting in cases:
        b = Bytes().mesh(*shape).uvs(uvs)
        b.flag(partner is not None)
        if partner:
            b.mesh(*partner).parameter(8, 0, 12)
        b.flag(occluder is not None)
        if occluder:
            b.mesh(*occluder)
        b.in_range(32, 4, 64).parameter(10, 0, 20)
        form, arg = law
        b.u8(form)
        if form == 0:
            b.u8(arg)
        else:
            b.parameter(arg[0], 0, 500 if form == 1 else 200).parameter(arg[1], 0, 1)
        b.parameter(1.2e-3, 1e-5, 3e-3).in_range(5, -1, 10).flag(True).flag(pitting)
        b.parameter(10, 0.5, 20).parameter(0.05, 0, 1).parameter(1, 0.05, 5).parameter(0.5, 0, 1)
        b.u8(1 if name == "grid" else 0)  # scratch mask: one value per vertex on the grid
        if name == "grid":
            for v in range(len(shape[0])):
                b.parameter(3 if v == 4 else 1, 0.5, 5)
        b.u8(0)  # no grease
        b.parameter(50, 0, 100).parameter(3, 0, 12).flag(False).parameter(20, 0.5, 40)
        b.flag(True).flag(False).parameter(0.25, 0, 1).in_range(2, 0, 4)
        b.u64(11)
        yield name, b.data


def layer_bake_inputs():
    for name, shape, uvs, size, margin, layers in [("grid", GRID, grid_uvs(GRID), (32, 32), 2, 2),
                                                   ("cube", CUBE, planar_uvs(CUBE), (48, 16), 4, 3),
                                                   ("octa", OCTA, planar_uvs(OCTA), (64, 64), 0, 1),
                                                   ("tetra", TETRA, planar_uvs(TETRA), (8, 8), 8, 1)]:
        b = Bytes().mesh(*shape).uvs(uvs)
        b.in_range(size[0], 0, 64).in_range(size[1], 0, 64).in_range(margin, -1, 16)
        b.u8(layers).flag(False)
        n = len(shape[0])
        for i in range(layers):
            b.u8(2)  # one value per vertex
            for v in range(n):
                b.parameter(((v * 37 + i * 11) % 17) / 8.0 - 1, -1, 1)
        yield name, b.data


PBR_VERTEX_NAMES = ["magnetite", "hematite", "deposit", "pit", "crack", "blister", "loss", "age", "hole",
                    "goethite", "", "front", "thickness", "color_r"]
PBR_TEXEL_NAMES = ["loss", "hole", "age", "coverage", "magnetite", "through", "x", "front"]


def pbr_bake_inputs():
    cases = [("grid", GRID, grid_uvs(GRID), (16, 16), ["magnetite", "pit"], [], 0b00001),
             ("cube_png_presets", CUBE, planar_uvs(CUBE), (24, 12), ["hematite", "deposit", "blister"], [], 0b11110),
             ("octa_texels", OCTA, planar_uvs(OCTA), (32, 32), ["magnetite"], [("loss", 8), ("coverage", 8)], 0b00011),
             ("tetra_normals", TETRA, planar_uvs(TETRA), (8, 8), ["crack", "age"], [("hole", 4)], 0b00001)]
    for name, shape, uvs, size, vertex_layers, texel_layers, outputs in cases:
        b = Bytes().mesh(*shape).uvs(uvs)
        b.in_range(size[0], 0, 32).in_range(size[1], 0, 32).in_range(2, -1, 8)
        n, m = len(shape[0]), len(shape[1])
        b.u8(len(vertex_layers))
        for i, layer in enumerate(vertex_layers):
            b.u8(PBR_VERTEX_NAMES.index(layer)).u8(2)
            for v in range(n):
                b.parameter(((v * 7 + i * 3) % 5) / 4.0, -0.1, 1.1)
        b.u8(len(texel_layers))
        for layer, side in texel_layers:
            b.u8(PBR_TEXEL_NAMES.index(layer)).in_range(side, 0, 16).in_range(side, 0, 16).u8(2)
            for t in range(side * side):
                b.parameter(1.0 if layer == "coverage" else ((t % 7) / 7.0) * 1e-3, -1, 1)
        with_normals = name == "tetra_normals"
        b.flag(with_normals)
        if with_normals:
            b.u8(2)
            for _ in range(m * 3):
                b.parameter(0, -1, 1).parameter(0, -1, 1).parameter(1, -1, 1)
        b.flag(False)
        # The look: steel, relief, feature scale, tone, growth exponent, metres per unit.
        b.u8(0).parameter(1.0, -0.5, 4.5).parameter(1.0, 0.0, 21.0).parameter(0.0, -1.2, 1.2).parameter(0.5, 0, 2)
        b.flag(False)
        b.flag(True).u8(outputs).in_range(1, -1, 9).in_range(1, -1, 9)
        yield name, b.data


def surface_mesh_inputs():
    for name, (vs, ts) in SHAPES.items():
        b = Bytes().u8(0).u8(len(vs)).u8(len(ts))
        for p in vs:
            for c in p:
                b.f32(c)
        for t in ts:
            for i in t:
                b.data += struct.pack("<i", i)
        yield name, b.data
    # float64 coordinates, int64 indices
    vs, ts = CUBE
    b = Bytes().u8(3).u8(len(vs)).u8(len(ts))
    for p in vs:
        for c in p:
            b.data += struct.pack("<d", c * 1e3)
    for t in ts:
        for i in t:
            b.data += struct.pack("<q", i)
    yield "cube_wide", b.data


def mesh_file_inputs():
    """Byte 0 picks the format (fuzz_mesh_file.cpp), the rest is the file."""
    vs, ts = CUBE
    uvs = [(x + 0.5, y + 0.5) for x, y, _ in vs]
    obj = "".join(f"v {x} {y} {z}\n" for x, y, z in vs) + "".join(f"vt {u} {v}\n" for u, v in uvs)
    obj += "".join(f"f {a + 1}/{a + 1} {b + 1}/{b + 1} {c + 1}/{c + 1}\n" for a, b, c in ts)
    yield "cube_obj", bytes([0]) + obj.encode()
    quad = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3 4/4\n"
    yield "quad_obj", bytes([0]) + quad.encode()
    gv, gt = GRID
    ply = ("ply\nformat ascii 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\n"
           "property float u\nproperty float v\nelement face %d\nproperty list uchar int vertex_indices\nend_header\n"
           % (len(gv), len(gt)))
    ply += "".join(f"{x} {y} {z} {x} {y}\n" for x, y, z in gv) + "".join(f"3 {a} {b} {c}\n" for a, b, c in gt)
    yield "grid_ply_ascii", bytes([1]) + ply.encode()
    tv, tt = TETRA
    header = ("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty float x\nproperty float y\n"
              "property float z\nproperty float s\nproperty float t\nelement face %d\n"
              "property list uchar int vertex_indices\nend_header\n" % (len(tv), len(tt))).encode()
    body = b"".join(struct.pack("<5f", x, y, z, x, y) for x, y, z in tv)
    body += b"".join(struct.pack("<B3i", 3, a, b, c) for a, b, c in tt)
    yield "tetra_ply_binary", bytes([2]) + header + body
    ov, ot = OCTA
    off = "OFF\n%d %d 0\n" % (len(ov), len(ot)) + "".join(f"{x} {y} {z}\n" for x, y, z in ov)
    off += "".join(f"3 {a} {b} {c}\n" for a, b, c in ot)
    yield "octa_off", bytes([3]) + off.encode()
    stl = "solid tetra\n"
    for a, b, c in tt:
        stl += "facet normal 0 0 0\nouter loop\n" + "".join(
            "vertex %g %g %g\n" % tv[i] for i in (a, b, c)) + "endloop\nendfacet\n"
    stl += "endsolid tetra\n"
    yield "tetra_stl_ascii", bytes([4]) + stl.encode()
    binary = b"corrode fuzz seed".ljust(80, b" ") + struct.pack("<I", len(tt))
    for a, b, c in tt:
        binary += struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *tv[i]) for i in (a, b, c)) + b"\0\0"
    yield "tetra_stl_binary", bytes([5]) + binary


TARGETS = {"mesh_file": mesh_file_inputs, "surface_mesh": surface_mesh_inputs, "fields": fields_inputs,
           "seawater": seawater_inputs, "atmospheric": atmospheric_inputs, "layer_bake": layer_bake_inputs,
           "pbr_bake": pbr_bake_inputs}


def main():
    root = HERE / "corpus"
    for target, inputs in TARGETS.items():
        folder = root / target
        if folder.exists():
            shutil.rmtree(folder)
        folder.mkdir(parents=True)
        for name, data in inputs():
            (folder / f"seed_{name}").write_bytes(bytes(data))


if __name__ == "__main__":
    main()
