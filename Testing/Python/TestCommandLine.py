"""hexvolume-render: help lists only methods that exist, the default mesh renders to a
non-empty PNG with each (VTK's own mappers included), --json is machine-readable and
--compare-reference reports the error against the CPU reference, and bad input (missing or corrupt files,
unknown arrays, bad options) exits with status 2 and exactly one line on stderr, which
names the first bad argument. Blend modes: a bad --blend-mode, isosurface without
--iso-values and a method that renders composite only are such bad input; the blend
mode (and its iso-values or average range) is in the JSON; the reference renders the
modes too (maximum: close to the quadrature method's). Shading: --shade with a method that
cannot shade (tetrahedral, regular, VTK's unstructured mappers), a blend
mode it does not apply in, a lighting coefficient without --shade or out of range are bad
input; "shade" (and the coefficients, VTK's defaults unless given) is in the JSON; the
quadrature method's shaded image differs from its unshaded one and is within 1/255 RMSE
of the reference's."""
import json
import os
import subprocess
import sys

import numpy
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

exe = os.environ["HEXVOLUME_RENDER"]
bad = os.environ["HEXVOLUME_BAD_DATA_DIR"]
data = os.environ["HEXVOLUME_DATA_DIR"]
out = os.environ.get("HEXVOLUME_TEST_OUTPUT_DIR", ".")
# Measured (llvmpipe): --shade changes the quadrature image by 10.4/255 on average; in
# maximum mode quadrature is 0.096/255 RMSE from the reference (21.9 from its composite
# image, what a reference still rendering composite would give). Bounds with margins.
SHADE_BOUND = 3.0
MAXIMUM_RMSE_BOUND = 1.0
SHADED_RMSE_BOUND = 1.0  # the shaded images' RMSE against the reference (test: 1/255)


def fail(message):
    print("FAIL:", message)
    sys.exit(1)


def run(*args):
    p = subprocess.run([exe, *args], capture_output=True, text=True, timeout=300)
    return p.returncode, p.stdout, p.stderr


# Help: every method named is accepted.
rc, stdout, _ = run("--help")
if rc != 0 or "--method" not in stdout:
    fail("--help failed")
methods = []
in_methods = False
for line in stdout.splitlines():
    if line.strip().startswith("--method"):
        in_methods = True
        continue
    if in_methods:
        if line.strip().startswith("--"):
            break
        methods.append(line.strip().split(":")[0])
if not methods or "reference" not in methods:
    fail("no methods listed: %r" % methods)

# The default mesh, every listed method.
for method in methods:
    png = os.path.join(out, "cli-default-%s.png" % method)
    rc, stdout, stderr = run("--method", method, "--size", "64x48", "--json", "--output", png)
    if rc != 0:
        fail("%s: exit %d: %s" % (method, rc, stderr))
    info = json.loads(stdout)
    if info["method"] != method or info["width"] != 64 or info["time_per_frame_s"] <= 0:
        fail("bad JSON: %r" % info)
    reader = vtkPNGReader()
    reader.SetFileName(png)
    reader.Update()
    image = reader.GetOutput()
    if image.GetDimensions()[:2] != (64, 48):
        fail("%s: PNG size %r" % (method, image.GetDimensions()))
    lit = sum(1 for p in range(64 * 48) if max(image.GetPointData().GetScalars().GetTuple(p)[:3]) > 10)
    print("%s: %d of %d pixels lit, %.3f s per frame" % (method, lit, 64 * 48, info["time_per_frame_s"]))
    if lit < 200:
        fail("%s: image nearly empty (%d lit pixels)" % (method, lit))

