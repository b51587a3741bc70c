"""Run inside the ParaView GUI (paraview --dr --script=THIS, under Xvfb): load the
HexVolume plugin, show its test mesh as "Hexahedral Volume" in the GUI's render view
with a fixed camera and transfer function, and check what the view drew:
1. the view's image (SaveScreenshot, 160x160) shows the volume where the mesh is: its
   lit (non-black) pixels and those of the same mesh shown as a flat white Surface in
   the same view agree on at least 97% of the pixels either lights, and the volume
   pixels are not one flat colour (the transfer function's colours vary over the mesh);
2. it is the image pvbatch renders of the same scene (the mesh saved as .vtu,
   HexahedralVolumeScene.py with the same JSON scene): RMSE at most 1/255, max 8/255.
What happened is written to $HEXVOLUME_GUI_RESULT (the ctest wrapper,
TestPluginLoadGUI.cmake, checks that file; "OK" on a line of its own when every check
passed) and the GUI quits. The images stay in $HEXVOLUME_GUI_OUTPUT. No render
raises an OpenGL error (GLErrors.py, asked after each)."""
import json
import os
import subprocess
import sys
import time
import traceback

result = os.environ["HEXVOLUME_GUI_RESULT"]
out = os.environ["HEXVOLUME_GUI_OUTPUT"]
lines = []
failures = []


def check(ok, message):
    lines.append(("ok:   " if ok else "FAIL: ") + message)
    if not ok:
        failures.append(message)


