#!/usr/bin/python3
"""The cost of error tolerances in instructions executed, not seconds (issue #19).

On a shared machine frame times vary by 10-15% from run to run, more than the
differences error control's costs are argued over; the instructions llvmpipe's
JIT-compiled shaders execute do not vary. Each run renders one frame with
hexvolume-render under valgrind's callgrind (--size, default 128x128: about two
minutes a run) and sums the instructions of the code valgrind finds in no object
file: the shaders (the boundary pass and the composite draw included, the same for
every tolerance). Per build, dataset and method: the instructions at each tolerance and
their ratio to the same build's tolerance 0. Builds run two at a time (one core each
under valgrind). Writes results.csv and prints a table.

    Testing/Benchmark/instruction_cost.py --build this=build/vtk/bin/hexvolume-render \
        [--build base=OLD/bin/hexvolume-render] --output bench/instructions \
        [--datasets bluntfin,office] [--methods quadrature,adaptive] [--tolerances 0,0.001953125]

Needs valgrind (callgrind_annotate with it) and a display (run under xvfb-run).
"""
import argparse
import concurrent.futures
import csv
import os
import re
import shutil
import subprocess
import sys
import tempfile

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def jit_instructions(annotated):
    """Instructions of the functions callgrind_annotate lists in no object ("[???]")."""
    total = 0
    for line in annotated.splitlines():
        match = re.match(r"\s*([\d,]+)\s.*\[\?\?\?\]\s*$", line)
        if match:
            total += int(match.group(1).replace(",", ""))
    return total


def run(index, binary, inputs, method, tolerance, size, work):
    out = os.path.join(work, "callgrind.%d.out" % index)
    command = ["valgrind", "--tool=callgrind", "--callgrind-out-file=" + out, binary] + inputs + [
        "--method", method, "--error-tolerance", str(tolerance), "--size", "%dx%d" % (size, size),
        "--frames", "1", "-o", out + ".png"]
    done = subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if done.returncode != 0:
        raise RuntimeError("%s: exit %d: %s" % (" ".join(command), done.returncode, done.stderr[-500:]))
    annotated = subprocess.run(["callgrind_annotate", "--inclusive=no", "--threshold=100", out],
                               stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, check=True).stdout
    return jit_instructions(annotated)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--build", action="append", required=True, help="NAME=PATH of a hexvolume-render")
    parser.add_argument("--output", required=True)
    parser.add_argument("--data", default=os.path.join(os.path.dirname(REPO), "shared", "data"))
    parser.add_argument("--datasets", default="bluntfin,office", help="comma-separated subset of builtin,bluntfin,office")
    parser.add_argument("--methods", default="quadrature,adaptive")
    parser.add_argument("--tolerances", default="0,0.001953125")
    parser.add_argument("--size", type=int, default=128)
    args = parser.parse_args()
    for tool in ("valgrind", "callgrind_annotate"):
        if not shutil.which(tool):
            sys.exit("instruction_cost.py: %s not found (apt-get install valgrind)" % tool)
    builds = []
    for spec in args.build:
        name, _, path = spec.partition("=")
        if not path or not os.access(path, os.X_OK):
            sys.exit("instruction_cost.py: --build %s: not NAME=an executable" % spec)
        builds.append((name, os.path.abspath(path)))
    datasets = {"builtin": [],
                "bluntfin": [os.path.join(args.data, "bluntfin", "bluntfin.vts"), "--array", "Density"],
                "office": [os.path.join(args.data, "office", "office.binary.vtk")]}
    chosen = args.datasets.split(",")
    unknown = [d for d in chosen if d not in datasets]
    if unknown:
        sys.exit("instruction_cost.py: unknown datasets: " + ",".join(unknown))
    tolerances = [float(t) for t in args.tolerances.split(",")]
    if 0.0 not in tolerances:
        tolerances.insert(0, 0.0)
    jobs = [(b, d, m, t) for b in builds for d in chosen for m in args.methods.split(",") for t in tolerances]
    results = {}
    with tempfile.TemporaryDirectory() as work, concurrent.futures.ThreadPoolExecutor(2) as pool:
        futures = {pool.submit(run, i, b[1], datasets[d], m, t, args.size, work): (b[0], d, m, t)
                   for i, (b, d, m, t) in enumerate(jobs)}
        for future in concurrent.futures.as_completed(futures):
            results[futures[future]] = future.result()
            print("%s %s %s %g: %d" % (futures[future] + (results[futures[future]],)), flush=True)
    os.makedirs(args.output, exist_ok=True)
    rows = []
    for name, _ in builds:
        for d in chosen:
            for m in args.methods.split(","):
                zero = results[(name, d, m, 0.0)]
                for t in tolerances:
                    rows.append({"build": name, "dataset": d, "method": m, "tolerance": t, "size": args.size,
                                 "jit_instructions": results[(name, d, m, t)],
                                 "ratio_to_tolerance_0": results[(name, d, m, t)] / zero})
    with open(os.path.join(args.output, "results.csv"), "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        writer.writeheader()
        writer.writerows(rows)
    print("%-8s %-9s %-10s %-12s %14s %8s" % ("build", "dataset", "method", "tolerance", "instructions", "ratio"))
    for r in rows:
        print("%-8s %-9s %-10s %-12g %14d %8.3f" % (r["build"], r["dataset"], r["method"], r["tolerance"],
                                                  r["jit_instructions"], r["ratio_to_tolerance_0"]))


if __name__ == "__main__":
    main()
