"""simulate_atmospheric: the atmospheric model of Mérillou et al. (seed 001), end to end.

A corrosivity law says how much steel the air removes in a number of years (sect. 2.3); starting
points come from painted scratches and grease, galvanic contact and differential aeration
(sect. 3.1); a random walk over the object's UV texels spreads and deepens the corrosion until
exactly that mass is gone (sect. 3.2, docs ATMOSPHERIC-WALK.md). Results come back per texel
(maps) and per vertex.

Call path: corrode.sim.simulate_atmospheric -> corrode._native.simulate_atmospheric
(native/python/bind_atmospheric.cpp) -> corrode::simulate_atmospheric
(native/core/atmospheric/simulation/atmospheric_simulation.h).
"""

import numbers

import numpy as np

from .. import _native
from . import validation as check

IRON_DENSITY = 7.87e6  # g/m^3: mass per area (g/m^2) / IRON_DENSITY = thickness (m)
ISO9224_STEEL_EXPONENT = 0.523  # ISO 9224 b of carbon steel

TABLE3_CLASSES = ("very low", "low", "medium", "high", "very high")  # seed 001 Table 3
ISO9223_CLASSES = ("C1", "C2", "C3", "C4", "C5", "CX")
VERTEX_LAYERS = ("loss", "hole", "magnetite", "hematite", "goethite", "lepidocrocite", "maghemite", "age",
                 "color", "thickness", "front")
MODES = ("uniform", "pitting")


def galvanic_series():
    """Metal names, least noble first: a metal's nobility is its index (seed 001 sect. 3.1)."""
    return list(_native.galvanic_series())


def corrosion_law(corrosivity):
    """The law w(t) a corrosivity stands for, as the tuple the native core takes.

    corrosivity: a class name ("C1" ... "C5", "CX" of ISO 9223 under the ISO 9224 model, or
    "very low", "low", "medium", "high", "very high" of seed 001 Table 3; case-insensitive), a
    (k, n) pair (w = k t^n g/m^2), or a climate dict {"temperature": deg C, "humidity": %,
    "so2": mg/(m^2 d), "chloride": mg/(m^2 d)} whose ISO 9223 dose-response first-year rate
    drives ISO 9224 with b = 0.523. Returns ("named", name), ("power", k, n) or
    ("iso9224", first_year_um, b).
    """
    if isinstance(corrosivity, str):
        wanted = " ".join(corrosivity.replace("_", " ").replace("-", " ").lower().split())
        if wanted in TABLE3_CLASSES:
            return ("named", wanted)
        if wanted.upper() in ISO9223_CLASSES:
            return ("named", wanted.upper())
        raise ValueError(f"corrosivity: unknown class {corrosivity!r}; choose one of "
                         f"{', '.join(ISO9223_CLASSES)} (ISO 9223) or {', '.join(TABLE3_CLASSES)} "
                         "(seed 001 Table 3), a (k, n) pair or a climate dict")
    if isinstance(corrosivity, dict):
        rate = _native.dose_response_um_per_year(*check.climate(corrosivity))
        return ("iso9224", float(rate), ISO9224_STEEL_EXPONENT)
    if isinstance(corrosivity, (tuple, list)) and len(corrosivity) == 2 and all(
            isinstance(c, numbers.Real) for c in corrosivity):
        k = check.number(corrosivity[0], "corrosivity k (g/m^2 after one year)", low=0, low_open=True)
        n = check.number(corrosivity[1], "corrosivity n (exponent)", low=0, low_open=True, high=10)
        return ("power", k, n)
    raise ValueError(f"corrosivity must be a class name, a (k, n) pair or a climate dict, got {corrosivity!r}")


def expected_loss(corrosivity, years):
    """What the law alone predicts for a uniformly corroded steel surface after `years`.

    Returns {"mass_g_per_m2": w(years), "thickness_m": w / rho_iron, "law": the law in words}.
    The simulation removes exactly w(years) x area (x the galvanic factor) in total, though not
    evenly: starting points and pits make the local loss vary around this mean.
    """
    law = corrosion_law(corrosivity)
    years = check.number(years, "years", low=0, high=1000)
    mass = float(_native.corrosion_law_mass(law, years))
    return {"mass_g_per_m2": mass, "thickness_m": mass / IRON_DENSITY,
            "law": _native.corrosion_law_describe(law)}


