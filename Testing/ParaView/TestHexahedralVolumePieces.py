"""Four MPI ranks against one: a rank with an empty piece, a rank whose piece has no hexahedra.

Run by /usr/bin/python3: TestHexahedralVolumePieces.py PVBATCH PLUGIN MPIEXEC MODE
HexahedralVolumePieces.py makes three slabs apart along x (hexahedra; wedges and
tetrahedra only; hexahedra) and hands four ranks the pieces [slab 0], [slab 1], [],
[slab 2]. pvbatch renders it serially and on 4 ranks (mpiexec -np 4), MODE:
  - redistributed (Use Data Partitions off, the default): ParaView redistributes the
    cells over the ranks before rendering;
  - partitions (Use Data Partitions on): each rank keeps its piece (the ranks ordered by
    cells that partition the pieces' union, as the slabs are apart), so one rank renders
    nothing and one only wedges and tetrahedra.
The 4-rank image must match the serial one within 0.5/255 RMSE, and within 4/255 at
every pixel (each rank's image and each composite step are rounded to 8 bits), with no
error or warning from any rank, and each rank must have made the piece it was meant to."""
import json
import os
import subprocess
import sys

import numpy as np

pvbatch, plugin, mpiexec, mode = sys.argv[1:5]
out = os.path.join(os.environ["HEXVOLUME_TEST_OUTPUT_DIR"], "HexahedralVolumePieces")
os.makedirs(out, exist_ok=True)
script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "HexahedralVolumePieces.py")
failures = []


def check(ok, message):
    print(("ok:   " if ok else "FAIL: ") + message, flush=True)
    if not ok:
        failures.append(message)


def run(command, prefix, partitions):
    env = dict(os.environ, PV_PLUGIN_PATH="")
    for attempt in range(3):
        result = subprocess.run(command + [script, plugin, prefix, str(partitions)], capture_output=True,
                                text=True, env=env, timeout=600)
        # Xvfb under load sometimes refuses a connection (the machine, not the test).
        if "bad X server connection" not in result.stdout + result.stderr:
            break
        print("Xvfb refused a connection; running again (%d)" % (attempt + 1), flush=True)
    pieces, report = [], None
    for line in result.stdout.splitlines():
        if line.startswith("PIECE "):
            pieces.append(json.loads(line[6:]))
        elif line.startswith("RESULT "):
            report = json.loads(line[7:])
    text = result.stdout + result.stderr
    errors = [l for l in text.splitlines() if "ERR" in l or "Traceback" in l or "Warning" in l or "WARN" in l]
    if result.returncode != 0 or report is None or errors:
        print(result.stdout[-4000:], result.stderr[-4000:])
    image = np.load(prefix + ".npy").astype(np.float64) if os.path.exists(prefix + ".npy") else None
    return result.returncode, pieces, report, errors, image


serial_prefix = os.path.join(out, "serial-" + mode)
rc, pieces, report, errors, serial = run([pvbatch, "--force-offscreen-rendering"], serial_prefix, 0)
check(rc == 0 and report is not None and serial is not None, "serial pvbatch rendered (exit %d)" % rc)
check(not errors, "no errors or warnings from the serial run (%d lines)" % len(errors))
total = None
if report:
    total = report["total_cells"]
    check(report["rank0_cells"] == total, "serial: the mapper received all %d of %d cells"
          % (report["rank0_cells"], total))
if serial is not None:
    lit = int(np.count_nonzero(serial.max(axis=1) > 8))
    check(lit > 0.1 * len(serial), "serial image: %d of %d pixels lit" % (lit, len(serial)))

launcher = [mpiexec, "-np", "4"]
if os.geteuid() == 0:
    launcher.append("--allow-run-as-root")
launcher += ["--oversubscribe", pvbatch, "--force-offscreen-rendering"]
MODES = {"partitions": (1, "data partitions"), "redistributed": (0, "redistributed")}
for partitions, name in [MODES[mode]]:
    prefix = os.path.join(out, "mpi4-partitions%d" % partitions)
    rc, pieces, report, errors, image = run(launcher, prefix, partitions)
    check(rc == 0 and report is not None and image is not None, "%s: 4 ranks rendered (exit %d)" % (name, rc))
    check(not errors, "%s: no errors or warnings from any rank (%d lines)" % (name, len(errors)))
    made = {p["piece"]: p for p in pieces if p["pieces"] == 4}
    check(sorted(made) == [0, 1, 2, 3], "%s: every rank made its piece (%s)" % (name, sorted(made)))
    if sorted(made) == [0, 1, 2, 3]:
        check(made[2]["cells"] == 0, "%s: piece 2 is empty (%d cells)" % (name, made[2]["cells"]))
        check(made[1]["cells"] > 0 and "hexahedron" not in made[1]["types"],
              "%s: piece 1 has no hexahedra (%s)" % (name, made[1]["types"]))
        check(made[0]["types"].get("hexahedron", 0) == made[0]["cells"] > 0,
              "%s: piece 0 is hexahedra (%s)" % (name, made[0]["types"]))
        if total is not None:
            check(sum(p["cells"] for p in made.values()) == total,
                  "%s: the pieces hold the %d cells of the serial run" % (name, total))
    if report and partitions == 1 and sorted(made) == [0, 1, 2, 3]:
        # Kept as made: rank 0's mapper renders its own piece, not the whole mesh.
        check(report["rank0_cells"] == made[0]["cells"], "%s: rank 0 rendered %d cells (its piece: %d)"
              % (name, report["rank0_cells"], made[0]["cells"]))
    if report:
        check(report["lost_rays"] == 0, "%s: no lost rays on rank 0 (%d)" % (name, report["lost_rays"]))
    if image is not None and serial is not None:
        difference = np.abs(image - serial)
        rmse = float(np.sqrt(np.mean(difference ** 2)))
        worst = float(difference.max())
        print("%s: RMSE %.4f/255, max %.1f/255, %d pixels differ"
              % (name, rmse, worst, int(np.count_nonzero(difference.max(axis=1)))))
        check(rmse <= 0.5, "%s: 4 ranks against one: RMSE %.4f/255 (bound 0.5)" % (name, rmse))
        check(worst <= 4.0, "%s: 4 ranks against one: max %.1f/255 (bound 4)" % (name, worst))

print("FAILED" if failures else "OK")
sys.exit(1 if failures else 0)
