"""Corrode batch command line: compute fields, simulate rust and show materials on objects of
a .blend, headless.

    blender -b scene.blend --addons corrode -P <add-on folder>/batch.py -- \\
        --objects NAME [NAME ...] [--fields] [--simulate {seawater,atmospheric}] [--seed N] \\
        [--iterations N] [--frequency {1,1/2,1/3}] [--steady I] [--seeds K] [--plot PATH] \\
        [--blisters] [--trigger-deviations X] [--pit-trigger-deviations X] \\
        [--crack-trigger-deviations X] [--seeds-by-index] \\
        [--years Y] [--corrosivity CLASS] [--thickness M] [--start-points N] \\
        [--climate-temperature C] [--climate-humidity PERCENT] [--climate-so2 RATE] \\
        [--climate-chloride RATE] [--new-start-points | --no-new-start-points] \\
        [--mode {uniform,pitting}] [--pitting-factor F] [--pit-share S] [--resolution R] \\
        [--nobility METAL] [--partners NAME ...] [--k-ext K] [--contact-tolerance M] \\
        [--max-galvanic-factor F] [--aeration | --no-aeration] [--aeration-distance M] \\
        [--scratch-strength S] [--grease-factor F] \\
        [--show-rust] [--uv-create] [--bake DIR] [--bake-resolution R] [--bake-margin M] \\
        [--bake-formats exr,png] [--bake-preset {gltf,unreal,unity}] [--bake-material {render,export}] \\
        [--current DX DY DZ INTENSITY SPREAD]... [--up {+Z,-Z,+Y,-Y,+X,-X}] \\
        [--salt-scale M] [--curvature-radius M] [--max-accessibility M] [--no-occluders] \\
        [--share-rays | --no-share-rays] \\
        [--look-preset NAME] [--steel {weathered,machined,mill_scale}] [--relief X] \\
        [--feature-scale X] [--tone X] \\
        [--preview FIELD] [--save OUT.blend]

--objects       objects to process (mesh objects of the file's view layer)
--fields        compute the environment fields and tendencies (corrode.compute_fields) and write
                the rust_field_* / rust_tendency_* attributes
--simulate MODEL
                grow rust with MODEL (corrode.simulate). seawater writes rust_magnetite,
                rust_hematite, rust_blister (height, m), rust_deposit, rust_pit, rust_crack,
                rust_age, rust_loss, rust_thickness, rust_front, rust_color, rust_roughness,
                rust_metallic (and with a UV map its texel maps); atmospheric
                (on the object's UV map) writes rust_loss (m), rust_hole, rust_magnetite,
                rust_hematite, rust_goethite, rust_lepidocrocite, rust_maghemite, rust_thickness,
                rust_front, rust_roughness, rust_age (years), rust_color, rust_metallic and packs the texel
                maps as the images "Corrode Maps <object> loss|oxides|surface"
--iterations N  derivation steps of the seawater model (default: the object's setting, 69)
--frequency F   how often the current changes, seed 000 Table 1: 1, 1/2 or 1/3
--steady I      current I (counted from 1) flows all the time instead of the swing
--seeds K       rust seeds of the axiom
--plot PATH     write the history plot (coverage per layer against iteration) to PATH, a PNG;
                with several objects the object's name is added before the extension.
                Without it the plot goes to Blender's temporary folder. Either way it is packed
                into the saved file as the image "Corrode History <object>"
--blisters      add the shape key "Corrode Blisters" (vertex + normal * rust_blister)
--trigger-deviations X, --pit-trigger-deviations X, --crack-trigger-deviations X
                standard deviations above its mean a blister/deposit, pit or crack tendency must
                stand to breed that layer (seawater; defaults 1.5, 2.5, 2)
--seeds-by-index
                draw the seawater seeds by node index instead of by position
--years Y       exposure time of the atmospheric model, years
--corrosivity CLASS
                C1..C5, CX (ISO 9223), very-low, low, medium, high, very-high (seed 001 Table 3),
                climate (ISO 9223 dose-response of the --climate-* values), or K,N for the law
                w(t) = K t^N (g/m², years)
--climate-temperature C, --climate-humidity PERCENT, --climate-so2 RATE, --climate-chloride RATE
                the site of the climate corrosivity: annual mean temperature (°C, -50 to 60),
                relative humidity (%, 0 to 100), SO₂ and chloride deposition (mg/(m²·day),
                >= 0); they need --corrosivity climate unless the object already uses it
--thickness M   metal sheet thickness in metres (default 0.0012)
--start-points N
                where the rust starts (seed 001: n0)
--new-start-points, --no-new-start-points
                add up to N new start points from time to time, or keep the first ones only
--mode MODE     uniform or pitting; --pitting-factor F: how much faster pits corrode;
                --pit-share S: share of the texels that pit (0 to 1)
--resolution R  texels along each side of the UV map
--nobility METAL
                the objects' metal in the galvanic series: magnesium, zinc, aluminium,
                carbon-steel, cast-iron, lead, tin, brass, copper, bronze, stainless-steel,
                titanium, gold (a partner's metal is the partner's own setting)
--partners NAME ...
                mesh objects in contact (galvanic couples); replaces the objects' own partners
--k-ext K       start-point weight on contact and aeration faces (>= 1)
--contact-tolerance M
                surfaces closer than M metres touch (0: automatic)
--max-galvanic-factor F
                clamp of the galvanic acceleration, the protected/corroded area ratio (>= 1)
--aeration, --no-aeration
                whether faces sheltered unlike their neighbours start rust more often;
                --aeration-distance M: how far sheltering geometry counts (metres, 0: automatic)
--scratch-strength S, --grease-factor F
                start-point factor where the painted vertex group corrode_scratch (S >= 1) or
                corrode_grease (F, 0.001 to 1) has weight 1; paint the groups in the file (a
                warning says when an object has none)
--show-rust     show the Corrode Rust material (rust_color, rust_roughness, rust_metallic)
--uv-create     give objects without a UV map one first (corrode.uv_create: Smart UV Project
                with an island margin), as --simulate atmospheric and --bake need
--bake DIR      bake each object's rust into maps in DIR (corrode.bake: <object>_rust.exr with
                every layer, base colour, roughness, metallic, normal, height, opacity; names
                made safe) and show the baked Corrode Rust material; --bake-resolution R
                (texels per side, default the object's setting), --bake-margin M (texels),
                --bake-formats exr,png (default both), --bake-preset gltf|unreal|unity (packed
                maps for an engine), --bake-material render|export (the Corrode Rust material
                with Time playback, or a plain Principled BSDF that glTF/FBX exporters read)
--seed N        seed of the salt noise, sample jitter and the seawater model
--current ...   an ocean current: direction the water flows to (world space), intensity, spread
                (half-angle in degrees); repeat for several; replaces the objects' own currents
--up AXIS       world up axis (default: each object's setting, +Z unless changed)
--salt-scale, --curvature-radius, --max-accessibility
                lengths in metres (see the Fields panel); 0 lets Corrode choose
--no-occluders  other objects do not shadow currents or bound accessibility
--share-rays, --no-share-rays
                on dense meshes neighbouring vertices share their rays (the default), or every
                vertex traces all of its own (slower, each vertex's own estimate)
--look-preset NAME, --steel CONDITION, --relief X, --feature-scale X, --tone X
                the look of the rust (the Look panel), set on the objects before any run,
                --show-rust or --bake, so the material shows it and the maps are baked with it:
                --look-preset "Fresh rust", "Weathered steel", "Marine" or "Heavy scale" (quote
                the name; case, spaces and hyphens do not matter) sets all four, the other flags
                change it further; without a preset, settings not given keep the object's own.
                --steel: the bare steel, weathered (grey, matte), machined (bright, smooth) or
                mill_scale (hot-rolled blue-black oxide, rough); --relief: 0 (flat) to 4, 1 as
                measured; --feature-scale: every feature length times X, 0.05 to 20 (at 1 specks
                0.3-2 mm, pit craters 0.3-3 mm, plates 2-20 mm, blotches 5-30 mm); --tone: -1
                (fresher, orange) to 1 (older, darker brown)
--preview FIELD show the Corrode Preview material with FIELD: curvature_max, curvature_gaussian,
                curvature_mean, accessibility, orientation, salt, current_N, or a rust type
                (magnetite, hematite, blister, deposit, pit, crack), or a full attribute name
--save OUT      write the result to OUT.blend; without it the opened file is saved in place

Object settings given here are stored on the objects (Object.corrode), so the saved file
remembers them. Exit status: 0 on success, 1 when a run fails, 2 for bad arguments or names;
nothing is saved unless every object succeeded.

On Blender 4.2+ the add-on is an extension named bl_ext.<repository>.corrode: pass that name to
--addons (e.g. --addons bl_ext.user_default.corrode) or leave it enabled in the preferences.
Run as a script, this file finds the enabled Corrode package ('corrode' or 'bl_ext.*.corrode')
and calls its batch.main(argv).
"""

