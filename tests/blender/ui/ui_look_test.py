"""The Look panel in the real UI under Xvfb (run by run_ui.sh after ui_undo_test.py).

Steps, each a bpy.app.timers callback so the window keeps drawing between them:
  1. a small rusted torus (a seawater run, the Corrode Rust material shown) in the largest 3D
     viewport, the sidebar's Corrode tab shown (Ctrl+Tab until a probe panel draws)
  2. the Look panel draws: a probe sub-panel of it counts its draws (sub-panels draw only under
     an open, polled parent), and replays the panel's draw into a recorder: the preset menu, the
     four settings under their labels and the feature size as a factor with the lengths it gives
  3. a preset chosen from the sidebar (corrode.look_preset): the object's settings and the
     properties the material reads are the preset's -> OUTDIR/corrode_look.png (Material Preview,
     the sidebar scrolled to the Look panel)
  4. one undo takes the preset back
Results go to OUTDIR/ui_look_result.json; Blender quits with 0 when every check passed.
"""

import ast
import importlib
import json
import os
import sys
import time
import traceback
import types

import bpy

ARGS = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
OUTDIR = ARGS[ARGS.index("--outdir") + 1] if "--outdir" in ARGS else "/tmp/corrode-ui"
os.makedirs(OUTDIR, exist_ok=True)
HERE = os.path.dirname(os.path.abspath(__file__))

state = {"checks": [], "step": "setup", "started": time.time(), "draws": 0, "tries": 0, "look_draws": 0,
         "look_calls": []}


def _borrow(names):
    """The window helpers of ui_test.py without running that script (its definitions only)."""
    path = os.path.join(HERE, "ui_test.py")
    with open(path) as f:
        tree = ast.parse(f.read(), path)
    nodes = [n for n in tree.body if isinstance(n, ast.FunctionDef) and n.name in names]
    missing = set(names) - {n.name for n in nodes}
    if missing:
        raise RuntimeError(f"ui_test.py has no {sorted(missing)}")
    exec(compile(ast.Module(body=nodes, type_ignores=[]), path, "exec"), globals())


_borrow(("view3d", "call", "screenshot", "_image_varies", "_grab_x11", "_switch_tab", "corrode_package"))


def check(name, ok, detail=""):
    state["checks"].append({"name": name, "ok": bool(ok), "detail": str(detail)})
    print(f"UI-CHECK {'PASS' if ok else 'FAIL'} {name} {detail}", flush=True)
    return ok


def finish():
    ok = bool(state["checks"]) and all(c["ok"] for c in state["checks"])
    if not ok:
        try:
            screenshot("corrode_look_failure.png")
        except Exception:
            traceback.print_exc()
    with open(os.path.join(OUTDIR, "ui_look_result.json"), "w") as f:
        json.dump({"ok": ok, "checks": state["checks"], "seconds": round(time.time() - state["started"], 1)}, f,
                  indent=2)
    print(f"UI-RESULT {'PASS' if ok else 'FAIL'}", flush=True)
    sys.stdout.flush()
    os._exit(0 if ok else 1)


def module(path):
    return importlib.import_module(state["package"].__name__ + "." + path)


def torus():
    return bpy.data.objects["Torus"]


def sidebar_context():
    window, area, region, ui = view3d()
    obj = torus()
    return {"window": window, "screen": window.screen, "area": area, "region": ui, "active_object": obj,
            "object": obj}