# --compare-reference: the first frame against the CPU reference, in the JSON; the
# hexahedral method close to it, VTK's projected tetrahedra of the split mesh farther
# (README: 12-50x); --frames and --camera-path as asked.
errors = {}
for method in ("quadrature", "vtk-projected-tetrahedra"):
    png = os.path.join(out, "cli-compare-%s.png" % method)
    rc, stdout, stderr = run("--method", method, "--size", "64x64", "--frames", "3", "--camera-path",
                             "--compare-reference", "--json", "--output", png)
    if rc != 0:
        fail("%s --compare-reference: exit %d: %s" % (method, rc, stderr))
    info = json.loads(stdout)
    if info["frames"] != 3 or info["camera_path"] is not True or not info["renderer"]:
        fail("%s: frames, camera path or renderer not reported: %r" % (method, info))
    errors[method] = info["rmse"]
    print("%s: RMSE %.3f/255 (max %g) against the reference" % (method, info["rmse"], info["max_error"]))
if not (errors["quadrature"] < 1.0 and errors["vtk-projected-tetrahedra"] > 5 * errors["quadrature"]):
    fail("RMSE against the reference: %r" % errors)

# --profile: the pass times and the work counters in the JSON, consistent; refused for
# a method it cannot profile.
for method in ("adaptive", "tet5"):
    rc, stdout, stderr = run("--method", method, "--size", "64x64", "--frames", "2", "--profile", "--json",
                             "--output", os.path.join(out, "cli-profile-%s.png" % method))
    if rc != 0:
        fail("%s --profile: exit %d: %s" % (method, rc, stderr))
    p = json.loads(stdout).get("profile")
    print("%s --profile: %r" % (method, p))
    if not p or p["boundary_s"] <= 0 or p["resolve_s"] <= 0 or p["cell_segments"] <= 0:
        fail("%s --profile: pass times or segments missing: %r" % (method, p))
    if method == "adaptive" and not (p["composite_s"] > 0 and p["dispatches"] >= 1 and p["covered_pixels"] > 0
                                     and p["pieces_per_segment"] >= 1 and p["patch_tests_per_segment"] >= 6):
        fail("adaptive --profile: counters inconsistent: %r" % p)
# --early-ray-termination: rays that stop at opacity 0.5 walk fewer cells than rays that
# never stop (tolerance 0, so that only the option decides where they stop).
segments = {}
for opacity in ("0.5", "1"):
    rc, stdout, stderr = run("--method", "adaptive", "--size", "64x64", "--frames", "1", "--profile", "--json",
                             "--error-tolerance", "0", "--early-ray-termination", opacity,
                             "--output", os.path.join(out, "cli-termination.png"))
    if rc != 0:
        fail("--early-ray-termination %s: exit %d: %s" % (opacity, rc, stderr))
    info = json.loads(stdout)
    segments[opacity] = info["profile"]["cell_segments"]
    if info["early_ray_termination"] != float(opacity):
        fail("--early-ray-termination %s reported as %r" % (opacity, info["early_ray_termination"]))
print("cell segments by early ray termination: %r" % segments)
if not segments["0.5"] < 0.9 * segments["1"]:
    fail("--early-ray-termination 0.5 did not stop rays earlier: %r" % segments)
rc, _, stderr = run("--method", "reference", "--profile", "--size", "16x16", "--output", os.path.join(out, "cli-bad.png"))
if rc != 2 or "--profile" not in stderr:
    fail("--profile with the reference method: exit %d, %r" % (rc, stderr))

# A mesh larger than the GPU takes is the input's size, not a renderer failure: exit 2
# with the mapper's one line (too many storage blocks, a record larger than a block),
# for a hexahedral and a tetrahedral method; and the same mesh split over a few blocks
# renders the image of one block per array.
for method, size, words in (("quadrature", 256, "storage blocks"), ("tet5", 1024, "storage blocks"),
                            ("adaptive", 8, "records")):
    rc, _, stderr = run("--method", method, "--maximum-buffer-size", str(size), "--size", "16x16",
                        "--output", os.path.join(out, "cli-bad.png"))
    lines = [l for l in stderr.splitlines() if l.strip()]
    print("%s --maximum-buffer-size %d: exit %d, %r" % (method, size, rc, lines))
    if rc != 2 or len(lines) != 1 or words not in lines[0]:
        fail("%s --maximum-buffer-size %d: exit %d (want 2), %r" % (method, size, rc, lines))