try:
    import math

    import numpy as np
    from paraview.simple import *  # noqa: F401,F403
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkIOImage import vtkPNGReader

    sys.path.insert(0, os.path.dirname(os.environ["HEXVOLUME_SCENE_SCRIPT"]))
    import GLErrors

    def check_gl(when):
        found = GLErrors.errors(GLErrors.window_of(view))
        check(not found, "no OpenGL error after %s (%s)" % (when, ", ".join(found) or "none"))

    def read_png(path):
        reader = vtkPNGReader()
        reader.SetFileName(path)
        reader.Update()
        image = reader.GetOutput()
        return vtk_to_numpy(image.GetPointData().GetScalars())[:, :3].astype(np.float64)

    os.makedirs(out, exist_ok=True)
    plugin = os.environ["HEXVOLUME_PLUGIN"]
    LoadPlugin(plugin, remote=False, ns=globals())
    mesh = HexahedralTestMesh()  # noqa: F405 (defined by the plugin)
    mesh.UpdatePipeline()
    lo, hi = mesh.PointData["Scalar"].GetRange()
    b = mesh.GetDataInformation().GetBounds()
    mesh_file = os.path.join(out, "mesh.vtu")
    SaveData(mesh_file, proxy=mesh)

    # The scene, as HexahedralVolumeScene.py reads it.
    center = [0.5 * (b[2 * c] + b[2 * c + 1]) for c in range(3)]
    radius = 0.5 * math.sqrt(sum((b[2 * c + 1] - b[2 * c]) ** 2 for c in range(3)))
    distance = radius / math.sin(math.radians(15.0))
    el, az = math.radians(25.0), math.radians(30.0)
    size = 160
    scene = {
        "file": mesh_file, "array": "Scalar", "size": size,
        "color_space": "Diverging",
        "rgb_points": [lo, 0.231, 0.299, 0.754, 0.5 * (lo + hi), 0.865, 0.865, 0.865, hi, 0.706, 0.016, 0.150],
        # Opacity nowhere zero: every ray through the mesh lights its pixel.
        "opacity_points": [lo, 0.4, 0.5, 0.0, hi, 1.0, 0.5, 0.0],
        "unit_distance": 0.1,
        "camera_position": [center[0] + distance * math.cos(el) * math.sin(az),
                            center[1] - distance * math.cos(el) * math.cos(az),
                            center[2] + distance * math.sin(el)],
        "camera_focal_point": center, "camera_view_up": [0.0, 0.0, 1.0], "camera_view_angle": 30.0,
    }
    scene_file = os.path.join(out, "scene.json")
    with open(scene_file, "w") as f:
        json.dump(scene, f)

    # The GUI's own render view, set up as HexahedralVolumeScene.py sets up pvbatch's.
    view = GetActiveViewOrCreate("RenderView")
    view.OrientationAxesVisibility = 0
    if hasattr(view, "UseColorPaletteForBackground"):
        view.UseColorPaletteForBackground = 0
    view.Background = [0.0, 0.0, 0.0]
    view.UseFXAA = 0
    display = Show(mesh, view)
    types = display.GetProperty("RepresentationTypesInfo").GetData()
    lines.append("representation types: " + ", ".join(types))
    check("Hexahedral Volume" in types, "the representation Hexahedral Volume is offered")
    display.SetRepresentationType("Hexahedral Volume")
    lut = GetColorTransferFunction("Scalar")
    lut.AutomaticRescaleRangeMode = "Never"
    lut.ColorSpace = scene["color_space"]
    lut.RGBPoints = scene["rgb_points"]
    lut.ScalarRangeInitialized = 1
    pwf = GetOpacityTransferFunction("Scalar")
    pwf.Points = scene["opacity_points"]
    pwf.ScalarRangeInitialized = 1
    ColorBy(display, ("POINTS", "Scalar"))
    display.LookupTable = lut
    display.ScalarOpacityFunction = pwf
    display.ScalarOpacityUnitDistance = scene["unit_distance"]
    camera = view.GetActiveCamera()
    camera.SetPosition(scene["camera_position"])
    camera.SetFocalPoint(scene["camera_focal_point"])
    camera.SetViewUp(scene["camera_view_up"])
    camera.SetViewAngle(scene["camera_view_angle"])
    Render(view)
    check_gl("the first render")
    volume_png = os.path.join(out, "gui-volume.png")
    SaveScreenshot(volume_png, view, ImageResolution=[size, size], TransparentBackground=0)

    # Interaction: the GUI's interactive renders are cast coarser when a still frame
    # costs more than the 1/5 s ParaView allots them, and the still render after them
    # at one ray per pixel (the HexVolumeImageSampleDistance information property).
    def spacing():
        display.SMProxy.UpdatePropertyInformation()
        return display.SMProxy.GetProperty("HexVolumeImageSampleDistance").GetElement(0)
    start = time.time()
    Render(view)
    still_seconds = time.time() - start
    still = spacing()
    view.SMProxy.InteractiveRender()
    interactive = spacing()
    Render(view)
    after = spacing()
    check_gl("the interactive and still renders")
    coarser = interactive > 1 if still_seconds > 0.2 else interactive >= 1
    check(still == 1 and coarser and after == 1,
          "pixel spacing: still %d, interactive %d, still after it %d (a still frame took %.3f s)"
          % (still, interactive, after, still_seconds))

    # The footprint of the mesh: the same view, the mesh as a flat white surface.
    display.SetRepresentationType("Surface")
    ColorBy(display, None)
    display.AmbientColor = [1.0, 1.0, 1.0]
    display.DiffuseColor = [1.0, 1.0, 1.0]
    display.Ambient = 1.0
    display.Diffuse = 0.0
    Render(view)
    check_gl("the surface render")
    surface_png = os.path.join(out, "gui-surface.png")
    SaveScreenshot(surface_png, view, ImageResolution=[size, size], TransparentBackground=0)

    volume = read_png(volume_png)
    surface = read_png(surface_png)
    lit = volume.max(axis=1) > 0
    footprint = surface.max(axis=1) > 127
    either = int(np.count_nonzero(lit | footprint))
    both = int(np.count_nonzero(lit & footprint))
    agreement = both / max(either, 1)
    check(int(np.count_nonzero(footprint)) > size * size // 10,
          "the surface footprint covers %d of %d pixels (more than a tenth)" % (np.count_nonzero(footprint), size * size))
    check(agreement >= 0.97,
          "the volume lights %d pixels, the surface %d, both %d: agreement %.4f (at least 0.97)"
          % (np.count_nonzero(lit), np.count_nonzero(footprint), both, agreement))
    spread = float(volume[lit].std(axis=0).max()) if np.any(lit) else 0.0
    check(spread > 10.0, "the volume's colours vary: largest channel deviation %.1f/255 (more than 10)" % spread)

    # The same scene rendered by pvbatch.
    env = dict(os.environ, PV_PLUGIN_PATH="")
    env.pop("HEXVOLUME_GUI_RESULT", None)
    prefix = os.path.join(out, "pvbatch-")
    run = subprocess.run([os.environ["HEXVOLUME_PVBATCH"], "--force-offscreen-rendering",
                          os.environ["HEXVOLUME_SCENE_SCRIPT"],
                          plugin, scene_file, prefix, "0"],
                         env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=240)
    check(run.returncode == 0 and os.path.exists(prefix + "0.png"),
          "pvbatch rendered the scene (exit %d)%s" % (run.returncode, "" if run.returncode == 0 else ":\n" + run.stdout))
    if os.path.exists(prefix + "0.png"):
        batch = read_png(prefix + "0.png")
        rmse = float(np.sqrt(np.mean((volume - batch) ** 2)))
        worst = float(np.abs(volume - batch).max())
        check(rmse <= 1.0 and worst <= 8.0,
              "the GUI's image against pvbatch's: RMSE %.3f/255 (at most 1), max %.0f/255 (at most 8)" % (rmse, worst))
    if not failures:
        lines.append("OK")
except Exception:  # noqa: BLE001 (everything goes to the result file)
    lines.append("FAIL: " + traceback.format_exc())
with open(result, "w") as f:
    f.write("\n".join(lines) + "\n")
# --script has no "exit when done"; the result is written, so leave at once.
os._exit(0)
