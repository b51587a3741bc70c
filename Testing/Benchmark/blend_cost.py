#!/usr/bin/python3
"""The cost of the blend modes, shading and the error tolerance (issues #17, #19), in one run.

Composite rendering without shading, by this build's hexvolume-render and (optionally)
by a baseline build's (given with --baseline), interleaved round by round so that the
machine's noise falls on all alike; then every blend mode, shading and the default error
tolerance with this build. Every run is at error tolerance 0 (the fixed rule, the
default until issue #19 made it 1/512) except the variant that asks for 1/512, so that
the comparisons mean what they meant. Per dataset and method: the median over rounds
of each CLI run's time per frame (the median of --frames, with --camera-path), and the
ratio to this build's composite (and to the same build's: "own"). Writes results.csv and
prints a table.

    Testing/Benchmark/blend_cost.py [--baseline OLD/build/vtk/bin/hexvolume-render] \
        --output bench/blend [--rounds 5] [--size 256] [--variants composite,tolerance-1/512] \
        [--baseline-variants composite,tolerance-1/512] [--datasets builtin,bluntfin,office]
"""
import argparse
import csv
import json
import os
import statistics
import subprocess
import sys
import tempfile

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# (name, extra CLI arguments)
VARIANTS = [
    ("composite", []),
    ("composite-shaded", ["--shade"]),
    ("maximum", ["--blend-mode", "maximum"]),
    ("minimum", ["--blend-mode", "minimum"]),
    ("average", ["--blend-mode", "average"]),
    ("additive", ["--blend-mode", "additive"]),
    ("isosurface", ["--blend-mode", "isosurface", "--iso-values", "ISO"]),
    ("isosurface-shaded", ["--blend-mode", "isosurface", "--iso-values", "ISO", "--shade"]),
    ("tolerance-1/512", ["--error-tolerance", "0.001953125"]),
]
# Every run's tolerance unless its variant sets one (see the docstring).
FIXED_RULE = ["--error-tolerance", "0"]


def library_environment(cli):
    """The environment for a build's CLI: its own build's libraries first. hexvolume-env.sh
    puts this build's on LD_LIBRARY_PATH, which would otherwise win over the baseline
    CLI's run path and render the baseline with this build's library (its shaders)."""
    env = dict(os.environ)
    own = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(cli))), "lib")
    env["LD_LIBRARY_PATH"] = own + (":" + env["LD_LIBRARY_PATH"] if env.get("LD_LIBRARY_PATH") else "")
    return env


def run(cli, arguments, workdir):
    result = subprocess.run([cli] + arguments + ["--json"], capture_output=True, text=True, cwd=workdir,
                            env=library_environment(cli))
    if result.returncode != 0:
        return None, result.stderr.strip().splitlines()[-1:] or ["exit %d" % result.returncode]
    return json.loads(result.stdout), None


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--baseline", help="a baseline build's hexvolume-render (its composite is run too)")
    parser.add_argument("--baseline-variants", default="composite",
                        help="the variants the baseline build runs too (default composite)")
    parser.add_argument("--cli", default=os.path.join(REPO, "build", "vtk", "bin", "hexvolume-render"))
    parser.add_argument("--data", default=os.environ.get("HEXVOLUME_DATA_DIR", os.path.join(REPO, "..", "shared", "data")))
    parser.add_argument("--output", default=os.path.join(REPO, "bench", "blend"))
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--size", type=int, default=256)
    parser.add_argument("--frames", type=int, default=8)
    parser.add_argument("--variants", help="comma-separated subset of " + ",".join(v for v, _ in VARIANTS))
    parser.add_argument("--datasets", default="builtin,bluntfin", help="comma-separated subset of builtin,bluntfin,office")
    args = parser.parse_args()
    variants = [v for v in VARIANTS if not args.variants or v[0] in args.variants.split(",")]
    # (name, file and array arguments, iso-values)
    known = [("builtin", [], "0.3,0.6"),
             ("bluntfin", [os.path.join(args.data, "bluntfin", "bluntfin.vts"), "--array", "Density"], "1.5,3"),
             ("office", [os.path.join(args.data, "office", "office.binary.vtk")], "-1.5,0")]
    datasets = [d for d in known if d[0] in args.datasets.split(",")]
    methods = ["quadrature", "adaptive"]
    os.makedirs(args.output, exist_ok=True)
    times = {}  # (dataset, method, build, variant) -> [median frame s per round]
    failures = {}
    with tempfile.TemporaryDirectory() as workdir:
        for round_ in range(args.rounds):
            for name, files, iso in datasets:
                for method in methods:
                    common = files + ["--method", method, "--size", "%dx%d" % (args.size, args.size), "--frames",
                                      str(args.frames), "--camera-path", "--output", os.path.join(workdir, "out.png")]
                    chosen = [(v, [iso if a == "ISO" else a for a in extra]) for v, extra in variants]
                    older = [(v, extra) for v, extra in chosen if v in args.baseline_variants.split(",")]
                    if args.baseline and not any(v == "composite" for v, _ in older):
                        older.insert(0, ("composite", []))
                    runs = ([("baseline", args.baseline, v, extra) for v, extra in older] if args.baseline else []) + [
                        ("this", args.cli, v, extra) for v, extra in chosen]
                    for build, cli, variant, extra in runs:
                        pinned = [] if "--error-tolerance" in extra else FIXED_RULE
                        out, error = run(cli, common + pinned + extra, workdir)
                        key = (name, method, build, variant)
                        if out is None:
                            failures[key] = error
                            continue
                        times.setdefault(key, []).append(out["time_per_frame_s"])
            print("round %d of %d done" % (round_ + 1, args.rounds), flush=True)
    rows = []
    for (name, method, build, variant), values in sorted(times.items()):
        composite = times.get((name, method, "this", "composite"))
        own = times.get((name, method, build, "composite"))
        median = statistics.median(values)
        rows.append({"dataset": name, "method": method, "build": build, "variant": variant, "rounds": len(values),
                     "median_frame_s": median, "min_frame_s": min(values), "max_frame_s": max(values),
                     "ratio_to_composite": median / statistics.median(composite) if composite else None,
                     "ratio_to_own_composite": median / statistics.median(own) if own else None})
    if not rows:
        for key, error in failures.items():
            print("FAILED", key, error, file=sys.stderr)
        print("blend_cost.py: no run succeeded (is there a display? run under xvfb-run)", file=sys.stderr)
        return 1
    with open(os.path.join(args.output, "results.csv"), "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        writer.writeheader()
        writer.writerows(rows)
    print("%-9s %-10s %-8s %-18s %10s %17s %8s %8s" % ("dataset", "method", "build", "variant", "median s",
                                                       "rounds' range", "ratio", "own"))
    for r in rows:
        print("%-9s %-10s %-8s %-18s %10.4f %8.4f-%8.4f %8.3f %8.3f" % (
            r["dataset"], r["method"], r["build"], r["variant"], r["median_frame_s"], r["min_frame_s"],
            r["max_frame_s"], r["ratio_to_composite"] or 0.0, r["ratio_to_own_composite"] or 0.0))
    for key, error in failures.items():
        print("FAILED", key, error, file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