rc, _, stderr = run("--maximum-buffer-size", "-1", "--output", os.path.join(out, "cli-bad.png"))
if rc != 2 or "--maximum-buffer-size" not in stderr:
    fail("--maximum-buffer-size -1: exit %d, %r" % (rc, stderr))
split_images = []
for size in ("0", "65536"):
    png = os.path.join(out, "cli-split-%s.png" % size)
    rc, stdout, stderr = run("--maximum-buffer-size", size, "--size", "64x64", "--output", png)
    if rc != 0:
        fail("--maximum-buffer-size %s: exit %d: %s" % (size, rc, stderr))
    split_images.append(png)
# A real file with a named array.
rc, stdout, stderr = run(os.path.join(data, "disk_out_ref", "disk_out_ref.ex2"), "--array", "Temp",
                         "--size", "32x32", "--output", os.path.join(out, "cli-disk.png"))
if rc != 0:
    fail("disk_out_ref.ex2: exit %d: %s" % (rc, stderr))

# Bad input: status 2, one line on stderr.
cases = [
    ("missing file", ["/nonexistent/mesh.vtu"]),
    ("unknown array", ["--array", "NoSuchArray"]),
    ("unknown method", ["--method", "magic"]),
    ("bad size", ["--size", "12"]),
    ("bad number", ["--zoom", "abc"]),
    ("unknown option", ["--frobnicate"]),
    ("missing transfer-function file", ["--tf", "/nonexistent/tf.txt"]),
    ("unknown blend mode", ["--blend-mode", "brightest"]),
    ("isosurface without iso-values", ["--blend-mode", "isosurface"]),
    ("bad iso-values", ["--blend-mode", "isosurface", "--iso-values", "0.2,x"]),
    ("iso-values without isosurface", ["--iso-values", "0.5"]),
    ("bad average range", ["--blend-mode", "average", "--average-range", "1,0"]),
    ("average range without average", ["--average-range", "0,1"]),
    ("blend mode of a tetrahedral method", ["--method", "tet5", "--blend-mode", "maximum"]),
    ("blend mode of a regular method", ["--method", "regular-post", "--blend-mode", "additive"]),
    ("blend mode of VTK's projected tetrahedra", ["--method", "vtk-projected-tetrahedra",
                                                  "--blend-mode", "isosurface", "--iso-values", "0.5"]),
    ("shade of a tetrahedral method", ["--method", "tet5", "--shade"]),
    ("shade of a regular method", ["--method", "regular-preint", "--shade"]),
    ("shade of VTK's Bunyk mapper", ["--method", "vtk-bunyk", "--shade"]),
    ("shade in maximum blend mode", ["--shade", "--blend-mode", "maximum"]),
    ("ambient without shade", ["--ambient", "0.3"]),
    ("specular power without shade", ["--specular-power", "20"]),
    ("bad diffuse", ["--shade", "--diffuse", "1.5"]),
    ("bad specular", ["--shade", "--specular", "x"]),
    ("bad specular power", ["--shade", "--specular-power", "-1"]),
    ("bad early ray termination", ["--early-ray-termination", "0.2"]),
]
for folder in (bad, os.path.join(bad, "unrenderable")):
    for name in sorted(os.listdir(folder)):
        path = os.path.join(folder, name)
        if name != "README.md" and not os.path.isdir(path):
            cases.append(("corpus " + name, [path]))
for label, args in cases:
    rc, stdout, stderr = run(*args, "--size", "16x16", "--output", os.path.join(out, "cli-bad.png"))
    lines = [l for l in stderr.splitlines() if l.strip()]
    print("%s: exit %d, stderr %r" % (label, rc, lines))
    if rc != 2:
        fail("%s: exit status %d, expected 2" % (label, rc))
    if len(lines) != 1 or not lines[0].startswith("hexvolume-render: "):
        fail("%s: expected one line on stderr, got %r" % (label, lines))

# The messages of the blend-mode and shading refusals say what is wrong.
messages = [(["--blend-mode", "brightest"], "unknown blend mode 'brightest'"),
            (["--blend-mode", "isosurface"], "--iso-values"),
            (["--method", "tet6", "--blend-mode", "maximum"],
             "blend mode maximum is not supported by method tet6; use the hexahedral methods"),
            (["--ambient", "0.3"], "--ambient needs --shade"),
            (["--shade", "--blend-mode", "additive"], "--shade needs --blend-mode composite or isosurface")]