import argparse
import math
import os
import sys

MODELS = ("seawater", "atmospheric")
CORROSIVITY_CLASSES = {"c1": 'C1', "c2": 'C2', "c3": 'C3', "c4": 'C4', "c5": 'C5', "cx": 'CX',
                       "very-low": 'VERY_LOW', "low": 'LOW', "medium": 'MEDIUM', "high": 'HIGH',
                       "very-high": 'VERY_HIGH', "climate": 'CLIMATE'}
ISO9223_KEYS = ("c1", "c2", "c3", "c4", "c5", "cx")  # named "C1..C5, CX" in messages
# The site of the climate corrosivity; they are used only when the corrosivity is Climate.
CLIMATE_FLAGS = ("--climate-temperature", "--climate-humidity", "--climate-so2", "--climate-chloride")
# Numeric atmospheric flags: the Object.corrode setting each one sets and the unit its message
# names. The allowed range is the setting's own hard min/max (_setting_range), so the batch
# accepts exactly what the panel does.
ATMOSPHERIC_NUMBERS = {
    "--years": ("atmospheric_years", "years"),
    "--climate-temperature": ("climate_temperature", "°C"),
    "--climate-humidity": ("climate_humidity", "%"),
    "--climate-so2": ("climate_so2", "mg/(m²·day)"),
    "--climate-chloride": ("climate_chloride", "mg/(m²·day)"),
    "--thickness": ("thickness", "metres"),
    "--start-points": ("start_points", None),
    "--pitting-factor": ("pitting_factor", None),
    "--pit-share": ("pit_share", None),
    "--resolution": ("resolution", None),
    "--k-ext": ("k_ext", None),
    "--contact-tolerance": ("contact_tolerance", "metres"),
    "--max-galvanic-factor": ("max_galvanic_factor", None),
    "--aeration-distance": ("aeration_distance", "metres"),
    "--scratch-strength": ("scratch_strength", None),
    "--grease-factor": ("grease_factor", None),
}
ATMOSPHERIC_MODES = {"uniform": 'UNIFORM', "pitting": 'PITTING'}
FREQUENCIES = ("1", "1/2", "1/3")
BAKE_PRESETS = ("gltf", "unreal", "unity")
BAKE_FORMATS = ("exr", "png")
UP_CHOICES = {"+Z": 'POS_Z', "-Z": 'NEG_Z', "+Y": 'POS_Y', "-Y": 'NEG_Y', "+X": 'POS_X', "-X": 'NEG_X'}
# Numeric look flags: the corrode.sim.look setting, the Object.corrode property whose hard range
# bounds it (as for the atmospheric flags) and what its message says it counts.
LOOK_NUMBERS = {
    "--relief": ("relief", "look_relief", "times the measured relief"),
    "--feature-scale": ("feature_scale", "look_feature_scale", "times the measured feature lengths"),
    "--tone": ("tone", "look_tone", "-1 fresher, 1 older"),
}