def build_torus(name, segments, rings):
    import math

    verts, faces = [], []
    for i in range(segments):
        u = 2 * math.pi * i / segments
        for j in range(rings):
            v = 2 * math.pi * j / rings
            rr = 1.0 + 0.3 * math.cos(v)
            verts.append((rr * math.cos(u), rr * math.sin(u), 0.3 * math.sin(v)))
            a, b = i * rings + j, ((i + 1) % segments) * rings + j
            faces.append((a, b, ((i + 1) % segments) * rings + (j + 1) % rings, i * rings + (j + 1) % rings))
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata(verts, [], faces)
    obj = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(obj)
    return obj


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
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    obj = build_torus("Torus", 64, 24)
    view_layer = bpy.context.view_layer
    view_layer.objects.active = obj
    obj.select_set(True)
    current = obj.corrode.currents.add()
    current.direction = (1.0, 0.0, -0.3)
    obj.corrode.iterations = 30
    obj.corrode.use_occluders = False
    window, area, region, ui = view3d()
    area.spaces.active.show_region_ui = True
    call(bpy.ops.view3d.view_selected, {"window": window, "area": area, "region": region})
    result = call(bpy.ops.corrode.simulate, sidebar_context(), 'EXEC_DEFAULT')
    check("a seawater run to look at", result == {'FINISHED'}, result)
    call(bpy.ops.corrode.rust_material, sidebar_context(), action='SHOW')
    window.event_simulate(type='MOUSEMOVE', value='NOTHING', x=region.x + region.width // 3,
                          y=region.y + region.height // 5)  # no tooltip over the sidebar
    call(bpy.ops.ed.undo_push, sidebar_context(), message="Corrode look UI test setup")
    state["step"] = "tab"
    return 0.5


def s_tab():
    window, area, region, ui = view3d()
    if state["draws"] > 0:
        check("Corrode tab active in the sidebar", True, f"after {state['tries']} switch(es)")
        state["step"] = "look_drawn"
        state["t0"] = time.time()
        return 0.5
    if state["tries"] >= 16:
        check("Corrode tab active in the sidebar", False, "no switch worked")
        finish()
    state["tries"] += 1
    _switch_tab(window, ui, "Corrode")
    area.tag_redraw()
    return 0.5


def s_look_drawn():
    if state["look_draws"] == 0 and time.time() - state["t0"] < 10:
        view3d()[1].tag_redraw()
        return 0.3
    check("the Look panel draws in the Corrode tab", state["look_draws"] > 0, f"{state['look_draws']} draws")
    calls = state["look_calls"]
    props = [(c[1], c[2]) for c in calls if c[0] == "prop"]
    check("it draws the four settings", [name for name, _ in props] ==
          ["look_steel", "look_relief", "look_feature_scale", "look_tone"], props)
    check("under an artist's labels", [torus().corrode.bl_rna.properties[name].name for name, _ in props] ==
          ["Bare Steel", "Relief", "Feature Size", "Rust Tone"], props)
    check("and the preset menu", ("menu", "corrode.look_preset", "Presets") in calls, calls)
    labels = [c[1] for c in calls if c[0] == "label"]
    check("feature size as a factor with its lengths", labels[:3] == ["1.0×", "specks 1.4 mm", "blotches 2.2 cm"],
          labels)
    state["step"] = "preset"
    return 0.3


def s_preset():
    look = module("sim.look")
    rust = module("materials.rust")
    # undo=True: as a click on the menu item, which pushes the operator's undo step.
    result = call(bpy.ops.corrode.look_preset, sidebar_context(), 'EXEC_DEFAULT', True, preset='HEAVY_SCALE')
    check("a preset chosen from the sidebar", result == {'FINISHED'}, result)
    obj = torus()
    expected = look.LOOK_PRESETS["Heavy scale"]
    check("the object's look is the preset's", rust.object_look(obj) == expected, rust.object_look(obj))
    shown = {"steel": obj[rust.STEEL_PROPERTY], **{k: round(obj[p], 6) for k, p in rust.LOOK_PROPERTIES.items()}}
    check("the material's properties are the preset's", shown == expected, shown)
    window, area, region, ui = view3d()
    area.spaces.active.shading.type = 'MATERIAL'
    # The sidebar scrolled to its end, where Look sits above Bake Maps.
    x, y = ui.x + ui.width // 2, ui.y + ui.height // 2
    window.event_simulate(type='MOUSEMOVE', value='NOTHING', x=x, y=y)
    for _ in range(60):
        window.event_simulate(type='WHEELDOWNMOUSE', value='PRESS', x=x, y=y)
    window.event_simulate(type='MOUSEMOVE', value='NOTHING', x=region.x + region.width // 3,
                          y=region.y + region.height // 5)
    area.tag_redraw()
    state["step"] = "shot"
    return 30.0  # EEVEE compiles the material's shaders (slowly on llvmpipe)


def s_shot():
    ok, path = screenshot("corrode_look.png")
    check("screenshot corrode_look.png", ok, path)
    call(bpy.ops.ed.undo, sidebar_context())
    look = module("sim.look")
    obj = torus()
    back = module("materials.rust").object_look(obj)
    check("one undo takes the preset back", back == look.LOOK_DEFAULTS, back)
    finish()


STEPS = {"setup": s_setup, "tab": s_tab, "look_drawn": s_look_drawn, "preset": s_preset, "shot": s_shot}


class Recorder:
    """Stands in for a UILayout: records the props, menus and labels drawn into it."""

    def __init__(self, calls):
        self.calls = calls

    def __getattr__(self, name):
        def method(*args, **kwargs):
            if name == "prop":
                self.calls.append(("prop", args[1], kwargs.get("text")))
            elif name == "operator_menu_enum":
                self.calls.append(("menu", args[0], kwargs.get("text")))
            elif name == "label":
                self.calls.append(("label", kwargs.get("text")))
            return Recorder(self.calls)
        return method


class CORRODE_PT_ui_look_probe(bpy.types.Panel):
    """Draws only while the Corrode tab is the active one (counts the draws)."""
    bl_space_type, bl_region_type, bl_category = 'VIEW_3D', 'UI', "Corrode"
    bl_label = "UI look probe"
    bl_options = {'HIDE_HEADER'}

    def draw(self, context):
        state["draws"] += 1


class CORRODE_PT_ui_look_panel_probe(bpy.types.Panel):
    """A header-less sub-panel of Look: draws only when the Look panel is there and open; replays
    the Look panel's draw, in this context, into a Recorder."""
    bl_space_type, bl_region_type, bl_category = 'VIEW_3D', 'UI', "Corrode"
    bl_label = "UI look panel probe"
    bl_parent_id = "CORRODE_PT_look"
    bl_options = {'HIDE_HEADER'}

    def draw(self, context):
        state["look_draws"] += 1
        if not state["look_calls"] and "package" in state:
            panel = module("ui.look_panels").CORRODE_PT_look
            panel.draw(types.SimpleNamespace(layout=Recorder(state["look_calls"]), mesh_object=panel.mesh_object),
                       context)


def _watchdog():
    check("watchdog", False, "the look UI test did not finish in 300 s")
    finish()


bpy.utils.register_class(CORRODE_PT_ui_look_probe)
bpy.utils.register_class(CORRODE_PT_ui_look_panel_probe)
bpy.app.timers.register(step, first_interval=2.0)
bpy.app.timers.register(_watchdog, first_interval=300.0)