messages += [(["--method", m, "--shade"], "shading is not supported by method %s" % m)
             for m in ("tet5", "tet6", "regular-post", "regular-preint",
                       "vtk-projected-tetrahedra", "vtk-bunyk", "vtk-zsweep")]
for args, words in messages:
    rc, _, stderr = run(*args, "--size", "16x16", "--output", os.path.join(out, "cli-bad.png"))
    if rc != 2 or words not in stderr:
        fail("%s: expected exit 2 and %r, got %d %r" % (args, words, rc, stderr))

# Blend modes and shading reach the JSON (the hexahedral shader's modes are tested by
# their own tests, not pixels here): composite by default, iso-values and the average
# range as given.
blend_runs = [
    ([], {"blend_mode": "composite"}),
    (["--blend-mode", "maximum"], {"blend_mode": "maximum"}),
    (["--method", "adaptive", "--blend-mode", "isosurface", "--iso-values", "0.25,0.75"],
     {"blend_mode": "isosurface", "iso_values": [0.25, 0.75]}),
    (["--blend-mode", "average", "--average-range", "0.1,0.9"],
     {"blend_mode": "average", "average_range": [0.1, 0.9]}),
    (["--method", "vtk-gpu-resampled", "--resample", "32x32x32", "--blend-mode", "minimum"],
     {"blend_mode": "minimum", "method": "vtk-gpu-resampled"}),
    (["--method", "reference", "--blend-mode", "maximum"], {"blend_mode": "maximum", "method": "reference"}),
    (["--method", "reference", "--blend-mode", "isosurface", "--iso-values", "0.5"],
     {"blend_mode": "isosurface", "iso_values": [0.5]}),
    # Shading: off by default; on, with vtkVolumeProperty's defaults or the values given.
    ([], {"shade": False}),
    (["--shade"], {"shade": True, "ambient": 0.1, "diffuse": 0.7, "specular": 0.2, "specular_power": 10}),
    (["--method", "adaptive", "--shade", "--ambient", "0.3", "--diffuse", "0.5", "--specular", "0.4",
      "--specular-power", "30", "--blend-mode", "isosurface", "--iso-values", "0.5"],
     {"shade": True, "ambient": 0.3, "diffuse": 0.5, "specular": 0.4, "specular_power": 30,
      "blend_mode": "isosurface", "iso_values": [0.5]}),
    (["--method", "vtk-gpu-resampled", "--resample", "32x32x32", "--shade"],
     {"shade": True, "method": "vtk-gpu-resampled"}),
]
for args, expected in blend_runs:
    rc, stdout, stderr = run(*args, "--size", "32x32", "--frames", "1", "--json",
                             "--output", os.path.join(out, "cli-blend.png"))
    if rc != 0:
        fail("%s: exit %d: %s" % (args, rc, stderr))
    info = json.loads(stdout)
    print("%s: blend_mode %r" % (" ".join(args) or "(default)", info.get("blend_mode")))
    for key, value in expected.items():
        if info.get(key) != value:
            fail("%s: JSON %s is %r, expected %r" % (args, key, info.get(key), value))
    if "iso_values" not in expected and "iso_values" in info:
        fail("%s: iso_values in the JSON without isosurface" % (args,))
    if not info.get("shade") and "ambient" in info:
        fail("%s: lighting coefficients in the JSON without --shade" % (args,))


def read_png(path):
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    return vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars()).astype(float)


# The built-in mesh at 64 KiB blocks (its cells over several) against one block per array.
split = abs(read_png(split_images[0]) - read_png(split_images[1])).max()
print("--maximum-buffer-size 65536 against 0: max %g/255" % split)
if split != 0:
    fail("--maximum-buffer-size 65536: max %g/255 from one block per array (want 0)" % split)