class BatchError(Exception):
    """Bad arguments or names; exit status 2."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise BatchError(f"{message}\n{self.format_usage().strip()}")


def build_parser():
    from .sim.look import STEEL_CONDITIONS

    parser = _Parser(prog="blender -b FILE.blend --addons corrode -P batch.py --",
                     description="Compute Corrode fields and simulate rust on objects of a .blend file.")
    parser.add_argument("--objects", nargs="+", required=True, metavar="NAME")
    parser.add_argument("--fields", action="store_true", help="compute fields and tendencies")
    parser.add_argument("--simulate", choices=MODELS, help="grow rust with this model")
    parser.add_argument("--iterations", type=int)
    parser.add_argument("--frequency", choices=FREQUENCIES)
    parser.add_argument("--steady", type=int, metavar="I")
    parser.add_argument("--seeds", type=int, metavar="K")
    parser.add_argument("--plot", metavar="PATH")
    parser.add_argument("--blisters", action="store_true")
    parser.add_argument("--trigger-deviations", type=float, metavar="X")
    parser.add_argument("--pit-trigger-deviations", type=float, metavar="X")
    parser.add_argument("--crack-trigger-deviations", type=float, metavar="X")
    parser.add_argument("--seeds-by-index", action="store_true")
    parser.add_argument("--years", type=float, metavar="Y")
    parser.add_argument("--corrosivity", metavar="CLASS")
    parser.add_argument("--climate-temperature", type=float, metavar="C")
    parser.add_argument("--climate-humidity", type=float, metavar="PERCENT")
    parser.add_argument("--climate-so2", type=float, metavar="RATE")
    parser.add_argument("--climate-chloride", type=float, metavar="RATE")
    parser.add_argument("--thickness", type=float, metavar="M")
    parser.add_argument("--start-points", type=int, metavar="N")
    parser.add_argument("--new-start-points", action=argparse.BooleanOptionalAction, default=None)
    parser.add_argument("--mode", choices=sorted(ATMOSPHERIC_MODES))
    parser.add_argument("--pitting-factor", type=float, metavar="F")
    parser.add_argument("--pit-share", type=float, metavar="S")
    parser.add_argument("--resolution", type=int, metavar="R")
    parser.add_argument("--nobility", metavar="METAL")
    parser.add_argument("--partners", nargs="+", metavar="NAME")
    parser.add_argument("--k-ext", type=float, metavar="K")
    parser.add_argument("--contact-tolerance", type=float, metavar="M")
    parser.add_argument("--max-galvanic-factor", type=float, metavar="F")
    parser.add_argument("--aeration", action=argparse.BooleanOptionalAction, default=None)
    parser.add_argument("--aeration-distance", type=float, metavar="M")
    parser.add_argument("--scratch-strength", type=float, metavar="S")
    parser.add_argument("--grease-factor", type=float, metavar="F")
    parser.add_argument("--show-rust", action="store_true")
    parser.add_argument("--uv-create", action="store_true")
    parser.add_argument("--bake", metavar="DIR")
    parser.add_argument("--bake-resolution", type=int, metavar="R")
    parser.add_argument("--bake-margin", type=int, metavar="M")
    parser.add_argument("--bake-formats", metavar="exr,png")
    parser.add_argument("--bake-preset", choices=BAKE_PRESETS)
    parser.add_argument("--bake-material", choices=("render", "export"))
    parser.add_argument("--seed", type=int)
    parser.add_argument("--current", nargs=5, type=float, action="append", default=[],
                        metavar=("DX", "DY", "DZ", "INTENSITY", "SPREAD"))
    parser.add_argument("--up", choices=sorted(UP_CHOICES))
    parser.add_argument("--salt-scale", type=float)
    parser.add_argument("--curvature-radius", type=float)
    parser.add_argument("--max-accessibility", type=float)
    parser.add_argument("--no-occluders", action="store_true")
    parser.add_argument("--share-rays", action=argparse.BooleanOptionalAction, default=None)
    parser.add_argument("--look-preset", metavar="NAME",
                        help='the look of a preset: "Fresh rust", "Weathered steel", "Marine", "Heavy scale"')
    parser.add_argument("--steel", choices=STEEL_CONDITIONS, help="the bare steel")
    parser.add_argument("--relief", type=float, metavar="X", help="the rust's relief, 0 (flat) to 4; 1 as measured")
    parser.add_argument("--feature-scale", type=float, metavar="X",
                        help="every feature length times X, 0.05 to 20 (1: specks 0.3-2 mm, blotches 5-30 mm)")
    parser.add_argument("--tone", type=float, metavar="X", help="-1 fresher, orange rust to 1 older, darker brown")
    parser.add_argument("--preview", metavar="FIELD")
    parser.add_argument("--save", metavar="OUT.blend")
    return parser


def script_arguments(argv=None):
    """The arguments after Blender's '--' separator."""
    argv = sys.argv if argv is None else argv
    return argv[argv.index("--") + 1:] if "--" in argv else []


