"""compute_fields: the environment fields of seed 000 sect. 4.1, per vertex."""

from .. import _native
from . import validation as check

# Keys of the dict compute_fields returns (ARCHITECTURE.md, "Fields").
FIELD_NAMES = (
    "curvature_max",       # max principal curvature, 1/m, convex > 0
    "curvature_gaussian",  # 1/m^2
    "curvature_mean",      # 1/m, convex > 0
    "accessibility",       # tangent-sphere radius, m, capped at max_accessibility
    "orientation",         # normal . up
    "current",             # (k, N): F per current, < 0 in still water
    "salt",                # solid noise, 0..1
)


def compute_fields(vertices, triangles, *, up=(0.0, 0.0, 1.0), currents=(), salt_scale=None, seed=0,
                   occluders=(), curvature_radius=None, max_accessibility=None, accessibility_rays=32,
                   current_samples=16, share_rays=True, threads=None, progress=None):
    """Environment fields of a mesh, as a dict of float32 arrays keyed by FIELD_NAMES.

    vertices: (N, 3) float32/float64 world-space positions in metres.
    triangles: (M, 3) int32/int64 vertex indices.
    up: world up; orientation is normal . up, gravity is -up.
    currents: sequence of {"direction": (x, y, z), "intensity": 1.0, "spread": 15.0}; direction
        is where the water flows to, spread the half-angle in degrees of the disk it comes from.
    salt_scale: feature size of the salt noise in metres (None: a quarter of the bounding box
        diagonal). seed: salt noise and sample jitter.
    occluders: sequence of (vertices, triangles) of other meshes that shadow currents and bound
        accessibility.
    curvature_radius: metres over which curvature is measured (None: per vertex, one ring).
        Set it to read curvature at a physical scale whatever the tessellation.
    max_accessibility: cap of the tangent-sphere radius in metres (None: 5% of the diagonal).
    accessibility_rays, current_samples: rays per vertex (and per current).
    share_rays: where the mesh is dense against max_accessibility, neighbouring vertices share
        their rays (half or a quarter of them, the same fields to within their seed noise);
        False traces every sample at every vertex, slower on dense meshes.
    threads: worker threads (None: all cores); results do not depend on it.
    progress: callable(fraction, stage) -> bool|None, called on this thread; False cancels
        (raises Cancelled).
    """
    v, t = check.mesh(vertices, triangles)
    up = check.vector3(up, "up")
    current_list = [check.current(c, i) for i, c in enumerate(check.sequence(currents, "currents"))]
    occluder_list = check.occluders(occluders)
    salt_scale = check.number(salt_scale, "salt_scale", low=0, low_open=True, allow_none=True)
    seed = check.integer(seed, "seed", low=0, high=2**64 - 1)
    curvature_radius = check.number(curvature_radius, "curvature_radius", low=0, allow_none=True)
    max_accessibility = check.number(max_accessibility, "max_accessibility", low=0, low_open=True,
                                     allow_none=True)
    accessibility_rays = check.integer(accessibility_rays, "accessibility_rays", low=1, high=4096)
    current_samples = check.integer(current_samples, "current_samples", low=1, high=4096)
    share_rays = check.flag(share_rays, "share_rays")
    threads = 0 if threads is None else check.integer(threads, "threads", low=1, high=1024)
    check.callback(progress)

    result = _native.compute_fields(
        v, t, up, current_list, salt_scale or 0.0, seed, occluder_list, curvature_radius or 0.0,
        max_accessibility or 0.0, accessibility_rays, current_samples, threads, progress, share_rays)
    return {name: result[name] for name in FIELD_NAMES}
