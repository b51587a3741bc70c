"""The reference renderer on the real datasets (../shared/data): finite pixels, no
lost cell crossings, a visible image, and the same image when the camera moves away
and back (the mesh is cached, the result does not depend on history)."""
import os
import sys

import vtk  # noqa: F401
import hexvolume
from vtkmodules.vtkRenderingCore import vtkCamera, vtkColorTransferFunction, vtkVolumeProperty
from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction

data = os.environ["HEXVOLUME_DATA_DIR"]


def fail(message):
    print("FAIL:", message)
    sys.exit(1)


def read(*path):
    reader = hexvolume.vtkHexahedralMeshReader()
    reader.SetFileName(os.path.join(data, *path))
    reader.Update()
    return reader.GetOutput()


cases = [("bluntfin", read("bluntfin", "bluntfin.vts"), "Density"),
         ("disk_out_ref", read("disk_out_ref", "disk_out_ref.vtu"), "Temp")]

compare = hexvolume.vtkHexVolumeImageComparison()
for name, grid, array in cases:
    lo, hi = grid.GetPointData().GetArray(array).GetRange()
    color = vtkColorTransferFunction()
    color.SetColorSpaceToDiverging()
    color.AddRGBPoint(lo, 0.231, 0.299, 0.754)
    color.AddRGBPoint(hi, 0.706, 0.016, 0.150)
    opacity = vtkPiecewiseFunction()
    opacity.AddPoint(lo, 0.0)
    opacity.AddPoint(hi, 1.0)
    prop = vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    b = grid.GetBounds()
    size = max(b[1] - b[0], b[3] - b[2], b[5] - b[4])
    prop.SetScalarOpacityUnitDistance(size / 20.0)
    camera = vtkCamera()
    center = [(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2]
    camera.SetFocalPoint(center)
    camera.SetPosition(center[0] + 1.2 * size, center[1] - 1.5 * size, center[2] + 1.0 * size)
    camera.SetViewUp(0, 0, 1)
    camera.SetViewAngle(40)
    camera.SetClippingRange(0.5 * size, 5 * size)
    renderer = hexvolume.vtkHexahedralReferenceRenderer()
    renderer.SetInputData(grid)
    renderer.SetInputArrayToProcess(0, 0, 0, 0, array)
    renderer.SetVolumeProperty(prop)
    renderer.SetCamera(camera)
    renderer.SetImageSize(48, 48)
    renderer.Update()
    first = vtk.vtkImageData()
    first.DeepCopy(renderer.GetOutput())
    alpha_max = first.GetPointData().GetScalars().GetRange(3)[1]
    print("%s: %d cells, %.2f s, %d field evaluations, %d unclosed crossings, max alpha %.3f" % (
        name, grid.GetNumberOfCells(), renderer.GetLastRenderTime(), renderer.GetNumberOfFieldEvaluations(),
        renderer.GetNumberOfUnclosedCrossings(), alpha_max))
    if renderer.GetNumberOfUnclosedCrossings() != 0:
        fail("%s: %d unclosed crossings" % (name, renderer.GetNumberOfUnclosedCrossings()))
    if alpha_max < 0.2:
        fail("%s: image nearly empty (max alpha %g)" % (name, alpha_max))
    # Move the camera away and back: the same image.
    camera.Azimuth(40)
    renderer.Update()
    camera.Azimuth(-40)
    renderer.Update()
    compare.Compare(first, renderer.GetOutput())
    if compare.GetNumberOfNonFinitePixelsA() or compare.GetNumberOfNonFinitePixelsB():
        fail("%s: non-finite pixels" % name)
    if compare.GetMaximumAbsoluteError() > 1e-6:
        fail("%s: camera round trip changed the image by %g" % (name, compare.GetMaximumAbsoluteError()))
print("OK")