def parse(argv):
    args = build_parser().parse_args(argv)
    args.look = _look_flags(args)
    if not (args.fields or args.preview or args.simulate or args.show_rust or args.bake or args.uv_create
            or args.look is not None):
        raise BatchError("nothing to do: give --fields, --simulate MODEL, --preview FIELD, "
                         "--show-rust, --bake DIR and/or a look (--look-preset NAME, --steel, --relief, "
                         "--feature-scale, --tone)")
    bake_options = {"--bake-resolution": args.bake_resolution, "--bake-margin": args.bake_margin,
                    "--bake-formats": args.bake_formats, "--bake-preset": args.bake_preset,
                    "--bake-material": args.bake_material}
    given = [name for name, value in bake_options.items() if value is not None]
    if given and not args.bake:
        raise BatchError(f"{', '.join(given)} need --bake DIR")
    if args.bake_resolution is not None and not 16 <= args.bake_resolution <= 16384:
        raise BatchError("--bake-resolution must be between 16 and 16384")
    if args.bake_margin is not None and not 0 <= args.bake_margin <= 256:
        raise BatchError("--bake-margin must be between 0 and 256")
    if args.bake_formats is not None:
        formats = [f.strip().lower() for f in args.bake_formats.split(",") if f.strip()]
        unknown = [f for f in formats if f not in BAKE_FORMATS]
        if unknown or not formats:
            raise BatchError(f"--bake-formats takes some of {','.join(BAKE_FORMATS)}, got '{args.bake_formats}'")
        args.bake_formats = formats
    for model, options in (("seawater", {
            "--iterations": args.iterations, "--frequency": args.frequency, "--steady": args.steady,
            "--seeds": args.seeds, "--plot": args.plot, "--blisters": args.blisters or None,
            "--trigger-deviations": args.trigger_deviations,
            "--pit-trigger-deviations": args.pit_trigger_deviations,
            "--crack-trigger-deviations": args.crack_trigger_deviations,
            "--seeds-by-index": args.seeds_by_index or None}),
            ("atmospheric", {
            **{flag: _flag_value(args, flag) for flag in ATMOSPHERIC_NUMBERS},
            "--corrosivity": args.corrosivity, "--new-start-points": args.new_start_points,
            "--mode": args.mode, "--nobility": args.nobility, "--partners": args.partners,
            "--aeration": args.aeration})):
        given = [name for name, value in options.items() if value is not None]
        if given and args.simulate != model:
            raise BatchError(f"{', '.join(given)} need --simulate {model}")
    for name in ("trigger_deviations", "pit_trigger_deviations", "crack_trigger_deviations"):
        value = getattr(args, name)
        if value is not None and value < 0.0:
            raise BatchError(f"--{name.replace('_', '-')} must be >= 0")
    if args.corrosivity is not None:
        args.corrosivity_setting = corrosivity_setting(args.corrosivity)
    for flag, (setting, unit) in ATMOSPHERIC_NUMBERS.items():
        _check_range(flag, _flag_value(args, flag), setting, unit)
    args.climate_flags = [flag for flag in CLIMATE_FLAGS if _flag_value(args, flag) is not None]
    if args.climate_flags and args.corrosivity is not None and args.corrosivity_setting[0] != 'CLIMATE':
        raise BatchError(f"{', '.join(args.climate_flags)} need --corrosivity climate, "
                         f"not --corrosivity {args.corrosivity}")
    if args.nobility is not None:
        args.nobility_setting = nobility_setting(args.nobility)
    if args.iterations is not None and args.iterations < 0:
        raise BatchError("--iterations must be >= 0")
    if args.seeds is not None and args.seeds < 1:
        raise BatchError("--seeds must be >= 1")
    if args.steady is not None:
        if args.steady < 1:
            raise BatchError("--steady counts currents from 1")
        if args.current and args.steady > len(args.current):
            raise BatchError(f"--steady {args.steady}: there are {len(args.current)} currents")
    if args.seed is not None and args.seed < 0:
        raise BatchError("--seed must be >= 0")
    for i, (dx, dy, dz, intensity, spread) in enumerate(args.current):
        if dx == dy == dz == 0.0:
            raise BatchError(f"--current #{i + 1}: the direction must not be zero")
        if intensity < 0.0:
            raise BatchError(f"--current #{i + 1}: intensity must be >= 0")
        if not 0.0 <= spread <= 89.9:
            raise BatchError(f"--current #{i + 1}: spread must be between 0 and 89.9 degrees")
    for name in ("salt_scale", "curvature_radius", "max_accessibility"):
        value = getattr(args, name)
        if value is not None and value < 0.0:
            raise BatchError(f"--{name.replace('_', '-')} must be >= 0")
    return args


