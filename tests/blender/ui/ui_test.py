"""Interactive-Blender test of the Corrode tab, run by run_ui.sh under Xvfb (not -b).

Steps, each a bpy.app.timers callback so the window keeps drawing between them:
  1. a torus (plus a rock upstream) in the largest 3D viewport, the sidebar opened, a probe
     panel registered in the Corrode tab
  2. the sidebar's Corrode tab made active: Region.active_panel_category where Blender has it,
     else Ctrl+Tab over the sidebar (window.event_simulate, --enable-event-simulate) until the
     Corrode panels are drawn
  3. compute_fields invoked from the sidebar's context, then Esc: the modal run must cancel and
     write nothing
  4. compute_fields invoked again and left to finish through its modal timer; attributes checked
  5. screenshot of the window -> OUTDIR/corrode_tab.png (bpy.ops.screen.screenshot, or the X
     display read with libX11 when Blender's read-back is blank, as 4.x's is under Xvfb); then
     the preview material in Material Preview shading -> OUTDIR/corrode_preview.png
  6. corrode.simulate (Seawater) invoked from the sidebar and left to finish modally; its
     attributes, blister shape key and history image checked; the Corrode Rust material shown
     and the sidebar scrolled to the Simulation panel -> OUTDIR/corrode_seawater.png
  7. the Atmospheric model on a UV-mapped plate with a steel bolt found by Find Touching
     Objects: its sub-panels must draw (a probe child panel counts), corrode.simulate invoked
     modally and left to finish; attributes, packed maps and report checked
     -> OUTDIR/corrode_atmospheric.png
  8. corrode.bake invoked modally on the bolt from the sidebar; its files and the baked Corrode
     Rust material checked -> OUTDIR/corrode_baked.png
Results go to OUTDIR/ui_result.json; Blender quits with 0 when every check passed, else 1.
"""

import importlib
import json
import math
import os
import sys
import time
import traceback

import bpy

ARGS = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
OUTDIR = ARGS[ARGS.index("--outdir") + 1] if "--outdir" in ARGS else "/tmp/corrode-ui"
os.makedirs(OUTDIR, exist_ok=True)

state = {"checks": [], "step": "setup", "started": time.time(), "draws": 0, "tries": 0}
EXPECTED = 6 + 1 + 6  # scalar fields, one current, tendencies


def check(name, ok, detail=""):
    state["checks"].append({"name": name, "ok": bool(ok), "detail": str(detail)})
    print(f"UI-CHECK {'PASS' if ok else 'FAIL'} {name} {detail}", flush=True)
    return ok


def finish():
    ok = bool(state["checks"]) and all(c["ok"] for c in state["checks"])
    if not ok:
        try:
            screenshot("corrode_failure.png")
        except Exception:
            traceback.print_exc()
    with open(os.path.join(OUTDIR, "ui_result.json"), "w") as f:
        json.dump({"ok": ok, "checks": state["checks"],
                   "seconds": round(time.time() - state["started"], 1)}, f, indent=2)
    print(f"UI-RESULT {'PASS' if ok else 'FAIL'}", flush=True)
    sys.stdout.flush()
    os._exit(0 if ok else 1)


def corrode_package():
    for name in bpy.context.preferences.addons.keys():
        parts = name.split(".")
        if name == "corrode" or (len(parts) == 3 and parts[0] == "bl_ext" and parts[2] == "corrode"):
            return importlib.import_module(name)
    return None


def view3d():
    window = bpy.context.window_manager.windows[0]
    areas = [a for a in window.screen.areas if a.type == 'VIEW_3D']
    area = max(areas, key=lambda a: a.width * a.height)
    regions = {r.type: r for r in area.regions}
    return window, area, regions["WINDOW"], regions["UI"]


def override(**kwargs):
    """A context override: Context.temp_override where it exists, else the legacy dict."""
    if hasattr(bpy.context, "temp_override"):
        return bpy.context.temp_override(**kwargs)
    import contextlib

    @contextlib.contextmanager
    def legacy():
        yield kwargs
    return legacy()


def call(op, ctx, *args, **kwargs):
    if hasattr(bpy.context, "temp_override"):
        with bpy.context.temp_override(**ctx):
            return op(*args, **kwargs)
    return op(ctx, *args, **kwargs)


