"""One scene in ParaView with the "Hexahedral Volume" representation (run by pvbatch,
serial or under mpirun; driven by TestHexahedralVolumeRepresentation.py).

Usage: pvbatch HexahedralVolumeScene.py PLUGIN SCENE.json OUTPUT_PREFIX METHOD...
Loads the plugin, opens the scene's file, shows it as "Hexahedral Volume" with the
scene's transfer function and camera, and for each METHOD (0..5, the HexVolumeMethod
values) saves OUTPUT_PREFIX<METHOD>.png. Then moves the camera in a loop and reports,
as one JSON line on stdout (prefix "SCENE "), the mapper's upload counters before and
after and the cells this rank's mapper received. Exits with status 1 on an OpenGL
error after any render (GLErrors.py)."""
import json
import os
import sys

from paraview.simple import *  # noqa: F401,F403

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))
import GLErrors  # noqa: E402

plugin, scene_file, prefix = sys.argv[1:4]
methods = [int(m) for m in sys.argv[4:]]
LoadPlugin(plugin, remote=False, ns=globals())
with open(scene_file) as f:
    scene = json.load(f)

reader = OpenDataFile(scene["file"])
if hasattr(reader, "PointVariables"):
    reader.PointVariables = [scene["array"]]
reader.UpdatePipeline()
view = CreateView("RenderView")
view.ViewSize = [scene["size"], scene["size"]]
view.OrientationAxesVisibility = 0
if hasattr(view, "UseColorPaletteForBackground"):
    view.UseColorPaletteForBackground = 0
view.Background = [0.0, 0.0, 0.0]
view.UseFXAA = 0

display = Show(reader, view)
display.SetRepresentationType("Hexahedral Volume")
lut = GetColorTransferFunction(scene["array"])
lut.AutomaticRescaleRangeMode = "Never"
lut.ColorSpace = scene["color_space"]
lut.RGBPoints = scene["rgb_points"]
lut.ScalarRangeInitialized = 1
pwf = GetOpacityTransferFunction(scene["array"])
pwf.Points = scene["opacity_points"]
pwf.ScalarRangeInitialized = 1
ColorBy(display, ("POINTS", scene["array"]))
display.LookupTable = lut
display.ScalarOpacityFunction = pwf
display.ScalarOpacityUnitDistance = scene["unit_distance"]

camera = view.GetActiveCamera()
camera.SetPosition(scene["camera_position"])
camera.SetFocalPoint(scene["camera_focal_point"])
camera.SetViewUp(scene["camera_view_up"])
camera.SetViewAngle(scene["camera_view_angle"])


def information(name):
    """An information property of the representation, read from the render server."""
    display.SMProxy.UpdatePropertyInformation()
    p = display.SMProxy.GetProperty(name)
    values = [p.GetElement(i) for i in range(p.GetNumberOfElements())]
    return values if len(values) > 1 else values[0]


for method in methods:
    display.HexVolumeMethod = method
    Render(view)
    GLErrors.check(view, "rendering method %d" % method)
    SaveScreenshot("%s%d.png" % (prefix, method), view, ImageResolution=[scene["size"], scene["size"]],
                   TransparentBackground=0)


def counters():
    return information("HexVolumeUploadCounts")


display.HexVolumeMethod = 0
Render(view)
before = counters()
for _ in range(6):
    camera.Azimuth(15.0)
    Render(view)
    GLErrors.check(view, "a camera move")
after = counters()
print("SCENE " + json.dumps({"counters_before": before, "counters_after": after,
                             "local_cells": information("HexVolumeRenderedCells"),
                             "total_cells": reader.GetDataInformation().GetNumberOfCells(),
                             "lost_rays": information("HexVolumeLostRays")}))