def _flag_value(args, flag):
    return getattr(args, flag[2:].replace("-", "_"))


def look_preset_name(text):
    """The corrode.sim.look.LOOK_PRESETS name a --look-preset value means."""
    from .sim.look import LOOK_PRESETS

    names = {_choice_key(name): name for name in LOOK_PRESETS}
    if _choice_key(text) not in names:
        raise BatchError(f"--look-preset {text!r}: choose one of {', '.join(repr(n) for n in LOOK_PRESETS)}")
    return names[_choice_key(text)]


def _look_flags(args):
    """What the look flags set: {"preset": LOOK_PRESETS name or None, "settings": the
    corrode.sim.look settings given}, or None when none is given. Raises BatchError."""
    settings = {"steel": args.steel} if args.steel is not None else {}
    for flag, (key, setting, unit) in LOOK_NUMBERS.items():
        value = _flag_value(args, flag)
        _check_range(flag, value, setting, unit)
        if value is not None:
            settings[key] = value
    preset = look_preset_name(args.look_preset) if args.look_preset is not None else None
    if preset is None and not settings:
        return None
    return {"preset": preset, "settings": settings}


def _setting_range(name):
    """The hard (min, max) of Object.corrode.<name>; None where the property sets no limit."""
    import bpy

    prop = bpy.types.Object.bl_rna.properties["corrode"].fixed_type.properties[name]
    low, high = prop.hard_min, prop.hard_max
    if prop.type == 'FLOAT':
        # RNA keeps float limits as float32 (0.001 reads 0.0010000000475); 7 digits give them back.
        low, high = float(f"{low:.7g}"), float(f"{high:.7g}")
        unlimited = 1e38
    else:
        unlimited = 2 ** 31 - 1
    return (None if low <= -unlimited else low), (None if high >= unlimited else high)


def _check_range(flag, value, setting, unit=None):
    """Refuse a value outside the hard range of Object.corrode.<setting>, which Blender would
    otherwise clamp without a word."""
    if value is None:
        return
    low, high = _setting_range(setting)
    if math.isfinite(value) and (low is None or value >= low) and (high is None or value <= high):
        return
    unit = f" ({unit})" if unit else ""
    if low is not None and high is not None:
        raise BatchError(f"{flag} must be between {low:g} and {high:g}{unit}")
    if low is not None:
        raise BatchError(f"{flag} must be >= {low:g}{unit}")
    if high is not None:
        raise BatchError(f"{flag} must be <= {high:g}{unit}")
    raise BatchError(f"{flag} must be a finite number{unit}")


def _choice_key(text):
    return text.strip().lower().replace(" ", "-").replace("_", "-")


def corrosivity_setting(text):
    """(corrosivity id, custom (k, n) or None) for a --corrosivity value."""
    key = _choice_key(text)
    if key in CORROSIVITY_CLASSES:
        return CORROSIVITY_CLASSES[key], None
    try:
        k, n = (float(part) for part in text.split(","))
    except ValueError:
        raise BatchError(f"--corrosivity {text!r}: give C1..C5, CX, "
                         f"{', '.join(k for k in CORROSIVITY_CLASSES if k not in ISO9223_KEYS)} "
                         "or K,N") from None
    (k_low, k_high), (n_low, n_high) = _setting_range("custom_k"), _setting_range("custom_n")
    if not (math.isfinite(k) and k >= k_low and (k_high is None or k <= k_high)
            and math.isfinite(n) and n_low <= n <= n_high):
        k_range = f">= {k_low:g}" if k_high is None else f"between {k_low:g} and {k_high:g}"
        raise BatchError(f"--corrosivity {text!r}: K must be {k_range} "
                         f"and N between {n_low:g} and {n_high:g}")
    return 'CUSTOM', (k, n)