def build_torus(name, segments, rings, location):
    import bmesh

    mesh = bpy.data.meshes.new(name)
    bm = bmesh.new()
    verts = []
    for i in range(segments):
        u = 2 * math.pi * i / segments
        for j in range(rings):
            v = 2 * math.pi * j / rings
            rr = 1.0 + 0.3 * math.cos(v)
            verts.append(bm.verts.new((rr * math.cos(u), rr * math.sin(u), 0.3 * math.sin(v))))
    for i in range(segments):
        for j in range(rings):
            a, b = i * rings + j, ((i + 1) % segments) * rings + j
            c, d = ((i + 1) % segments) * rings + (j + 1) % rings, i * rings + (j + 1) % rings
            bm.faces.new((verts[a], verts[b], verts[c], verts[d]))
    bm.to_mesh(mesh)
    bm.free()
    for polygon in mesh.polygons:
        polygon.use_smooth = True
    obj = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(obj)
    obj.location = location
    return obj


def _image_varies(path):
    """True when the PNG at path is not one flat colour (a failed read-back is all black)."""
    import numpy as np

    image = bpy.data.images.load(path, check_existing=False)
    try:
        pixels = np.empty(len(image.pixels), dtype=np.float32)
        image.pixels.foreach_get(pixels)
    finally:
        bpy.data.images.remove(image)
    return pixels.size > 0 and float(pixels.reshape(-1, 4)[:, :3].std()) > 0.01


