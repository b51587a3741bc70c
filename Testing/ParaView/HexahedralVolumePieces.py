"""A mesh in four pieces as "Hexahedral Volume" (run by pvbatch, serial or under mpiexec;
driven by TestHexahedralVolumePieces.py).

Usage: pvbatch HexahedralVolumePieces.py PLUGIN OUTPUT_PREFIX USE_DATA_PARTITIONS
The source makes three slabs apart along x: hexahedra, then tetrahedra and wedges only
(the same cells split), then hexahedra again, with one analytic point field. Asked for
four pieces it hands piece 0 the first slab, piece 1 the slab without hexahedra, piece 2
nothing and piece 3 the last slab; asked for one piece, all three. Each rank prints
what its piece holds ("PIECE " + JSON). The view renders it with the quadrature method
and saves OUTPUT_PREFIX.png and OUTPUT_PREFIX.npy (the RGB pixels); rank 0 prints
"RESULT " + JSON with the cells its mapper received."""
import json
import sys

import numpy as np
from paraview.simple import *  # noqa: F401,F403
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

plugin, prefix, partitions = sys.argv[1], sys.argv[2], int(sys.argv[3])
LoadPlugin(plugin, remote=False, ns=globals())  # noqa: F405

SOURCE = r"""
import json
import math
from vtkmodules.vtkCommonCore import vtkPoints, vtkDoubleArray
from vtkmodules.vtkCommonDataModel import (vtkUnstructuredGrid, VTK_HEXAHEDRON, VTK_TETRA,
                                           VTK_WEDGE)
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as sddp

info = self.GetOutputInformation(0)
piece = info.Get(sddp.UPDATE_PIECE_NUMBER())
pieces = info.Get(sddp.UPDATE_NUMBER_OF_PIECES())
if pieces == 4:
    slabs = [[0], [1], [], [2]][piece]
else:
    slabs = [0, 1, 2] if piece == 0 else []
n = 6          # cells along each edge of a slab
gap = 0.15     # between the slabs: no shared faces, one order along x
points = vtkPoints()
points.SetDataTypeToDouble()
field = vtkDoubleArray()
field.SetName("Field")
grid = vtkUnstructuredGrid()


def tetrahedron(t):
    p = [points.GetPoint(i) for i in t]
    e = [[p[k][a] - p[0][a] for a in range(3)] for k in (1, 2, 3)]
    det = (e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) - e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0])
           + e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]))
    grid.InsertNextCell(VTK_TETRA, 4, t if det > 0 else [t[0], t[2], t[1], t[3]])


for slab in slabs:
    x0 = slab * (1.0 + gap)
    base = points.GetNumberOfPoints()
    for k in range(n + 1):
        for j in range(n + 1):
            for i in range(n + 1):
                x, y, z = x0 + i / n, j / n, k / n
                points.InsertNextPoint(x, y, z)
                field.InsertNextValue(0.5 + 0.5 * math.sin(3.0 * x) * math.cos(2.0 * y) + 0.3 * z)

    def pid(i, j, k):
        return base + (k * (n + 1) + j) * (n + 1) + i

    for k in range(n):
        for j in range(n):
            for i in range(n):
                c = [pid(i, j, k), pid(i + 1, j, k), pid(i + 1, j + 1, k), pid(i, j + 1, k),
                     pid(i, j, k + 1), pid(i + 1, j, k + 1), pid(i + 1, j + 1, k + 1), pid(i, j + 1, k + 1)]
                if slab != 1:
                    grid.InsertNextCell(VTK_HEXAHEDRON, 8, c)
                elif k < n // 2:
                    # Two wedges cut through the diagonals (0, 2) and (4, 6), VTK's order
                    # (the base triangle's normal points away from the top one).
                    grid.InsertNextCell(VTK_WEDGE, 6, [c[0], c[2], c[1], c[4], c[6], c[5]])
                    grid.InsertNextCell(VTK_WEDGE, 6, [c[0], c[3], c[2], c[4], c[7], c[6]])
                else:
                    # Six tetrahedra around the diagonal (0, 6): the same face diagonals
                    # in every cell and on the wedges below, so the slab is conforming.
                    for a, b in ((1, 2), (1, 5), (4, 5), (4, 7), (3, 7), (3, 2)):
                        tetrahedron([c[0], c[a], c[b], c[6]])
grid.SetPoints(points)
grid.GetPointData().AddArray(field)
grid.GetPointData().SetActiveScalars("Field")
types = {}
for c in range(grid.GetNumberOfCells()):
    name = {VTK_HEXAHEDRON: "hexahedron", VTK_TETRA: "tetrahedron", VTK_WEDGE: "wedge"}[grid.GetCellType(c)]
    types[name] = types.get(name, 0) + 1
print("PIECE " + json.dumps({"piece": piece, "pieces": pieces, "cells": grid.GetNumberOfCells(), "types": types}),
      flush=True)
self.GetOutput().ShallowCopy(grid)
"""
INFORMATION = r"""
from vtkmodules.vtkCommonExecutionModel import vtkAlgorithm
self.GetOutputInformation(0).Set(vtkAlgorithm.CAN_HANDLE_PIECE_REQUEST(), 1)
"""

