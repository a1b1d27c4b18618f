"""simulate_seawater: the seawater model of Chang & Shih (seed 000), end to end.

Fields and tendencies (sect. 4.1) are computed once per current; the L-system (sect. 5) runs on
an even graph of the surface at a physical spacing, so one asset rusts alike at any
tessellation; the results come back per vertex.
"""

from .. import _native
from . import validation as check
from .tendencies import RUST_TYPES, weight_table


def simulate_seawater(vertices, triangles, *, iterations=69, years=5.0, uvs=None, map_resolution=1024, seed=0, currents=(), frequency=1.0,
                      steady=None, weights=None, seeds=24, seed_quantile=0.5, lifespan=80,
                      spacing=None, feedback=0.003, feedback_radius=None, blister_scale=None,
                      torpid_steps=None, bud_steps=5, blister_lifespan=9, torpid_episodes=2, crack_lifespan=0,
                      trigger_deviations=1.5, pit_trigger_deviations=2.5, crack_trigger_deviations=2.0,
                      seeds_by_position=True,
                      occluders=(), up=(0.0, 0.0, 1.0), max_accessibility=None, salt_scale=None,
                      curvature_radius=None, accessibility_rays=32, current_samples=16, share_rays=True,
                      threads=None, progress=None):
    """Rust layers per vertex after `iterations` derivation steps.

    Returns a dict: "magnetite", "hematite", "blister", "deposit", "pit", "crack" (float32 (N,)
    densities in [0, 1], 0 where clean), "blister_height" (metres along the normal), "age"
    (iteration at which the vertex first rusted, -1 where clean), the look's state
    (docs/look.md): "color" ((N, 3) linear, the rust's own colour), "thickness" (m of rust
    layer), "front" (m along the surface to the rust's front, > 0 on rust), "loss" (m of steel
    lost); "history" (per iteration:
    living_apices, torpid_apices, buds, rusted_nodes (iterations, 6), current), "graph_nodes",
    "spacing".

    currents: as for compute_fields; they swing f1 f2 ... fk ... f2 f1 (Table 1), each held
        1/frequency steps (frequency 1, 1/2, 1/3, ...), or `steady` = index of one current.
    weights: Table 2 by default (see tendencies). seeds: k seed vertices of the axiom, drawn
        by position (so two tessellations of one shape start from the same places) among the
        nodes whose oxide tendency is above the `seed_quantile` quantile.
    lifespan: L1. spacing: graph spacing in metres (None: bounding diagonal / 200).
    feedback: tendency drop at a new rusty node (seed 000 Fig. 14), over `feedback_radius`
        metres (None: 3 spacings). blister_scale: metres of height per unit of blister life
        (None: spacing / 200). torpid_steps: |T1| (None: steps per current x (k - 1));
        bud_steps: T2; blister_lifespan: T3; torpid_episodes: m. crack_lifespan: the most
        nodes a crack claims after it germinates (p20 gives it its bud's l - 1, up to L1 - 1; 0
        keeps that): a cap keeps cracks short lines even where every neighbour qualifies.
    trigger_deviations, pit_trigger_deviations, crack_trigger_deviations: how many standard
        deviations above its mean an upper type's tendency must stand at a node to be triggered
        there (blister and deposit / pit / crack); the paper's rule is 1 for all three, which makes
        pits and cracks far from sparse (docs/seawater.md). seeds_by_position: draw the seeds by
        place in space rather than by node index, so two tessellations start alike.
    years: how many years of immersion the run stands for (seed 000 counts iterations): the
        look's ages, and the steel lost at 0.06 mm a year from when a vertex rusted.
    uvs: (M, 3, 2) float, one (u, v) per triangle corner, or None. Given, the result also has
        "maps": the layers and the look's state per texel of that layout at map_resolution
        texels a side (8..16384), read from the graph's own nodes so a pit node is a pit at its
        full density ("magnetite", "hematite", "blister", "deposit", "pit", "crack", "age",
        "loss", "thickness", "color_r", "color_g", "color_b", "front", "coverage"; (H, W)
        float32, row 0 at v = 0); corrode.sim.bake_maps takes them as per-texel layers.
    Other arguments as for compute_fields. Same seed, same result, on any thread count.

    An upper layer is bred at an oxide node when its tendency there stands out by more than 1.5
    standard deviations (blister, deposit), 2.5 (pit) or 2 (crack), so pits and cracks stay
    sparse; upper layers spread only over oxide (docs/seawater.md).
    """
    v, t = check.mesh(vertices, triangles)
    current_list = [check.current(c, i) for i, c in enumerate(check.sequence(currents, "currents"))]
    frequency = check.number(frequency, "frequency", low=0, low_open=True, high=1)
    steps = round(1.0 / frequency)
    if abs(steps * frequency - 1.0) > 1e-9:
        raise ValueError(f"frequency must be 1/q for an integer q (1, 1/2, 1/3, ...), got {frequency!r}")
    if steady is not None:
        steady = check.integer(steady, "steady", low=0, high=max(0, len(current_list) - 1))
        if not current_list:
            raise ValueError("steady needs at least one current")
    options = {
        "iterations": check.integer(iterations, "iterations", low=0, high=100000),
        "years": check.number(years, "years", low=0, low_open=True, high=1000),
        "map_resolution": check.integer(map_resolution, "map_resolution", low=8, high=16384),
        "seed": check.integer(seed, "seed", low=0, high=2**64 - 1),
        "steps_per_current": steps,
        "steady_current": -1 if steady is None else steady,
        "seed_count": check.integer(seeds, "seeds", low=1, high=1000000),
        "seed_quantile": check.number(seed_quantile, "seed_quantile", low=0, high=1),
        "L1": check.integer(lifespan, "lifespan", low=1, high=100000),
        "spacing": check.number(spacing, "spacing", low=0, low_open=True, allow_none=True) or 0.0,
        "feedback_strength": check.number(feedback, "feedback", low=0),
        "feedback_radius": check.number(feedback_radius, "feedback_radius", low=0, low_open=True,
                                        allow_none=True) or 0.0,
        "blister_scale": check.number(blister_scale, "blister_scale", low=0, low_open=True,
                                      allow_none=True) or 0.0,
        "T1": 0 if torpid_steps is None else -check.integer(torpid_steps, "torpid_steps", low=1, high=100000),
        "T2": check.integer(bud_steps, "bud_steps", low=1, high=100000),
        "T3": check.integer(blister_lifespan, "blister_lifespan", low=1, high=100000),
        "crack_lifespan": check.integer(crack_lifespan, "crack_lifespan", low=0, high=100000),
        "m": check.integer(torpid_episodes, "torpid_episodes", low=0, high=100000),
        "trigger_deviations": check.number(trigger_deviations, "trigger_deviations", low=0, high=100),
        "pit_trigger_deviations": check.number(pit_trigger_deviations, "pit_trigger_deviations", low=0, high=100),
        "crack_trigger_deviations": check.number(crack_trigger_deviations, "crack_trigger_deviations", low=0,
                                                 high=100),
        "seeds_by_position": bool(seeds_by_position),
        "up": check.vector3(up, "up"),
        "max_accessibility": check.number(max_accessibility, "max_accessibility", low=0, low_open=True,
                                          allow_none=True) or 0.0,
        "salt_scale": check.number(salt_scale, "salt_scale", low=0, low_open=True, allow_none=True) or 0.0,
        "curvature_radius": check.number(curvature_radius, "curvature_radius", low=0, allow_none=True) or 0.0,
        "accessibility_rays": check.integer(accessibility_rays, "accessibility_rays", low=1, high=4096),
        "current_samples": check.integer(current_samples, "current_samples", low=1, high=4096),
        "share_rays": check.flag(share_rays, "share_rays"),
    }
    occluder_list = check.occluders(occluders)
    threads = 0 if threads is None else check.integer(threads, "threads", low=1, high=1024)
    check.callback(progress)
    uv = None if uvs is None else check.uvs(uvs, t.shape[0])
    return _native.simulate_seawater(v, t, options, current_list, occluder_list, weight_table(weights),
                                     threads, progress, uvs=uv)


__all__ = ["simulate_seawater", "RUST_TYPES"]
