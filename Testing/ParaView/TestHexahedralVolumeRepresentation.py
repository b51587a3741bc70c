"""The "Hexahedral Volume" representation in ParaView against the VTK-only pipeline.

Run by /usr/bin/python3 with the VTK tree's `hexvolume` package on PYTHONPATH:
  python3 TestHexahedralVolumeRepresentation.py PVBATCH PLUGIN BASELINE
1. pvbatch renders ../shared/data/disk_out_ref/disk_out_ref.ex2 with every method of the
   representation: each image shows the mesh, and pvbatch reports no error (an OpenGL
   error after any of its renders included: HexahedralVolumeScene.py asks).
2. The quadrature image matches the same view rendered by vtkHexVolumeMapper in a VTK
   render window (within 2/255 RMSE, no OpenGL error) and the baseline image (within
   2/255 RMSE).
3. Moving the camera in a script loop re-renders without re-uploading anything.
4. mpirun -np 2 pvbatch: the data is split across the ranks (ordered compositing) and
   the image matches the serial one within 2/255 RMSE."""
import json
import math
import os
import shutil
import subprocess
import sys

import numpy as np
import vtk  # noqa: F401
from vtkmodules.util.numpy_support import vtk_to_numpy
import hexvolume

import GLErrors  # this folder's (the script's own folder is on sys.path)

pvbatch, plugin, baseline = sys.argv[1:4]
data = os.environ["HEXVOLUME_DATA_DIR"]
out = os.path.join(os.environ["HEXVOLUME_TEST_OUTPUT_DIR"], "HexahedralVolumeRepresentation")
os.makedirs(out, exist_ok=True)
here = os.path.dirname(os.path.abspath(__file__))
failures = []


def check(ok, message):
    print(("ok:   " if ok else "FAIL: ") + message, flush=True)
    if not ok:
        failures.append(message)


def read_png(path):
    reader = vtk.vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    image = vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars()).astype(np.float64)
    return image[:, :3]


def rmse(a, b):
    return float(np.sqrt(np.mean((a - b) ** 2)))


# The scene: ParaView's default map on Temp, its opacity ramp, a fixed camera.
path = os.path.join(data, "disk_out_ref", "disk_out_ref.ex2")
reader = hexvolume.vtkHexahedralMeshReader()
reader.SetFileName(path)
reader.Update()
grid = reader.GetOutput()
lo, hi = grid.GetPointData().GetArray("Temp").GetRange()
b = grid.GetBounds()
center = [0.5 * (b[2 * c] + b[2 * c + 1]) for c in range(3)]
radius = 0.5 * math.sqrt(sum((b[2 * c + 1] - b[2 * c]) ** 2 for c in range(3)))
distance = radius / math.sin(math.radians(15.0))
el, az = math.radians(25.0), math.radians(30.0)
position = [center[0] + distance * math.cos(el) * math.sin(az), center[1] - distance * math.cos(el) * math.cos(az),
            center[2] + distance * math.sin(el)]
scene = {
    "file": path, "array": "Temp", "size": 160,
    "color_space": "Diverging",
    "rgb_points": [lo, 0.231, 0.299, 0.754, 0.5 * (lo + hi), 0.865, 0.865, 0.865, hi, 0.706, 0.016, 0.150],
    "opacity_points": [lo, 0.0, 0.5, 0.0, hi, 1.0, 0.5, 0.0],
    "unit_distance": 2.0,
    "camera_position": position, "camera_focal_point": center, "camera_view_up": [0.0, 0.0, 1.0],
    "camera_view_angle": 30.0,
}
scene_file = os.path.join(out, "scene.json")
with open(scene_file, "w") as f:
    json.dump(scene, f)
script = os.path.join(here, "HexahedralVolumeScene.py")


def run_scene(command, prefix, methods):
    env = dict(os.environ, PV_PLUGIN_PATH="")
    result = subprocess.run(command + [script, plugin, scene_file, prefix] + [str(m) for m in methods],
                            capture_output=True, text=True, env=env, timeout=900)
    report = None
    for line in result.stdout.splitlines():
        if line.startswith("SCENE "):
            report = json.loads(line[6:])
    errors = [l for l in (result.stdout + result.stderr).splitlines() if "ERR" in l or "Traceback" in l]
    if result.returncode != 0 or report is None or errors:
        print(result.stdout[-4000:], result.stderr[-4000:])
    return result.returncode, report, errors


# 1. Every method, serial.
methods = list(range(6))
rc, report, errors = run_scene([pvbatch, "--force-offscreen-rendering"], os.path.join(out, "serial-"), methods)
check(rc == 0 and report is not None, "pvbatch ran the scene (exit %d)" % rc)
check(not errors, "no errors from pvbatch (%d error lines)" % len(errors))
images = {}
for m in methods:
    file = os.path.join(out, "serial-%d.png" % m)
    if not os.path.exists(file):
        check(False, "method %d wrote no image" % m)
        continue
    images[m] = read_png(file)
    lit = int(np.count_nonzero(images[m].max(axis=1) > 8))
    check(lit > 0.05 * len(images[m]), "method %d: %d of %d pixels lit" % (m, lit, len(images[m])))