def nobility_choices():
    """--nobility values (the metals of the galvanic series, least noble first) and their ids."""
    import bpy

    prop = bpy.types.Object.bl_rna.properties["corrode"].fixed_type.properties["nobility"]
    return {_choice_key(item.identifier): item.identifier for item in prop.enum_items}


def nobility_setting(text):
    """The Object.corrode.nobility id for a --nobility value."""
    choices = nobility_choices()
    key = _choice_key(text)
    if key not in choices:
        raise BatchError(f"--nobility {text!r}: choose one of {', '.join(choices)}")
    return choices[key]


def _apply_look(obj, look):
    """Put the look flags' look on `obj`: the preset's settings (or the object's own without one),
    changed by the settings given; the material's properties follow (materials.rust)."""
    from .materials import rust
    from .sim.look import look_settings

    base = look_settings(preset=look["preset"]) if look["preset"] is not None else rust.object_look(obj)
    rust.set_look_properties(obj, {**base, **look["settings"]})
    shown = rust.object_look(obj)
    print(f"corrode batch: '{obj.name}': look: {shown['steel'].replace('_', ' ')} steel, relief "
          f"{shown['relief']:g}, feature size {shown['feature_scale']:g}×, tone {shown['tone']:+g}")


def _apply_settings(obj, args):
    settings = obj.corrode
    if args.look is not None:
        _apply_look(obj, args.look)
    if args.seed is not None:
        settings.seed = args.seed
    if args.up is not None:
        settings.up_axis = UP_CHOICES[args.up]
    if args.salt_scale is not None:
        settings.salt_scale = args.salt_scale
    if args.curvature_radius is not None:
        settings.curvature_radius = args.curvature_radius
    if args.max_accessibility is not None:
        settings.max_accessibility = args.max_accessibility
    if args.no_occluders:
        settings.use_occluders = False
    if args.share_rays is not None:
        settings.share_rays = args.share_rays
    if args.iterations is not None:
        settings.iterations = args.iterations
    if args.frequency is not None:
        settings.frequency = args.frequency
    if args.steady is not None:
        settings.steady = True
        settings.steady_current = args.steady
    if args.seeds is not None:
        settings.seeds = args.seeds
    if args.blisters:
        settings.blister_displacement = True
    for name in ("trigger_deviations", "pit_trigger_deviations", "crack_trigger_deviations"):
        if getattr(args, name) is not None:
            setattr(settings, name, getattr(args, name))
    if args.seeds_by_index:
        settings.seeds_by_position = False
    if args.simulate:
        settings.model = args.simulate.upper()
    _apply_atmospheric(settings, args)
    if args.current:
        settings.currents.clear()
        for i, (dx, dy, dz, intensity, spread) in enumerate(args.current):
            current = settings.currents.add()
            current.name = f"Current {i + 1}"
            current.direction = (dx, dy, dz)
            current.intensity = intensity
            current.spread = math.radians(spread)
        settings.active_current = 0


def _apply_atmospheric(settings, args):
    import bpy

    for flag, (setting, _) in ATMOSPHERIC_NUMBERS.items():
        if _flag_value(args, flag) is not None:
            setattr(settings, setting, _flag_value(args, flag))
    if args.corrosivity is not None:
        settings.corrosivity, custom = args.corrosivity_setting
        if custom is not None:
            settings.custom_k, settings.custom_n = custom
    if args.new_start_points is not None:
        settings.add_start_points = args.new_start_points
    if args.mode is not None:
        settings.atmospheric_mode = ATMOSPHERIC_MODES[args.mode]
    if args.nobility is not None:
        settings.nobility = args.nobility_setting
    if args.aeration is not None:
        settings.aeration = args.aeration
    if args.partners is not None:
        settings.partners.clear()
        for name in args.partners:
            settings.partners.add().object = bpy.data.objects[name]


def _warn_missing_masks(obj, args):
    """A strength without its painted vertex group changes nothing: tell the TD."""
    from .blender import naming

    for flag, value, group in (("--scratch-strength", args.scratch_strength, naming.SCRATCH_GROUP),
                               ("--grease-factor", args.grease_factor, naming.GREASE_GROUP)):
        if value is not None and obj.vertex_groups.get(group) is None:
            print(f"corrode batch: warning: '{obj.name}' has no vertex group {group}; {flag} is "
                  "stored but has no effect until it is painted", file=sys.stderr)


