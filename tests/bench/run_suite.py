"""The benchmark suite of `make bench`: every stage, each in a process of its own, in one table.

    python3 tests/bench/run_suite.py --build build [--blender blender] [--sizes 10k,100k,1m,4m]
        [--json build/bench/suite.json] [--parts fields,atmospheric,bake,blender]
        [--threads-size 100k] [--no-scene] [--no-share-rays]

Runs, each (mesh, stage) as a child process whose peak resident set is read from wait4():
  - corrode_bench: mesh ingest, curvature, ray scene, accessibility, currents, salt, all fields,
    tendencies, seawater (69 iterations) on generated tori (--sizes) and a scene of five objects,
    the ray stages beside a bare Embree replay of their identical rays timed in the same process;
    the non-ray stages and all fields timed in turn in one process, for their share; the main
    stages again on 1 thread at --threads-size for the speed-up on all cores;
  - corrode_bench_atmospheric: texel surface and 10-year runs at 512^2, 1024^2, 2048^2;
  - corrode_bench_bake: the whole bake at 1024^2, 2048^2, 4096^2;
  - in Blender (bench_blender.py, bench_bake_blender.py): Blender read, fields and write-back at
    10k/100k/1m beside Cycles' AO bake of the same mesh, and the bake beside Cycles' EMIT/NORMAL
    bakes of the same channels.
Prints one table and the issue's targets as PASS/FAIL, and writes everything to --json.
Peak memory is a child's max RSS less the same binary's max RSS when it stops right after
start-up (libraries, the Embree device; the atmospheric and bake binaries have made their mesh).
For corrode_bench it is read right after the stage's first run (getrusage, as wait4 would), so
the buffers of the bare replays that follow are not counted against the stage.
Every comparison is a ratio of two timings taken in the same process, one after the other.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
TORUS_SIZES = ("10k", "100k", "1m", "4m")
BLENDER_SIZES = ("10k", "100k", "1m")
# One child each. The tendencies' child makes the fields it reads once, untimed: in the fields'
# own child they would follow the fields' repeated runs, and glibc keeps some of what those give
# back (its mmap threshold follows the largest block freed, Embree's 4 MiB), which the
# tendencies' peak would then count (docs/performance.md, 2026-12-24, later).
# "share" times the non-ray stages and the fields in turn in one child, for the non-ray target:
# a share of times from separate children moves with the host's speed between them.
FIELD_STAGES = ("ingest", "curvature", "scene", "accessibility", "currents", "salt",
                "fields", "tendencies", "seawater", "share")
SHARE_ROW = "non-ray share"
# Row names corrode_bench writes for each --stages value (what a child's rows are kept for).
ROW_OF_STAGE = {"ingest": ["mesh ingest"], "curvature": ["curvature"], "scene": ["scene build"],
                "accessibility": ["accessibility"], "currents": ["currents (3)"], "salt": ["salt"],
                "fields": ["all fields"], "tendencies": ["tendencies"],
                "seawater": ["seawater (69)", "  beyond fields"], "share": [SHARE_ROW]}
THREAD_STAGES = ("accessibility", "currents", "fields", "seawater")
RAY_STAGES = ("accessibility", "currents (3)")
NON_RAY_STAGES = ("mesh ingest", "curvature", "salt", "tendencies")
KB, MB = 1024, 1024 * 1024


def arguments():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--build", default="build")
    parser.add_argument("--blender", default="blender")
    parser.add_argument("--sizes", default=os.environ.get("BENCH_SIZES") or ",".join(TORUS_SIZES),
                        help="torus sizes among 10k,100k,1m,4m (env BENCH_SIZES)")
    parser.add_argument("--no-scene", action="store_true", help="skip the five-object scene")
    parser.add_argument("--parts", default="fields,atmospheric,bake,blender",
                        help="which of fields,atmospheric,bake,blender to run")
    parser.add_argument("--no-blender", action="store_true", help="the same as leaving blender out of --parts")
    parser.add_argument("--threads-size", default="100k", help="mesh of the 1- vs all-thread runs")
    parser.add_argument("--bake-resolution", type=int, default=4096, help="of the Cycles comparison")
    parser.add_argument("--ao-sizes", default="10k,100k",
                        help="Blender sizes with the Cycles AO bake beside the fields (1m: ~4 min more)")
    parser.add_argument("--no-share-rays", action="store_true",
                        help="every vertex traces all of its rays (FieldSettings::share_rays off)")
    parser.add_argument("--json")
    parser.add_argument("--report", help="only print the table and targets of this suite.json again")
    args = parser.parse_args()
    args.sizes = [s.strip().lower() for s in args.sizes.split(",") if s.strip()]
    unknown = [s for s in args.sizes if s not in TORUS_SIZES]
    if unknown:
        parser.error(f"unknown sizes {unknown} (use {','.join(TORUS_SIZES)})")
    args.parts = {p.strip() for p in args.parts.split(",") if p.strip()}
    if args.no_blender:
        args.parts.discard("blender")
    args.json = args.json or os.path.join(args.build, "bench", "suite.json")
    return args


def child(command, log):
    """Run `command`; returns (seconds, max RSS bytes). Its output goes to `log`; a failure stops."""
    start = time.perf_counter()
    with open(log, "a") as out:
        out.write("$ " + " ".join(command) + "\n")
        out.flush()
        process = subprocess.Popen(command, stdout=out, stderr=subprocess.STDOUT)
        _, status, usage = os.wait4(process.pid, 0)
        process.returncode = os.waitstatus_to_exitcode(status)
    if process.returncode != 0:
        sys.exit(f"run_suite: {' '.join(command)} failed ({process.returncode}); see {log}")
    return time.perf_counter() - start, usage.ru_maxrss * KB  # Linux: ru_maxrss in KiB


def load(path):
    with open(path) as f:
        return json.load(f)


def say(text):
    print(text, flush=True)


# --- native stages --------------------------------------------------------------------------

def run_fields(args, binary, work, log, rows):
    sharing = ["--no-share-rays"] if args.no_share_rays else []
    _, baseline = child([binary, "--sizes", "none", "--json", os.path.join(work, "none.json")], log)
    cases = list(args.sizes) + ([] if args.no_scene else ["scene"])
    for size in cases:
        for stage in FIELD_STAGES:
            out = os.path.join(work, f"fields_{size}_{stage.replace(',', '_')}.json")
            seconds, peak = child([binary, "--sizes", size, "--stages", stage, "--json", out] + sharing, log)
            data = load(out)
            for r in data["rows"]:
                if r["stage"] in ROW_OF_STAGE[stage]:
                    # The row's own reading, taken before the bench's replay buffers exist.
                    own = r.get("peak_rss_bytes") or peak
                    r.update(kind="fields", size=size, threads=data["threads"], child_peak_bytes=peak,
                             peak_bytes=max(0, min(own, peak) - baseline), texels=0)
                    if r["stage"] == SHARE_ROW:
                        r["peak_bytes"] = None  # a timing child: every stage's memory is its own row's
                    rows.append(r)
            say(f"  corrode_bench {size:>5} {stage:<17} {seconds:7.1f} s  peak {peak / MB:7.1f} MB")
        beyond_fields(rows, size)
    size = args.threads_size if args.threads_size in cases else cases[min(1, len(cases) - 1)]
    out = os.path.join(work, f"fields_{size}_1thread.json")
    seconds, _ = child([binary, "--sizes", size, "--stages", ",".join(THREAD_STAGES), "--threads", "1",
                        "--json", out] + sharing, log)
    say(f"  corrode_bench {size:>5} 1 thread      {seconds:7.1f} s")
    one = {r["stage"]: r for r in load(out)["rows"]}
    for r in rows:
        if r.get("kind") == "fields" and r["size"] == size and r["stage"] in one:
            r["seconds_1_thread"] = one[r["stage"]]["seconds"]
            r["speedup"] = one[r["stage"]]["seconds"] / r["seconds"]
    return baseline


def beyond_fields(rows, size):
    """The seawater run less the fields, for a corrode_bench that gave no such row itself."""
    mine = {r["stage"]: r for r in rows if r.get("kind") == "fields" and r["size"] == size}
    if "  beyond fields" in mine or not {"seawater (69)", "all fields"} <= set(mine):
        return
    sea, fields = mine["seawater (69)"], mine["all fields"]
    row = dict(sea, stage="  beyond fields", seconds=sea["seconds"] - fields["seconds"],
               cpu_seconds=sea["cpu_seconds"] - fields["cpu_seconds"])
    row.pop("peak_bytes", None)
    rows.insert(rows.index(sea) + 1, row)


def run_atmospheric(binary, work, log, rows):
    _, baseline = child([binary, "--resolutions", "none", "--json", os.path.join(work, "atm_none.json")], log)
    for resolution in (512, 1024, 2048):
        out = os.path.join(work, f"atmospheric_{resolution}.json")
        seconds, peak = child([binary, "--resolutions", str(resolution), "--json", out], log)
        data = load(out)
        for r in data["rows"]:
            rows.append({"kind": "atmospheric", "mesh": f"uv torus {resolution}^2", "stage": r["stage"],
                         "triangles": data.get("triangles", 0), "vertices": data.get("vertices", 0),
                         "seconds": r["seconds"], "cpu_seconds": r["cpu_seconds"],
                         "resolution": resolution, "texels": resolution * resolution,
                         "covered_texels": r["texels"], "corroded_texels": r["corroded_texels"],
                         "threads": data["threads"], "peak_bytes": max(0, peak - baseline)})
        say(f"  corrode_bench_atmospheric {resolution:>4}^2 {seconds:7.1f} s  peak {peak / MB:7.1f} MB")


def run_bake(binary, work, log, rows):
    _, baseline = child([binary, "--min", "999999", "--json", os.path.join(work, "bake_none.json")], log)
    for resolution in (1024, 2048, 4096):
        out = os.path.join(work, f"bake_{resolution}.json")
        seconds, peak = child([binary, "--min", str(resolution), "--max", str(resolution),
                               "--out", os.path.join(work, "maps"), "--json", out], log)
        data = load(out)
        for r in data["rows"]:
            rows.append({"kind": "bake", "mesh": f"uv plane {resolution}^2", "stage": "bake (full set)",
                         "triangles": data["triangles"], "vertices": data.get("vertices", 0),
                         "seconds": r["seconds"], "cpu_seconds": r["cpu_seconds"],
                         "resolution": resolution, "texels": resolution * resolution,
                         "covered_texels": r["covered_texels"], "bake_stages": r["stages"],
                         "threads": data["threads"], "peak_bytes": max(0, peak - baseline)})
        say(f"  corrode_bench_bake {resolution:>4}^2 {seconds:7.1f} s  peak {peak / MB:7.1f} MB")


# --- Blender ----------------------------------------------------------------------------------

def blender_command(args, script, *extra):
    return [args.blender, "-b", "--factory-startup", "--python-exit-code", "1", "-P",
            os.path.join(HERE, script), "--", "--addon", os.path.join(args.build, "addon"), *extra]


def run_blender(args, work, log, rows, comparisons):
    for size in [s for s in args.sizes if s in BLENDER_SIZES]:
        out = os.path.join(work, f"blender_{size}.json")
        ao = [] if size in args.ao_sizes.split(",") else ["--no-ao"]
        seconds, _ = child(blender_command(args, "bench_blender.py", "--size", size, "--json", out, *ao), log)
        data = load(out)
        stages = data["stages"]
        for name, s in stages.items():
            row = {"kind": "blender", "mesh": f"blender torus {size}", "stage": name, "size": size,
                   "triangles": data["triangles"], "vertices": data["vertices"],
                   "seconds": s["seconds"], "peak_bytes": s["peak_bytes"], "texels": 0}
            if name == "fields (no currents)" and "cycles AO bake" in stages:
                row["cycles_seconds"] = stages["cycles AO bake"]["seconds"]
                row["cycles_ratio"] = row["cycles_seconds"] / s["seconds"]
            rows.append(row)
        if "cycles AO bake" in stages:
            comparisons.append({"what": f"fields vs Cycles AO, {size}", "corrode_seconds":
                                stages["fields (no currents)"]["seconds"],
                                "cycles_seconds": stages["cycles AO bake"]["seconds"],
                                "rays_per_vertex": data["rays"]})
        say(f"  bench_blender {size:>5}  {seconds:7.1f} s")
    r = args.bake_resolution
    out = os.path.join(work, f"bake_blender_{r}.json")
    seconds, _ = child(blender_command(args, "bench_bake_blender.py", "--resolution", str(r),
                                       "--json", out), log)
    data = load(out)
    rows.append({"kind": "blender", "mesh": f"blender torus {r}^2", "stage": "bake (full set)",
                 "triangles": data["triangles"], "vertices": 0, "seconds": data["corrode_seconds"],
                 "cycles_seconds": data["cycles_total_seconds"], "cycles_ratio": data["speedup"],
                 "texels": r * r, "resolution": r})
    comparisons.append({"what": f"bake vs Cycles EMIT+NORMAL, {r}^2", "corrode_seconds":
                        data["corrode_seconds"], "cycles_seconds": data["cycles_total_seconds"],
                        "cycles_channels": data["cycles_seconds"]})
    say(f"  bench_bake_blender {r}^2 {seconds:7.1f} s")


# --- the table and the targets ------------------------------------------------------------------

def budget(row):
    # 1 KB for every vertex the process was handed: on the scene, the occluders' too.
    return KB * row.get("all_vertices", row.get("vertices", 0)) + 64 * row.get("texels", 0)


def fmt(x, spec):
    return "" if x is None else format(x, spec)


def table(rows):
    fields_time = {r["mesh"]: r["seconds"] for r in rows if r["stage"] == "all fields"}
    header = (f"{'mesh':<20} {'tris':>8} {'verts':>8} {'stage':<22} {'wall s':>8} {'Mvert/s':>8} "
              f"{'Mrays/s':>8} {'embree':>8} {'ratio':>6} {'cycles s':>8} {'x':>6} {'fields%':>7} "
              f"{'peak MB':>8} {'B/vert':>7} {'B/texel':>7} {'budget':>6} {'2t/1t':>5}")
    lines = [header, "-" * len(header)]
    last = None
    for r in rows:
        if last is not None and r["mesh"] != last:
            lines.append("")
        last = r["mesh"]
        verts, texels, peak = r.get("vertices", 0), r.get("texels", 0), r.get("peak_bytes")
        share = None
        if r["stage"] == SHARE_ROW:
            share = 100 * r["seconds"] / r["fields_seconds"]
        elif r["kind"] == "fields" and r["stage"] not in ("all fields", "seawater (69)", "  beyond fields"):
            share = 100 * r["seconds"] / fields_time[r["mesh"]] if r["mesh"] in fields_time else None
        per_vertex = per_texel = None
        if peak is not None:
            if texels:
                per_texel = (peak - KB * verts) / texels  # after the 1 KB per vertex of the budget
            elif verts:
                per_vertex = peak / r.get("all_vertices", verts)
        within = None if peak is None else ("ok" if peak <= budget(r) else "OVER")
        lines.append(
            f"{r['mesh']:<20} {r.get('triangles', 0):>8} {verts:>8} {r['stage']:<22} {r['seconds']:>8.3f} "
            f"{fmt(verts / r['seconds'] / 1e6 if verts and r['seconds'] > 0 else None, '8.3f'):>8} "
            f"{fmt(r.get('mrays_per_s'), '8.2f'):>8} {fmt(r.get('raw_mrays_per_s'), '8.2f'):>8} "
            f"{fmt(100 * r['ratio'] if 'ratio' in r else None, '5.0f'):>5}{'%' if 'ratio' in r else ' '} "
            f"{fmt(r.get('cycles_seconds'), '8.2f'):>8} {fmt(r.get('cycles_ratio'), '5.1f'):>5}{'x' if 'cycles_ratio' in r else ' '} "
            f"{fmt(share, '6.1f'):>6}{'%' if share is not None else ' '} "
            f"{fmt(peak / MB if peak is not None else None, '8.1f'):>8} {fmt(per_vertex, '7.0f'):>7} "
            f"{fmt(per_texel, '7.1f'):>7} {within or '':>6} {fmt(r.get('speedup'), '5.2f'):>5}")
    return "\n".join(lines)


def scaling(rows, sizes):
    """Per field stage: microseconds per vertex at each torus size, the max/min ratio, and the
    growth: the largest ratio of a larger torus's time per vertex to a smaller one's. The target
    is on the growth, because a stage whose cost per vertex falls on dense meshes (the ray stages
    share rays there, core/fields/ray_sharing.h) scales better than linearly, not worse."""
    tori = [s for s in TORUS_SIZES if s in sizes]
    out = {}
    for stage in [n for key in FIELD_STAGES for n in ROW_OF_STAGE[key] if n != SHARE_ROW]:
        per = {}
        for r in rows:
            if r["kind"] == "fields" and r["stage"] == stage and r["size"] in tori:
                per[r["size"]] = 1e6 * r["seconds"] / r["vertices"]
        if len(per) >= 2:
            ordered = [per[t] for t in tori if t in per]
            growth = max(ordered[j] / ordered[i] for i in range(len(ordered)) for j in range(i + 1, len(ordered)))
            out[stage.strip()] = {"us_per_vertex": per, "ratio": max(per.values()) / min(per.values()),
                                  "growth": growth}
    return out


def targets(rows, scale, sizes):
    results = []

    def check(name, ok, value):
        results.append({"target": name, "pass": bool(ok), "value": value})

    for r in rows:
        if r["kind"] == "fields" and r["stage"] in RAY_STAGES and "ratio" in r:
            check(f"{r['stage']} on {r['mesh']}: >= 80% of raw Embree ({r['raw_query']})",
                  r["ratio"] >= 0.8, f"{100 * r['ratio']:.0f}% wall, {100 * r['ratio_cpu']:.0f}% cpu")
    by_mesh, side_by_side = {}, {}
    for r in rows:
        if r["kind"] == "fields":
            by_mesh.setdefault(r["mesh"], {})[r["stage"]] = r["seconds"]
            if r["stage"] == SHARE_ROW:
                side_by_side[r["mesh"]] = r
    for mesh, stages in by_mesh.items():
        if mesh in side_by_side:
            # Every part and the fields timed in turn in one process.
            r = side_by_side[mesh]
            share = r["seconds"] / r["fields_seconds"]
            parts = ", ".join(f"{name} {1e3 * t:.1f}" for name, t in r["parts"].items())
            check(f"non-ray stages ({', '.join(r['parts'])}) on {mesh}: <= 10% of the fields' time",
                  share <= 0.10, f"{100 * share:.1f}% ({parts} of {1e3 * r['fields_seconds']:.0f} ms, in turn)")
        elif "all fields" in stages:
            parts = {s: stages[s] for s in NON_RAY_STAGES if s in stages}
            share = sum(parts.values()) / stages["all fields"]
            check(f"non-ray stages ({', '.join(parts)}) on {mesh}: <= 10% of the fields' time",
                  share <= 0.10, f"{100 * share:.1f}%")
    for r in rows:
        if r["kind"] == "fields" and r["stage"] == "seawater (69)" and r["size"] == "1m":
            check("seawater run (fields + 69 iterations) on 1M triangles < 20 s", r["seconds"] < 20,
                  f"{r['seconds']:.1f} s")
        if r["kind"] == "atmospheric" and r["resolution"] == 2048 and r["stage"].startswith("run 10 a"):
            check(f"atmospheric {r['stage'][4:]} at 2048^2 < 10 s", r["seconds"] < 10, f"{r['seconds']:.2f} s")
        if r["kind"] == "bake" and r["resolution"] == 4096:
            check("full bake at 4096^2 < 5 s", r["seconds"] < 5, f"{r['seconds']:.2f} s")
        if r["kind"] == "blender" and r["stage"] == "bake (full set)":
            check(f"bake >= 5x faster than Cycles, same channels ({r['mesh']})", r["cycles_ratio"] >= 5,
                  f"{r['cycles_ratio']:.1f}x")
    # Memory: one target per mesh, its stage nearest to (or furthest over) the budget.
    worst = {}
    for r in rows:
        if r.get("peak_bytes") is None or not (r.get("vertices") or r.get("texels")):
            continue
        if r["kind"] == "blender" and r["stage"].startswith("cycles"):
            continue  # Blender's own work
        if r["mesh"] not in worst or r["peak_bytes"] / budget(r) > worst[r["mesh"]]["peak_bytes"] / budget(worst[r["mesh"]]):
            worst[r["mesh"]] = r
    for mesh, r in worst.items():
        check(f"peak memory on {mesh} < 1 KB/vertex + 64 B/texel (worst: {r['stage'].strip()})",
              r["peak_bytes"] <= budget(r), f"{r['peak_bytes'] / MB:.1f} MB of {budget(r) / MB:.1f} MB")
    for stage, s in scale.items():
        if stage.startswith("seawater") or stage == "beyond fields":
            continue  # the surface graph's spacing follows the mesh's size, not its tessellation
        check(f"{stage}: time per vertex {'-'.join(s['us_per_vertex'])} grows at most 1.5x", s["growth"] <= 1.5,
              f"{s['growth']:.2f}x (max/min {s['ratio']:.2f}x)")
    return results


def report(args, rows, extra):
    """Print the table, the scaling and the targets; write the JSON."""
    scale = scaling(rows, args.sizes)
    results = targets(rows, scale, args.sizes)
    say("\n" + table(rows))
    say(LEGEND)
    if scale:
        say("\ntime per vertex (us) by torus size")
        for stage, s in scale.items():
            cells = "  ".join(f"{k}: {v:8.3f}" for k, v in s["us_per_vertex"].items())
            say(f"  {stage:<16} {cells}   max/min {s['ratio']:.2f}x  growth {s.get('growth', s['ratio']):.2f}x")
    say("\ntargets")
    for t in results:
        say(f"  {'PASS' if t['pass'] else 'FAIL'}  {t['target']}: {t['value']}")
    say(f"\n{sum(t['pass'] for t in results)} of {len(results)} targets pass")
    os.makedirs(os.path.dirname(os.path.abspath(args.json)), exist_ok=True)
    with open(args.json, "w") as f:
        json.dump({"sizes": args.sizes, "cpus": os.cpu_count(), **extra, "rows": rows,
                   "scaling": scale, "targets": results}, f, indent=1)
    say(f"written {args.json}")


LEGEND = """
wall s: best of the runs (stages under 1 s are repeated to fill a second); Mvert/s from wall
time; embree: the same rays replayed bare with the same query, ratio = replay time / stage
time; cycles s / x: Blender's own way timed in the same process, x = its time / ours;
fields%: share of 'all fields'; peak MB: the child's max RSS above start-up (Blender rows:
the stage's growth of the resident set); B/texel: after 1 KB per vertex; budget: within
1 KB/vertex + 64 B/texel; 2t/1t: speed-up on all cores against one."""


def main():
    args = arguments()
    if args.report:
        data = load(args.report)
        args.sizes = data["sizes"]
        report(args, data["rows"], {k: v for k, v in data.items()
                                    if k not in ("sizes", "cpus", "rows", "scaling", "targets")})
        return 0
    bench = os.path.join(args.build, "tests", "bench")
    work = os.path.join(os.path.dirname(os.path.abspath(args.json)), "work")
    os.makedirs(work, exist_ok=True)
    log = os.path.join(work, "suite.log")
    open(log, "w").close()
    start = time.perf_counter()
    with open("/proc/loadavg") as f:
        load_before = f.read().split()[:3]
    rows, comparisons = [], []
    say(f"run_suite: sizes {','.join(args.sizes)}{'' if args.no_scene else ' + scene'}, "
        f"{os.cpu_count()} CPUs, load {' '.join(load_before)}"
        f"{', every vertex tracing all of its rays' if args.no_share_rays else ''}; children's output in {log}")
    if "fields" in args.parts:
        run_fields(args, os.path.join(bench, "corrode_bench"), work, log, rows)
    if "atmospheric" in args.parts:
        run_atmospheric(os.path.join(bench, "corrode_bench_atmospheric"), work, log, rows)
    if "bake" in args.parts:
        run_bake(os.path.join(bench, "corrode_bench_bake"), work, log, rows)
    if "blender" in args.parts:
        run_blender(args, work, log, rows, comparisons)
    with open("/proc/loadavg") as f:
        load_after = f.read().split()[:3]
    elapsed = time.perf_counter() - start
    report(args, rows, {"load_before": load_before, "load_after": load_after, "seconds": elapsed,
                        "comparisons": comparisons, "share_rays": not args.no_share_rays})
    say(f"suite took {elapsed / 60:.1f} min, load {' '.join(load_before)} before, "
        f"{' '.join(load_after)} after")
    return 0


if __name__ == "__main__":
    sys.exit(main())