mesh_source = ProgrammableSource(OutputDataSetType="vtkUnstructuredGrid", Script=SOURCE,  # noqa: F405
                            ScriptRequestInformation=INFORMATION)
image_size = 200
view = CreateView("RenderView")  # noqa: F405
view.ViewSize = [image_size, image_size]
view.OrientationAxesVisibility = 0
if hasattr(view, "UseColorPaletteForBackground"):
    view.UseColorPaletteForBackground = 0
view.Background = [0.0, 0.0, 0.0]
view.UseFXAA = 0
display = Show(mesh_source, view)  # noqa: F405
display.SetRepresentationType("Hexahedral Volume")
ColorBy(display, ("POINTS", "Field"))  # noqa: F405
lut = GetColorTransferFunction("Field")  # noqa: F405
lut.AutomaticRescaleRangeMode = "Never"
lut.ColorSpace = "RGB"
lut.RGBPoints = [-0.5, 0.1, 0.2, 0.9, 0.5, 0.9, 0.9, 0.2, 1.5, 0.9, 0.1, 0.1]
lut.ScalarRangeInitialized = 1
pwf = GetOpacityTransferFunction("Field")  # noqa: F405
pwf.Points = [-0.5, 0.0, 0.5, 0.0, 0.3, 0.6, 0.5, 0.0, 1.5, 0.1, 0.5, 0.0]
pwf.ScalarRangeInitialized = 1
display.LookupTable = lut
display.ScalarOpacityFunction = pwf
display.ScalarOpacityUnitDistance = 0.5
display.HexVolumeMethod = 0
# Every rank integrates its own piece: a ray stopped early in front would hide what a
# rank behind it adds, so early termination is off for the serial run to be comparable.
display.EarlyRayTerminationOpacity = 1.0
display.UseDataPartitions = partitions
# The slabs lie along x; rays cross all three, through the gaps, in one order.
camera = view.GetActiveCamera()
camera.SetFocalPoint(1.65, 0.5, 0.5)
camera.SetPosition(1.65 + 3.2, 0.5 - 4.6, 0.5 + 2.4)
camera.SetViewUp(0.0, 0.0, 1.0)
camera.SetViewAngle(30.0)
Render(view)  # noqa: F405
SaveScreenshot(prefix + ".png", view, ImageResolution=[image_size, image_size], TransparentBackground=0)  # noqa: F405
png = vtkPNGReader()
png.SetFileName(prefix + ".png")
png.Update()
np.save(prefix + ".npy", vtk_to_numpy(png.GetOutput().GetPointData().GetScalars())[:, :3])
display.SMProxy.UpdatePropertyInformation()
print("RESULT " + json.dumps({
    "rank0_cells": display.SMProxy.GetProperty("HexVolumeRenderedCells").GetElement(0),
    "total_cells": mesh_source.GetDataInformation().GetNumberOfCells(),
    "lost_rays": display.SMProxy.GetProperty("HexVolumeLostRays").GetElement(0)}), flush=True)