# A real shaded render: the quadrature method with --shade against without, on the
# built-in mesh (its default lighting: the headlight).
shots = {}
for label, extra in (("unshaded", []), ("shaded", ["--shade"])):
    png = os.path.join(out, "cli-shade-%s.png" % label)
    rc, stdout, stderr = run("--method", "quadrature", "--size", "96x96", "--frames", "1", "--json",
                             "--output", png, *extra)
    if rc != 0:
        fail("quadrature %s: exit %d: %s" % (label, rc, stderr))
    if json.loads(stdout)["shade"] != (label == "shaded"):
        fail("quadrature %s: JSON shade %r" % (label, json.loads(stdout)["shade"]))
    shots[label] = read_png(png)[:, :3]
shade_difference = float(numpy.abs(shots["shaded"] - shots["unshaded"]).mean())
print("quadrature --shade against unshaded: mean absolute difference %.3f/255 per channel" % shade_difference)
if not shade_difference > SHADE_BOUND:
    fail("--shade should change the image by more than %g/255 on average, got %.3f" % (SHADE_BOUND, shade_difference))

# The reference shades as the quadrature method does (the headlight of both).
rc, stdout, stderr = run("--method", "quadrature", "--shade", "--size", "64x64", "--frames", "1",
                         "--compare-reference", "--json", "--output", os.path.join(out, "cli-shaded.png"))
if rc != 0:
    fail("quadrature --shade --compare-reference: exit %d: %s" % (rc, stderr))
shaded_rmse = json.loads(stdout)["rmse"]
print("quadrature --shade: RMSE %.3f/255 against the reference shaded" % shaded_rmse)
if not shaded_rmse < SHADED_RMSE_BOUND:
    fail("shaded: quadrature and reference differ by RMSE %.3f/255" % shaded_rmse)

# The reference renders the blend modes: maximum, as the quadrature method's, close to it.
rc, stdout, stderr = run("--method", "quadrature", "--blend-mode", "maximum", "--size", "64x64", "--frames", "1",
                         "--compare-reference", "--json", "--output", os.path.join(out, "cli-maximum.png"))
if rc != 0:
    fail("quadrature --blend-mode maximum --compare-reference: exit %d: %s" % (rc, stderr))
maximum_rmse = json.loads(stdout)["rmse"]
print("quadrature --blend-mode maximum: RMSE %.3f/255 against the reference's maximum" % maximum_rmse)
if not maximum_rmse < MAXIMUM_RMSE_BOUND:
    fail("maximum blend: quadrature and reference differ by RMSE %.3f/255" % maximum_rmse)

# --list-methods names what --help lists.
rc, stdout, _ = run("--list-methods")
if rc != 0 or stdout.split() != methods:
    fail("--list-methods %r, --help %r" % (stdout.split(), methods))

# The first bad argument of the command line is the one reported, a trailing option
# without its value included.
for args, culprit in [(["--frobnicate", "--zoom", "abc"], "--frobnicate"),
                      (["--zoom", "abc", "--frobnicate"], "--zoom"),
                      (["--size", "16x16", "--output"], "option --output needs a value")]:
    rc, _, stderr = run(*args)
    lines = [l for l in stderr.splitlines() if l.strip()]
    print("%s: exit %d, stderr %r" % (" ".join(args), rc, lines))
    if rc != 2 or len(lines) != 1 or culprit not in lines[0]:
        fail("%s: expected exit 2 and one line naming %s, got %d %r" % (args, culprit, rc, lines))

# A mesh without volume cells is bad input for the tetrahedral methods too, whatever
# their message says.
path = os.path.join(bad, "unrenderable", "no-volume-cells.vtu")
rc, _, stderr = run(path, "--method", "tet5", "--size", "16x16", "--output", os.path.join(out, "cli-bad.png"))
lines = [l for l in stderr.splitlines() if l.strip()]
print("tet5 no-volume-cells.vtu: exit %d, stderr %r" % (rc, lines))
if rc != 2 or len(lines) != 1:
    fail("tet5 no-volume-cells.vtu: exit %d, %r; expected 2 and one line" % (rc, lines))
print("OK")