def _resolve_objects(names):
    import bpy

    view_layer = bpy.context.view_layer
    objects = []
    for name in names:
        obj = bpy.data.objects.get(name)
        if obj is None:
            available = ", ".join(sorted(o.name for o in bpy.data.objects if o.type == 'MESH'))
            raise BatchError(f"no object named '{name}' (mesh objects: {available or 'none'})")
        if obj.type != 'MESH':
            raise BatchError(f"'{name}' is a {obj.type.lower()} object, not a mesh")
        if view_layer.objects.get(obj.name) is None:
            raise BatchError(f"'{name}' is not in the view layer '{view_layer.name}'")
        objects.append(obj)
    return objects


def _plot_path(args, obj, count):
    if not args.plot:
        return ""
    path = os.path.abspath(args.plot)
    if count > 1:
        stem, ext = os.path.splitext(path)
        safe = "".join(c if c.isalnum() or c in "-_" else "_" for c in obj.name)
        path = f"{stem}_{safe}{ext or '.png'}"
    return path


def _compute(obj, operator="compute_fields", **kwargs):
    """Run corrode.<operator> on obj; returns an error message or None."""
    import bpy

    view_layer = bpy.context.view_layer
    view_layer.objects.active = obj
    for other in view_layer.objects:
        if other is not None:
            other.select_set(other == obj)
    try:
        result = getattr(bpy.ops.corrode, operator)('EXEC_DEFAULT', **kwargs)
    except RuntimeError as exc:  # the operator reported an error
        return str(exc).strip()
    if result != {'FINISHED'}:
        return f"{operator} ended with {sorted(result)}"
    return None


def _print_seawater(obj, plot):
    from .blender import naming

    image = obj.corrode.history_image
    written = [n for n in naming.SEAWATER_ATTRIBUTES if n in obj.data.attributes]
    coverage = ", ".join(f"{t} {image.get('corrode_coverage_' + t, 0.0) * 100:.1f}%"
                         for t in naming.RUST_TYPES)
    print(f"corrode batch: '{obj.name}': seawater, {image.get('corrode_iterations', 0)} "
          f"iterations, {len(written)} attributes; coverage {coverage}")
    if plot:
        print(f"corrode batch: '{obj.name}': history plot {plot}")


def _print_atmospheric(obj):
    from .blender import atmospheric_run
    from .ui.operators import atmospheric_summary

    report = obj.corrode.get(atmospheric_run.REPORT_KEY)
    report = report.to_dict() if hasattr(report, "to_dict") else dict(report or {})
    written = [n for n in atmospheric_run.ATMOSPHERIC_ATTRIBUTES if n in obj.data.attributes]
    print(f"corrode batch: '{obj.name}': atmospheric, {obj.corrode.atmospheric_years:g} years, "
          f"{len(written)} attributes; {atmospheric_summary(report)}; maps {report.get('images', '')}")


def _bake_options(args):
    """Keyword arguments of corrode.bake for the --bake* flags."""
    options = {"directory": os.path.abspath(args.bake)}
    if args.bake_resolution is not None:
        options["resolution"] = args.bake_resolution
    if args.bake_margin is not None:
        options["margin"] = args.bake_margin
    if args.bake_formats is not None:
        options["formats"] = {f.upper() for f in args.bake_formats}
    if args.bake_preset is not None:
        options["preset"] = args.bake_preset.upper()
    if args.bake_material is not None:
        options["material"] = args.bake_material.upper()
    return options


def _print_bake(obj):
    from .blender import bake_run

    report = obj.corrode.get(bake_run.BAKE_REPORT_KEY)
    report = report.to_dict() if hasattr(report, "to_dict") else dict(report or {})
    files = sorted(v for k, v in report.items() if k.startswith("file_"))
    print(f"corrode batch: '{obj.name}': baked {len(files)} files at {report.get('resolution', 0)}² "
          f"in {report.get('seconds', 0.0):.1f} s into {report.get('folder', '')}: {', '.join(files)}")


def _fail(obj, error, status=1):
    """Report a run that stopped on `obj`; the file is left unsaved. Returns the exit status."""
    print(f"corrode batch: '{obj.name}': {error}", file=sys.stderr)
    print("corrode batch: nothing was saved", file=sys.stderr)
    return status