def _grab_x11(path):
    """Screenshot of the whole X display with libX11 (XGetImage on the root window), as PNG."""
    import ctypes
    import ctypes.util
    import struct
    import zlib

    import numpy as np

    x11 = ctypes.CDLL(ctypes.util.find_library("X11") or "libX11.so.6")
    x11.XOpenDisplay.restype = ctypes.c_void_p
    x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
    x11.XDefaultRootWindow.restype = ctypes.c_ulong
    x11.XDefaultRootWindow.argtypes = [ctypes.c_void_p]
    x11.XDisplayWidth.argtypes = x11.XDisplayHeight.argtypes = [ctypes.c_void_p, ctypes.c_int]

    class XImage(ctypes.Structure):
        _fields_ = [("width", ctypes.c_int), ("height", ctypes.c_int), ("xoffset", ctypes.c_int),
                    ("format", ctypes.c_int), ("data", ctypes.c_void_p), ("byte_order", ctypes.c_int),
                    ("bitmap_unit", ctypes.c_int), ("bitmap_bit_order", ctypes.c_int),
                    ("bitmap_pad", ctypes.c_int), ("depth", ctypes.c_int),
                    ("bytes_per_line", ctypes.c_int), ("bits_per_pixel", ctypes.c_int),
                    ("red_mask", ctypes.c_ulong), ("green_mask", ctypes.c_ulong),
                    ("blue_mask", ctypes.c_ulong)]

    x11.XGetImage.restype = ctypes.POINTER(XImage)
    x11.XGetImage.argtypes = [ctypes.c_void_p, ctypes.c_ulong, ctypes.c_int, ctypes.c_int,
                              ctypes.c_uint, ctypes.c_uint, ctypes.c_ulong, ctypes.c_int]
    display = x11.XOpenDisplay(None)
    if not display:
        raise RuntimeError("cannot open the X display")
    width, height = x11.XDisplayWidth(display, 0), x11.XDisplayHeight(display, 0)
    image = x11.XGetImage(display, x11.XDefaultRootWindow(display), 0, 0, width, height,
                          ctypes.c_ulong(-1).value, 2)  # AllPlanes, ZPixmap
    if not image:
        raise RuntimeError("XGetImage failed")
    xi = image.contents
    if xi.bits_per_pixel != 32:
        raise RuntimeError(f"{xi.bits_per_pixel} bits per pixel is not handled")
    raw = ctypes.string_at(xi.data, xi.bytes_per_line * xi.height)
    pixels = np.frombuffer(raw, dtype=np.uint32).reshape(xi.height, xi.bytes_per_line // 4)[:, :xi.width]

    def channel(mask):
        shift = (mask & -mask).bit_length() - 1
        return ((pixels >> shift) & 0xFF).astype(np.uint8)

    rgb = np.dstack([channel(xi.red_mask), channel(xi.green_mask), channel(xi.blue_mask)])
    rows = b"".join(b"\x00" + rgb[y].tobytes() for y in range(xi.height))

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n")
        f.write(chunk(b"IHDR", struct.pack(">IIBBBBB", xi.width, xi.height, 8, 2, 0, 0, 0)))
        f.write(chunk(b"IDAT", zlib.compress(rows, 6)))
        f.write(chunk(b"IEND", b""))


def screenshot(name):
    """Save the window to OUTDIR/name: Blender's screen.screenshot, else (when it fails or reads
    back a flat image, as some GPU back-ends do under Xvfb) the X display itself."""
    path = os.path.join(OUTDIR, name)
    window, area, _, _ = view3d()
    methods = []
    if os.environ.get("CORRODE_UI_SCREENSHOT") != "x11":
        methods.append(("screen.screenshot", lambda: call(
            bpy.ops.screen.screenshot, {"window": window, "area": area, "screen": window.screen},
            filepath=path)))
    methods.append(("XGetImage", lambda: _grab_x11(path)))
    for label, grab in methods:
        try:
            if os.path.exists(path):
                os.remove(path)
            grab()
            if os.path.isfile(path) and _image_varies(path):
                return True, f"{path} ({label})"
            print(f"screenshot with {label}: flat or missing image")
        except Exception as exc:
            print(f"screenshot with {label} failed: {exc}")
    return False, f"{path}: no method gave a usable image"


def step():
    try:
        return STEPS[state["step"]]()
    except Exception:
        traceback.print_exc()
        check(f"step {state['step']} raised", False, traceback.format_exc(limit=3).replace("\n", " | "))
        finish()


def s_setup():
    package = corrode_package()
    if not check("add-on enabled", package is not None, sorted(bpy.context.preferences.addons.keys())):
        finish()
    state["package"] = package
    state["operators"] = importlib.import_module(package.__name__ + ".ui.operators")
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    torus = build_torus("Torus", 256, 96, (0, 0, 0))
    rock = build_torus("Rock", 24, 8, (-3.5, 0, 0))
    rock.scale = (0.5, 0.5, 1.5)
    view_layer = bpy.context.view_layer
    view_layer.objects.active = torus
    torus.select_set(True)
    current = torus.corrode.currents.add()
    current.name = "Current 1"
    current.direction = (1.0, 0.0, -0.3)
    torus.corrode.accessibility_rays = 64
    torus.corrode.current_samples = 32
    window, area, region, ui = view3d()
    area.spaces.active.show_region_ui = True
    call(bpy.ops.view3d.view_selected, {"window": window, "area": area, "region": region})
    state["step"] = "tab"
    state["draws"] = 0
    return 0.5


def _switch_tab(window, ui, category):
    """Show another sidebar tab: `category` where Region.active_panel_category exists (4.x),
    else the next tab, by Ctrl+Tab over the tab strip."""
    if hasattr(ui, "active_panel_category"):
        try:
            ui.active_panel_category = category
            state["switches"] = state.get("switches", 0) + 1
            return
        except (AttributeError, TypeError, ValueError) as exc:  # read-only in some versions
            print("active_panel_category:", exc)
    # Over the tab strip at the sidebar's right edge: no button there would take Ctrl+Tab for
    # itself (a number field under the mouse does).
    x, y = ui.x + ui.width - 6, ui.y + ui.height // 2
    window.event_simulate(type='MOUSEMOVE', value='NOTHING', x=x, y=y)
    window.event_simulate(type='TAB', value='PRESS', ctrl=True, x=x, y=y)
    window.event_simulate(type='TAB', value='RELEASE', ctrl=True, x=x, y=y)
    state["switches"] = state.get("switches", 0) + 1


def s_tab():
    # Leave the Corrode tab first if the sidebar opened on it, then switch to it: the probe
    # panel draws exactly while the Corrode tab is the active one. Each round is
    # switch -> (events handled) -> reset the count and redraw -> look.
    window, area, region, ui = view3d()
    if state.get("tab_stage") == "switched":
        state["draws"] = 0
        area.tag_redraw()
        state["tab_stage"] = "redrawn"
        return 0.5
    phase = state.setdefault("tab_phase", "away")
    shown = state["draws"] > 0
    if phase == "away" and not shown:
        state["tab_phase"] = phase = "to"
    if phase == "to" and shown:
        check("Corrode tab active in the sidebar", True, f"after {state.get('switches', 0)} tab switch(es)")
        state["step"] = "invoke_cancel"
        return 0.5
    if state["tries"] >= 16:
        check("Corrode tab active in the sidebar", False, f"phase {phase}: no switch worked")
        finish()
    state["tries"] += 1
    _switch_tab(window, ui, "Item" if phase == "away" else "Corrode")
    state["tab_stage"] = "switched"
    return 0.3


def _invoke():
    window, area, region, ui = view3d()
    torus = bpy.data.objects["Torus"]
    ctx = {"window": window, "screen": window.screen, "area": area, "region": ui,
           "active_object": torus, "object": torus}
    return call(bpy.ops.corrode.compute_fields, ctx, 'INVOKE_DEFAULT')


def s_invoke_cancel():
    result = _invoke()
    check("invoke from the sidebar starts a modal run (first run)", result == {'RUNNING_MODAL'}, result)
    state["cancelled_run"] = state["operators"].active_runs[-1] if state["operators"].active_runs else None
    window, area, region, ui = view3d()
    x, y = region.x + region.width // 2, region.y + region.height // 2
    window.event_simulate(type='ESC', value='PRESS', x=x, y=y)
    window.event_simulate(type='ESC', value='RELEASE', x=x, y=y)
    state["step"] = "wait_cancel"
    state["t0"] = time.time()
    return 0.2


def s_wait_cancel():
    if state["operators"].active_runs:
        if time.time() - state["t0"] > 120:
            check("Esc ends the modal run", False, "still running after 120 s")
            finish()
        return 0.2
    names = [a.name for a in bpy.data.objects["Torus"].data.attributes if a.name.startswith("rust_")]
    run = state["cancelled_run"]
    check("Esc reached the modal run", run is not None and run.cancel_requested and run.error is None,
          None if run is None else (run.cancel_requested, run.cancelled, run.error))
    check("Esc cancels: nothing written", names == [], names)
    state["step"] = "invoke"
    return 0.3


def s_invoke():
    result = _invoke()
    check("invoke from the sidebar starts a modal run", result == {'RUNNING_MODAL'}, result)
    state["step"] = "wait"
    state["t0"] = time.time()
    state["progress_shot"] = False
    return 0.3


def s_wait():
    running = state["operators"].active_runs
    if running:
        if not state["progress_shot"] and running[0].fraction > 0.05:
            state["progress_shot"] = True
            screenshot("corrode_running.png")
        if time.time() - state["t0"] > 300:
            check("modal run finishes", False, "still running after 300 s")
            finish()
        return 0.2
    mesh = bpy.data.objects["Torus"].data
    names = sorted(a.name for a in mesh.attributes if a.name.startswith("rust_"))
    check("modal run wrote every attribute", len(names) == EXPECTED, names)
    import numpy as np
    values = np.empty(len(mesh.vertices), dtype=np.float32)
    mesh.attributes["rust_field_orientation"].data.foreach_get("value", values)
    check("orientation values plausible", values.min() < -0.9 and values.max() > 0.9,
          (float(values.min()), float(values.max())))
    check("took", True, f"{time.time() - state['t0']:.1f} s")
    state["step"] = "shot"
    return 1.0  # let the sidebar redraw with the new state


def s_shot():
    ok, path = screenshot("corrode_tab.png")
    check("screenshot corrode_tab.png", ok, path)
    window, area, region, ui = view3d()
    torus = bpy.data.objects["Torus"]
    torus.corrode.preview = "rust_tendency_hematite"
    result = call(bpy.ops.corrode.preview, {"window": window, "area": area, "region": ui,
                                            "active_object": torus, "object": torus}, action='SHOW')
    check("preview material shown", result == {'FINISHED'} and torus.corrode.preview_material, result)
    area.spaces.active.shading.type = 'MATERIAL'
    state["step"] = "preview_shot"
    state["t0"] = time.time()
    return 30.0  # EEVEE compiles shaders in the background (slowly on llvmpipe)


def s_preview_shot():
    ok, path = screenshot("corrode_preview.png")
    check("screenshot corrode_preview.png", ok, path)
    state["step"] = "sw_invoke"
    return 0.5


def s_sw_invoke():
    window, area, region, ui = view3d()
    torus = bpy.data.objects["Torus"]
    torus.corrode.blister_displacement = True
    ctx = {"window": window, "screen": window.screen, "area": area, "region": ui,
           "active_object": torus, "object": torus}
    result = call(bpy.ops.corrode.simulate, ctx, 'INVOKE_DEFAULT')
    check("seawater simulate from the sidebar starts a modal run", result == {'RUNNING_MODAL'}, result)
    running = state["operators"].active_runs
    check("the modal run is a seawater run", bool(running) and running[-1].kind == "seawater",
          [r.kind for r in running])
    state["step"] = "sw_wait"
    state["t0"] = time.time()
    return 0.3


def s_sw_wait():
    if state["operators"].active_runs:
        if time.time() - state["t0"] > 300:
            check("modal seawater run finishes", False, "still running after 300 s")
            finish()
        return 0.2
    torus = bpy.data.objects["Torus"]
    mesh = torus.data
    naming = importlib.import_module(state["package"].__name__ + ".blender.naming")
    missing = [n for n in naming.SEAWATER_ATTRIBUTES if n not in mesh.attributes]
    check("modal seawater run wrote every attribute", missing == [], missing)
    keys = mesh.shape_keys
    check("blister shape key", keys is not None and naming.BLISTER_SHAPE_KEY in keys.key_blocks,
          None if keys is None else keys.key_blocks.keys())
    check("history image", torus.corrode.history_image is not None, torus.corrode.history_image)
    check("seawater took", True, f"{time.time() - state['t0']:.1f} s")
    window, area, region, ui = view3d()
    result = call(bpy.ops.corrode.rust_material, {"window": window, "area": area, "region": ui,
                                                  "active_object": torus, "object": torus},
                  action='SHOW')
    check("Corrode Rust material shown", result == {'FINISHED'}, result)
    # Scroll the sidebar down to the Simulation panel and its results.
    x, y = ui.x + ui.width // 2, ui.y + ui.height // 2
    window.event_simulate(type='MOUSEMOVE', value='NOTHING', x=x, y=y)
    for _ in range(40):
        window.event_simulate(type='WHEELDOWNMOUSE', value='PRESS', x=x, y=y)
    # Park the mouse over the viewport so no tooltip covers the sidebar.
    window.event_simulate(type='MOUSEMOVE', value='NOTHING', x=region.x + region.width // 3,
                          y=region.y + region.height // 5)
    area.tag_redraw()
    state["step"] = "sw_shot"
    return 30.0  # EEVEE compiles the new material's shaders


def s_sw_shot():
    ok, path = screenshot("corrode_seawater.png")
    check("screenshot corrode_seawater.png", ok, path)
    window, area, region, ui = view3d()
    torus = bpy.data.objects["Torus"]
    result = call(bpy.ops.corrode.history_show, {"window": window, "screen": window.screen,
                                                 "area": area, "region": ui,
                                                 "active_object": torus, "object": torus})
    editors = [a for a in window.screen.areas if a.type == 'IMAGE_EDITOR']
    check("Show History puts the plot in an Image Editor",
          result == {'FINISHED'} and editors and editors[0].spaces.active.image == torus.corrode.history_image,
          (result, [a.type for a in window.screen.areas]))
    state["step"] = "atm_setup"
    return 0.5


def build_plate(name, cuts, size):
    """A size x size plane in world XY whose UV map spans [0, 1]^2."""
    step = size / cuts
    verts = [(-size / 2 + i * step, -size / 2 + j * step, 0.0) for j in range(cuts + 1) for i in range(cuts + 1)]
    faces = [(j * (cuts + 1) + i, j * (cuts + 1) + i + 1, (j + 1) * (cuts + 1) + i + 1, (j + 1) * (cuts + 1) + i)
             for j in range(cuts) for i in range(cuts)]
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata(verts, [], faces)
    layer = mesh.uv_layers.new(name="UVMap")
    for loop in mesh.loops:
        co = mesh.vertices[loop.vertex_index].co
        layer.data[loop.index].uv = (co.x / size + 0.5, co.y / size + 0.5)
    obj = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def s_atm_setup():
    window, area, region, ui = view3d()
    for obj in list(bpy.data.objects):
        obj.hide_set(True)
    plate = build_plate("Plate", 24, 2.0)
    plate.location = (0, 0, -3)
    plate.corrode.nobility = 'COPPER'
    bolt_mesh = bpy.data.meshes.new("Bolt")
    h = 0.15
    bolt_mesh.from_pydata([(x, y, z) for x in (-h, h) for y in (-h, h) for z in (0.0, 2 * h)], [],
                          [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)])
    bolt = bpy.data.objects.new("Bolt", bolt_mesh)
    bpy.context.scene.collection.objects.link(bolt)
    bolt.location = (0, 0, -3)
    view_layer = bpy.context.view_layer
    view_layer.update()
    for obj in view_layer.objects:
        obj.select_set(False)
    bolt.select_set(True)
    view_layer.objects.active = bolt
    ctx = {"window": window, "screen": window.screen, "area": area, "region": ui,
           "active_object": bolt, "object": bolt}
    bolt.corrode.model = 'ATMOSPHERIC'
    result = call(bpy.ops.corrode.uv_create, ctx)
    check("Create UV Map on the bolt", result == {'FINISHED'} and len(bolt.data.uv_layers) == 1, result)
    result = call(bpy.ops.corrode.partners_find, ctx)
    check("Find Touching Objects finds the plate",
          result == {'FINISHED'} and [p.object.name for p in bolt.corrode.partners] == ["Plate"],
          [p.object.name for p in bolt.corrode.partners if p.object])
    settings = bolt.corrode
    settings.atmospheric_years = 5.0
    settings.resolution = 128
    settings.use_occluders = False
    plate.select_set(True)  # frame the bolt and its plate
    call(bpy.ops.view3d.view_selected, {"window": window, "area": area, "region": region})
    plate.select_set(False)
    # Scroll the sidebar back to its top, then down to the Simulation panel.
    x, y = ui.x + ui.width // 2, ui.y + ui.height // 2
    window.event_simulate(type='MOUSEMOVE', value='NOTHING', x=x, y=y)
    for _ in range(40):
        window.event_simulate(type='WHEELUPMOUSE', value='PRESS', x=x, y=y)
    for _ in range(10):
        window.event_simulate(type='WHEELDOWNMOUSE', value='PRESS', x=x, y=y)
    window.event_simulate(type='MOUSEMOVE', value='NOTHING', x=region.x + region.width // 3,
                          y=region.y + region.height // 5)
    state["atm_draws"] = 0
    area.tag_redraw()
    state["step"] = "atm_invoke"
    return 1.5


def s_atm_invoke():
    check("atmospheric sub-panels drawn", state["atm_draws"] > 0, f"{state['atm_draws']} draws")
    window, area, region, ui = view3d()
    bolt = bpy.data.objects["Bolt"]
    ctx = {"window": window, "screen": window.screen, "area": area, "region": ui,
           "active_object": bolt, "object": bolt}
    result = call(bpy.ops.corrode.simulate, ctx, 'INVOKE_DEFAULT')
    check("atmospheric simulate from the sidebar starts a modal run", result == {'RUNNING_MODAL'}, result)
    running = state["operators"].active_runs
    check("the modal run is an atmospheric run", bool(running) and running[-1].kind == "atmospheric",
          [r.kind for r in running])
    state["step"] = "atm_wait"
    state["t0"] = time.time()
    return 0.3


def s_atm_wait():
    if state["operators"].active_runs:
        if time.time() - state["t0"] > 300:
            check("modal atmospheric run finishes", False, "still running after 300 s")
            finish()
        return 0.2
    bolt = bpy.data.objects["Bolt"]
    run_module = importlib.import_module(state["package"].__name__ + ".blender.atmospheric_run")
    missing = [n for n in run_module.ATMOSPHERIC_ATTRIBUTES if n not in bolt.data.attributes]
    check("modal atmospheric run wrote every attribute", missing == [], missing)
    images = [run_module.map_image_name("Bolt", k) for k, _ in run_module.MAP_IMAGES]
    check("texel maps packed", all(n in bpy.data.images and bpy.data.images[n].packed_file for n in images),
          images)
    report = bolt.corrode.get(run_module.REPORT_KEY)
    report = report.to_dict() if report is not None else {}
    check("report: galvanic factor above 1 on the bolt", report.get("galvanic_factor", 0) > 1.0, report)
    check("atmospheric took", True, f"{time.time() - state['t0']:.1f} s")
    window, area, region, ui = view3d()
    call(bpy.ops.corrode.rust_material, {"window": window, "area": area, "region": ui,
                                         "active_object": bolt, "object": bolt}, action='SHOW')
    area.tag_redraw()
    state["step"] = "atm_shot"
    return 20.0


def s_atm_shot():
    ok, path = screenshot("corrode_atmospheric.png")
    check("screenshot corrode_atmospheric.png", ok, path)
    state["step"] = "bake_invoke"
    return 0.3


def s_bake_invoke():
    window, area, region, ui = view3d()
    bolt = bpy.data.objects["Bolt"]
    state["bake_dir"] = os.path.join(OUTDIR, "bake_bolt")
    ctx = {"window": window, "screen": window.screen, "area": area, "region": ui,
           "active_object": bolt, "object": bolt}
    result = call(bpy.ops.corrode.bake, ctx, 'INVOKE_DEFAULT', directory=state["bake_dir"],
                  resolution=512, formats={'PNG', 'EXR'})
    check("Bake Maps from the sidebar starts a modal bake", result == {'RUNNING_MODAL'}, result)
    running = state["operators"].active_runs
    check("the modal run is a bake", bool(running) and running[-1].kind == "bake", [r.kind for r in running])
    state["step"] = "bake_wait"
    state["t0"] = time.time()
    return 0.2


def s_bake_wait():
    if state["operators"].active_runs:
        if time.time() - state["t0"] > 300:
            check("modal bake finishes", False, "still running after 300 s")
            finish()
        return 0.2
    bolt = bpy.data.objects["Bolt"]
    files = sorted(os.listdir(state["bake_dir"])) if os.path.isdir(state["bake_dir"]) else []
    check("modal bake wrote the maps", "Bolt_base_color.png" in files and "Bolt_rust.exr" in files, files)
    names = [s.material.name for s in bolt.material_slots if s.material]
    check("baked material shown", names and all(n == "Corrode Rust Bolt" for n in names), names)
    check("bake took", True, f"{time.time() - state['t0']:.1f} s")
    area = view3d()[1]
    area.tag_redraw()
    state["step"] = "bake_shot"
    return 20.0


def s_bake_shot():
    ok, path = screenshot("corrode_baked.png")
    check("screenshot corrode_baked.png", ok, path)
    finish()


STEPS = {"setup": s_setup, "tab": s_tab, "invoke_cancel": s_invoke_cancel,
         "wait_cancel": s_wait_cancel, "invoke": s_invoke, "wait": s_wait, "shot": s_shot,
         "preview_shot": s_preview_shot, "sw_invoke": s_sw_invoke, "sw_wait": s_sw_wait,
         "sw_shot": s_sw_shot, "atm_setup": s_atm_setup, "atm_invoke": s_atm_invoke,
         "atm_wait": s_atm_wait, "atm_shot": s_atm_shot, "bake_invoke": s_bake_invoke,
         "bake_wait": s_bake_wait, "bake_shot": s_bake_shot}


# A header-less, empty probe panel in the Corrode tab counts draws: panels only draw while
# their tab is the active one. (Replacing draw() of a registered panel crashes Blender.)
# Registered before the window first draws, so the sidebar opens on its usual first tab.
class CORRODE_PT_ui_test_probe(bpy.types.Panel):
    bl_space_type, bl_region_type, bl_category = 'VIEW_3D', 'UI', "Corrode"
    bl_label = "UI test probe"
    bl_options = {'HIDE_HEADER'}

    def draw(self, context):
        state["draws"] += 1


# A header-less probe under the atmospheric model's Contact & Aeration sub-panel: it draws only
# when the Simulation panel drew the atmospheric settings and its sub-panels passed their poll.
class CORRODE_PT_ui_test_atmospheric_probe(bpy.types.Panel):
    bl_space_type, bl_region_type, bl_category = 'VIEW_3D', 'UI', "Corrode"
    bl_label = "UI test atmospheric probe"
    bl_parent_id = "CORRODE_PT_contact"
    bl_options = {'HIDE_HEADER'}

    def draw(self, context):
        state["atm_draws"] = state.get("atm_draws", 0) + 1


def _watchdog():
    check("watchdog", False, "the UI test did not finish in 1200 s")
    finish()


bpy.utils.register_class(CORRODE_PT_ui_test_probe)
bpy.utils.register_class(CORRODE_PT_ui_test_atmospheric_probe)
bpy.app.timers.register(step, first_interval=2.0)
bpy.app.timers.register(_watchdog, first_interval=1200.0)
