"""preview_settings: the settings of a quick first look at a run, from its full settings.

A preview trades detail for time so a 100k-triangle mesh answers in about a second
(docs/preview.md): fewer accessibility rays and current samples for the fields, a coarser
surface graph for the seawater L-system, a coarser texel map and fewer differential-aeration
rays for the atmospheric walk. Every other setting (currents, weights, years, corrosivity,
seed, ...) is kept, so the preview shows the rust in the same places, less finely; the seawater
rust covers a different share of the surface than the full run's (the same iterations on a
coarser graph). The Blender add-on's Live Preview runs these settings first and the full ones
once the artist stops changing settings; batch and API users call it themselves:

    >>> from corrode import sim
    >>> quick = sim.preview_settings("seawater", kwargs, vertices=vertices)
    >>> rust = sim.simulate_seawater(vertices, triangles, **quick)

No setting is ever raised: a run already cheaper than the preview keeps its own value.
"""

import numpy as np

# Rays per vertex for accessibility and samples per vertex and current in a preview (the
# defaults of compute_fields are 32 and 16).
PREVIEW_ACCESSIBILITY_RAYS = 8
PREVIEW_CURRENT_SAMPLES = 4
# The seawater surface graph's spacing in a preview, as a multiple of the run's spacing: twice
# the spacing, a quarter of the graph nodes.
PREVIEW_SPACING_FACTOR = 2.0
# Texels along each side of the atmospheric walk's UV map in a preview, and hemisphere rays per
# face for its differential aeration (simulate_atmospheric's defaults: 1024 and 32).
PREVIEW_RESOLUTION = 256
PREVIEW_AERATION_RAYS = 8
# simulate_seawater's spacing when none is given: the bounding-box diagonal / this.
DEFAULT_SPACING_DIVISOR = 200.0

MODELS = ("fields", "seawater", "atmospheric")


def preview_settings(model, settings, *, vertices=None):
    """Keyword arguments for a preview-quality run of `model`, from the full run's `settings`.

    model: "fields" (compute_fields), "seawater" (simulate_seawater) or "atmospheric"
        (simulate_atmospheric).
    settings: the keyword arguments of that function for the full-quality run (a mapping; it is
        not changed). Missing entries count as the function's defaults.
    vertices: (N, 3) world-space positions of the mesh; needed only for "seawater" when
        settings has no spacing (None), to double simulate_seawater's automatic spacing of
        bounding-box diagonal / 200.

    Returns a new dict:
      - fields and seawater: accessibility_rays at most 8 and current_samples at most 4;
      - seawater: spacing twice the full run's (its graph has about a quarter of the nodes),
        with blister_scale, when automatic, set to the full run's (spacing / 200) so blisters
        keep their height;
      - atmospheric: resolution at most 256 (texels per side) and aeration_rays at most 8.
    Raises ValueError for an unknown model, or for "seawater" without spacing or vertices.
    """
    if model not in MODELS:
        raise ValueError(f"model must be one of {', '.join(MODELS)}, got {model!r}")
    out = dict(settings)
    if model in ("fields", "seawater"):
        out["accessibility_rays"] = min(int(out.get("accessibility_rays", 32)), PREVIEW_ACCESSIBILITY_RAYS)
        out["current_samples"] = min(int(out.get("current_samples", 16)), PREVIEW_CURRENT_SAMPLES)
    if model == "seawater":
        spacing = out.get("spacing")
        if spacing is None:
            if vertices is None:
                raise ValueError("a seawater preview without spacing needs the vertices, to double "
                                 "the automatic spacing")
            v = np.asarray(vertices, dtype=np.float64).reshape(-1, 3)
            if len(v) == 0:
                raise ValueError("vertices is empty")
            diagonal = float(np.linalg.norm(v.max(axis=0) - v.min(axis=0)))
            if not diagonal > 0.0:
                raise ValueError("the mesh has no extent: its bounding box is a point")
            spacing = diagonal / DEFAULT_SPACING_DIVISOR
        spacing = float(spacing)
        # Blisters keep the full run's height in metres (automatic: spacing / 200). The feedback
        # radius stays automatic (3 spacings of the coarser graph): kept at the full run's metres
        # it covers too few coarse nodes and the rust barely grows (a 100k-triangle torus with
        # the default settings: 17 % of the vertices rusted against 66 % at full quality; left
        # automatic, 37 %; docs/preview.md).
        if out.get("blister_scale") is None:
            out["blister_scale"] = spacing / 200.0
        out["spacing"] = spacing * PREVIEW_SPACING_FACTOR
        if "map_resolution" in out:  # a preview's maps as coarse as an atmospheric preview's
            out["map_resolution"] = min(int(out["map_resolution"]), PREVIEW_RESOLUTION)
    if model == "atmospheric":
        out["resolution"] = min(int(out.get("resolution", 1024)), PREVIEW_RESOLUTION)
        out["aeration_rays"] = min(int(out.get("aeration_rays", 32)), PREVIEW_AERATION_RAYS)
    return out