for m in methods[1:]:
    if m in images and 0 in images:
        check(float(np.max(np.abs(images[m] - images[0]))) > 0, "method %d renders differently from method 0" % m)

# 2. The VTK-only pipeline: vtkHexVolumeMapper in a VTK render window, same view.
prop = vtk.vtkVolumeProperty()
color = vtk.vtkColorTransferFunction()
color.SetColorSpaceToDiverging()
p = scene["rgb_points"]
for i in range(0, len(p), 4):
    color.AddRGBPoint(p[i], p[i + 1], p[i + 2], p[i + 3])
opacity = vtk.vtkPiecewiseFunction()
p = scene["opacity_points"]
for i in range(0, len(p), 4):
    opacity.AddPoint(p[i], p[i + 1], p[i + 2], p[i + 3])
prop.SetColor(color)
prop.SetScalarOpacity(opacity)
prop.SetScalarOpacityUnitDistance(scene["unit_distance"])
prop.SetInterpolationTypeToLinear()
mapper = hexvolume.vtkHexVolumeMapper()
mapper.SetInputData(grid)
mapper.SetScalarModeToUsePointFieldData()
mapper.SelectScalarArray("Temp")
volume = vtk.vtkVolume()
volume.SetMapper(mapper)
volume.SetProperty(prop)
renderer = vtk.vtkRenderer()
renderer.AddVolume(volume)
renderer.SetBackground(0, 0, 0)
camera = renderer.GetActiveCamera()
camera.SetPosition(position)
camera.SetFocalPoint(center)
camera.SetViewUp(0, 0, 1)
camera.SetViewAngle(scene["camera_view_angle"])
renderer.ResetCameraClippingRange()
window = vtk.vtkRenderWindow()
window.SetOffScreenRendering(1)
window.SetMultiSamples(0)
window.SetSize(scene["size"], scene["size"])
window.AddRenderer(renderer)
window.Render()
gl_errors = GLErrors.errors(window)
check(not gl_errors, "no OpenGL error after the VTK-only render (%s)" % (", ".join(gl_errors) or "none"))
grab = vtk.vtkWindowToImageFilter()
grab.SetInput(window)
grab.SetInputBufferTypeToRGB()
grab.ReadFrontBufferOff()
grab.Update()
writer = vtk.vtkPNGWriter()
writer.SetFileName(os.path.join(out, "vtk-0.png"))
writer.SetInputConnection(grab.GetOutputPort())
writer.Write()
vtk_image = vtk_to_numpy(grab.GetOutput().GetPointData().GetScalars()).astype(np.float64)[:, :3]
if 0 in images:
    e = rmse(images[0], vtk_image)
    check(e <= 2.0, "ParaView against the VTK-only pipeline: RMSE %.3f/255 (bound 2)" % e)
    if os.path.exists(baseline):
        e = rmse(images[0], read_png(baseline))
        check(e <= 2.0, "ParaView against the baseline: RMSE %.3f/255 (bound 2)" % e)
    else:
        shutil.copy(os.path.join(out, "serial-0.png"), os.path.join(out, os.path.basename(baseline)))
        check(False, "no baseline %s (candidate written to %s)" % (baseline, out))

# 3. Camera moves upload nothing.
if report:
    check(report["counters_before"] == report["counters_after"],
          "camera loop: uploads (geometry, scalars, transfer function) %s before, %s after"
          % (report["counters_before"], report["counters_after"]))
    check(report["lost_rays"] == 0, "no lost rays (%d)" % report["lost_rays"])

# 4. Two ranks.
mpirun = shutil.which("mpirun")
check(mpirun is not None, "mpirun found")
if mpirun and 0 in images:
    rc, report, errors = run_scene([mpirun, "--allow-run-as-root", "--oversubscribe", "-np", "2", pvbatch,
                                    "--force-offscreen-rendering"], os.path.join(out, "mpi-"), [0])
    check(rc == 0 and report is not None, "mpirun -np 2 pvbatch ran the scene (exit %d)" % rc)
    check(not errors, "no errors from the two ranks (%d error lines)" % len(errors))
    if report:
        check(0 < report["local_cells"] < report["total_cells"],
              "data split across ranks: rank 0 renders %d of %d cells" % (report["local_cells"], report["total_cells"]))
    file = os.path.join(out, "mpi-0.png")
    if os.path.exists(file):
        e = rmse(read_png(file), images[0])
        check(e <= 2.0, "two ranks against one: RMSE %.3f/255 (bound 2)" % e)
    else:
        check(False, "the two ranks wrote no image")

print("FAILED" if failures else "OK")
sys.exit(1 if failures else 0)