def simulate_atmospheric(vertices, triangles, uvs, *, years, corrosivity="C3", thickness=1.2e-3,
                         start_points=5, mode="uniform", pitting_factor=10, pit_share=0.05,
                         resolution=1024, scratch=None, grease=None, wetness=None, nobility="carbon steel",
                         partners=(), occluders=(), k_ext=50, contact_tolerance=None,
                         max_galvanic_factor=20, aeration=True, aeration_distance=None,
                         aeration_jump=0.25, aeration_rays=32, add_start_points=True, time_step=1.0, seed=0,
                         threads=None, progress=None):
    """Corrode a steel object in air for `years` (seed 001 sect. 2.3 and 3).

    Geometry in world space, metres: vertices float32/float64 (N, 3), triangles int32/int64
    (M, 3), uvs float32/float64 (M, 3, 2), one (u, v) per triangle corner (Blender's loop
    triangles). The walk runs on the texels of the UV layout in [0, 1]^2, so the mesh must be
    unwrapped (uvs None is a ValueError); each texel counts with the true 3D area it covers, and
    corrosion crosses UV seams along the mesh edges.

    years: T, exposure time in years (> 0, at most 1000).
    corrosivity: how aggressive the air is (see corrosion_law): "C1" ... "CX" (ISO 9223 classes
        under ISO 9224; default "C3", urban or mild coastal), "very low" ... "very high" (seed 001
        Table 3), a (k, n) pair for w = k t^n g/m^2, or a climate dict for the ISO 9223
        dose-response. The run removes w(T) x area x galvanic factor grams of iron in total.
    thickness: sheet thickness in metres (default 1.2 mm); a texel whose loss reaches it becomes
        a hole.
    start_points: n0, corrosion starting points drawn at the start (sect. 3.1); with
        add_start_points, each time step adds a random number of new ones in [0, n0] (the
        surface state varies with time).
    mode: "uniform" (corrosion spreads, then deepens) or "pitting" (a share `pit_share` of the
        newly corroded texels become pits that deepen `pitting_factor` times faster; seed 001
        uses 10).
    resolution: texels per side of the UV square, 8 to 16384 (resolution^2 texels; the maps take
        11 x 4 bytes per texel; a run too large for the machine's memory is refused before it
        starts).
    scratch: per-vertex k_str >= 1, painted scratches that attract starting points; grease:
        per-vertex k_gr in (0, 1], greasy films that repel them (sect. 3.1). None: 1 everywhere.
        A face takes the mean of its corners.
    wetness: per-vertex k_wet in [1, 16], how much longer the steel stays wet there (a lower
        edge, a ledge that holds water; ISO 9223's time of wetness): the local corrosion rate's
        factor, so the law's mass goes there first. None: 1 everywhere.
    nobility: this object's metal, a name of galvanic_series() (case-insensitive; also "steel",
        "iron", "mild steel", "aluminum", "stainless") or a number (its position in the series).
    partners: other metal objects that may touch this one, dicts {"vertices", "triangles",
        "nobility"} or (vertices, triangles, nobility) tuples. Touching a nobler partner makes
        this object corrode faster by the partner/own exposed area ratio, clamped to
        max_galvanic_factor, starting preferentially on its contact faces (p_i x k_ext);
        touching only less noble partners protects it (report "is_protected", nothing is lost).
    occluders: non-metal objects ((vertices, triangles) pairs), e.g. a wall a pipe comes out of;
        they count for differential aeration only.
    k_ext: factor on the starting-point probability of contact faces and unevenly aerated faces.
    contact_tolerance: surface distance in metres that counts as contact (None: 1e-3 x the
        object's bounding diagonal).
    aeration: find differential aeration (faces whose share of near-closed hemisphere within
        aeration_distance metres, None: 2e-3 x the bounding diagonal, differs from a neighbour's
        by more than aeration_jump, in (0, 1]), from aeration_rays hemisphere rays per face (1 to
        1024).
    time_step: years per walk step (the paper's 1). seed: same seed, same result, on any thread
        count. threads: None = all cores. progress: callable(fraction, stage) -> bool|None;
        False cancels (raises corrode.sim.Cancelled, nothing is returned).

    Returns a dict:
        per vertex, float32 (N,), the mean over the texels of the vertex's triangles:
        "loss" (m), "hole" (hole share, 0..1), "magnetite", "hematite", "goethite",
        "lepidocrocite", "maghemite" (oxide shares of seed 001 Table 1, summing to 1 where
        corroded), "age" (years since it corroded, -1 where clean); the look's state
        (docs/look.md): "color" ((N, 3) linear, the rust's own colour), "thickness" (m of rust
        layer), "front" (m along the surface to the rust's front, > 0 on rust);
        "maps": per texel, float32 (resolution, resolution) arrays, row 0 at v = 0 (Blender's
            pixel order): "loss", "hole", the oxides, "age", "front" (m, along the texels),
            "through" (loss / thickness) and "coverage" (1 on the surface);
        "report": target_mass_g, lost_mass_g, area_m2, corroded_area_m2, hole_area_m2,
            galvanic_factor, is_protected, start_points, initial_start_points, holes, steps,
            texels, seam_links, overlapping_texels (UV overlaps, a warning), contact_faces,
            aeration_faces, max_loss_m, mean_loss_m (over corroded texels), exhausted (the
            object was eaten entirely before the target mass), law (in words).
    """
    v, t = check.mesh(vertices, triangles)
    uv = check.uvs(uvs, t.shape[0])
    law = corrosion_law(corrosivity)
    if mode not in MODES:
        raise ValueError(f"mode must be one of {', '.join(MODES)}, got {mode!r}")
    options = {
        "years": check.number(years, "years", low=0, low_open=True, high=1000),
        "thickness": check.number(thickness, "thickness", low=0, low_open=True, high=1),
        "start_points": check.integer(start_points, "start_points", low=1, high=1000000),
        "add_start_points": bool(add_start_points),
        "pitting": mode == "pitting",
        "pitting_factor": check.number(pitting_factor, "pitting_factor", low=1, high=1000),
        "pit_share": check.number(pit_share, "pit_share", low=0, high=1),
        "resolution": check.integer(resolution, "resolution", low=8, high=16384),
        "time_step": check.number(time_step, "time_step", low=0, low_open=True, high=100),
        "k_ext": check.number(k_ext, "k_ext", low=1, high=1e6),
        "nobility": check.metal(nobility, _native.metal_nobility),
        "contact_tolerance": check.number(contact_tolerance, "contact_tolerance", low=0, low_open=True,
                                          allow_none=True) or 0.0,
        "max_galvanic_factor": check.number(max_galvanic_factor, "max_galvanic_factor", low=1, high=1e4),
        "aeration": bool(aeration),
        "aeration_distance": check.number(aeration_distance, "aeration_distance", low=0, low_open=True,
                                          allow_none=True) or 0.0,
        "aeration_jump": check.number(aeration_jump, "aeration_jump", low=0, low_open=True, high=1),
        "aeration_rays": check.integer(aeration_rays, "aeration_rays", low=1, high=1024),
        "seed": check.integer(seed, "seed", low=0, high=2**64 - 1),
    }
    scratch = check.vertex_factor(scratch, v.shape[0], "scratch", low=1)
    grease = check.vertex_factor(grease, v.shape[0], "grease", low=0, low_open=True, high=1)
    wetness = check.vertex_factor(wetness, v.shape[0], "wetness", low=1, high=16)
    partner_list = check.partners(partners, _native.metal_nobility)
    occluder_list = check.occluders(occluders)
    threads = 0 if threads is None else check.integer(threads, "threads", low=1, high=1024)
    check.callback(progress)
    result = _native.simulate_atmospheric(v, t, uv, options, law, scratch, grease, partner_list,
                                          occluder_list, threads, progress, wetness=wetness)
    out = dict(result["vertex"])
    out["color"] = np.stack([out.pop(f"color_{c}") for c in "rgb"], axis=1)
    out["maps"] = result["maps"]
    out["report"] = result["report"]
    return out


__all__ = ["simulate_atmospheric", "expected_loss", "corrosion_law", "galvanic_series", "IRON_DENSITY",
           "VERTEX_LAYERS"]