def main(argv=None):
    """Run the batch command; `argv` are the arguments after '--'. Returns the exit status."""
    import bpy

    from .blender import naming
    from .materials import preview, rust

    argv = script_arguments() if argv is None else list(argv)
    try:
        args = parse(argv)
        objects = _resolve_objects(args.objects)
        partners = _resolve_objects(args.partners or [])
        for obj in objects:
            if obj in partners:
                raise BatchError(f"'{obj.name}' cannot be its own partner")
            if args.simulate == "atmospheric" and len(obj.data.uv_layers) == 0 and not args.uv_create:
                # Refused before any run, so no object is half done.
                raise BatchError(f"'{obj.name}' has no UV map: --simulate atmospheric runs on the "
                                 "UV texels; unwrap it first or add --uv-create")
            if args.bake and len(obj.data.uv_layers) == 0 and not args.uv_create:
                raise BatchError(f"'{obj.name}' has no UV map: --bake bakes into the UV layout; "
                                 "unwrap it first or add --uv-create")
            if args.simulate == "atmospheric" and args.climate_flags and args.corrosivity is None \
                    and obj.corrode.corrosivity != 'CLIMATE':
                # The climate values would be stored but not used: say so rather than run.
                raise BatchError(f"'{obj.name}' uses the corrosivity {obj.corrode.corrosivity}: "
                                 f"{', '.join(args.climate_flags)} need --corrosivity climate")
        if args.save is None and not bpy.data.filepath:
            raise BatchError("the file has never been saved: give --save OUT.blend")
        preview_names = {}
        if args.preview:
            for obj in objects:
                count = len(args.current) if args.current else None
                preview_names[obj.name] = naming.resolve(args.preview, count)
    except (BatchError, ValueError) as exc:
        print(f"corrode batch: error: {exc}", file=sys.stderr)
        return 2

    for obj in objects:
        _apply_settings(obj, args)
        if args.uv_create and len(obj.data.uv_layers) == 0:
            error = _compute(obj, "uv_create")
            if error is not None:
                return _fail(obj, error)
            print(f"corrode batch: '{obj.name}': created UV map '{obj.data.uv_layers.active.name}'")
        if args.fields:
            error = _compute(obj)
            if error is not None:
                return _fail(obj, error)
            written = [n for n in obj.data.attributes.keys() if naming.is_run_output(n)]
            print(f"corrode batch: '{obj.name}': {len(written)} attributes, "
                  f"{len(obj.data.vertices)} vertices")
        if args.simulate == "atmospheric":
            _warn_missing_masks(obj, args)
        if args.simulate:
            if args.steady is not None and args.steady > len(obj.corrode.currents):
                return _fail(obj, f"--steady {args.steady}: it has {len(obj.corrode.currents)} currents",
                             status=2)
            plot = _plot_path(args, obj, len(objects))
            error = _compute(obj, "simulate", plot_path=plot)
            if error is not None:
                return _fail(obj, error)
            if args.simulate == "atmospheric":
                _print_atmospheric(obj)
            else:
                _print_seawater(obj, plot)
        if args.show_rust:
            rust.show(obj)
            print(f"corrode batch: '{obj.name}': Corrode Rust material shown")
        if args.bake:
            error = _compute(obj, "bake", **_bake_options(args))
            if error is not None:
                return _fail(obj, error)
            _print_bake(obj)
        if args.preview:
            obj.corrode.preview = preview_names[obj.name]
            preview.show(obj)
            if obj.data.attributes.get(obj.corrode.preview) is None:
                print(f"corrode batch: warning: '{obj.name}' has no attribute {obj.corrode.preview}; "
                      "compute it with --fields", file=sys.stderr)
            print(f"corrode batch: '{obj.name}': preview shows {obj.corrode.preview} "
                  f"[{obj.corrode.preview_min:g}, {obj.corrode.preview_max:g}]")

    if args.save:
        path = os.path.abspath(bpy.path.abspath(args.save))
        bpy.ops.wm.save_as_mainfile(filepath=path, check_existing=False)
    else:
        path = bpy.data.filepath
        bpy.ops.wm.save_mainfile()
    print(f"corrode batch: saved {path}")
    return 0


def _is_corrode_package(name):
    parts = name.split(".")
    return name == "corrode" or (len(parts) == 3 and parts[0] == "bl_ext" and parts[2] == "corrode")


def find_package():
    """The enabled Corrode package module ('corrode' or 'bl_ext.<repo>.corrode'), or None.

    Looks in sys.modules first (enabled with --addons or in the preferences), then asks
    addon_utils to enable an installed one. A package in this file's folder is preferred.
    """
    import importlib

    here = os.path.dirname(os.path.realpath(__file__))
    found = [m for n, m in list(sys.modules.items()) if m is not None and _is_corrode_package(n)]
    if not found:
        import addon_utils

        for mod in addon_utils.modules():
            if _is_corrode_package(mod.__name__):
                addon_utils.enable(mod.__name__, default_set=False)
                if mod.__name__ in sys.modules:
                    found.append(importlib.import_module(mod.__name__))
    found = [m for m in found if getattr(m, "__file__", None)]
    found.sort(key=lambda m: os.path.dirname(os.path.realpath(m.__file__)) != here)
    return found[0] if found else None


def _run_as_script():
    import importlib

    package = find_package()
    if package is None:
        print("corrode batch: error: the Corrode add-on is not installed or enabled "
              "(blender ... --addons corrode, or bl_ext.user_default.corrode on 4.2+)", file=sys.stderr)
        sys.exit(2)
    batch = importlib.import_module(package.__name__ + ".batch")
    sys.stdout.flush()
    code = batch.main(script_arguments())
    sys.stdout.flush()
    sys.stderr.flush()
    sys.exit(code)


if __name__ == "__main__":
    _run_as_script()
