"""pvbatch loads the HexVolume plugin with LoadPlugin and uses one of its proxies:
the built-in test mesh source, whose cell count and scalar range are checked."""
import sys

from paraview.simple import *  # noqa: F401,F403

plugin = sys.argv[1]
LoadPlugin(plugin, remote=False, ns=globals())
mesh = HexahedralTestMesh()  # noqa: F405 (defined by the plugin)
mesh.Resolution = [3, 8, 2]
mesh.UpdatePipeline()
info = mesh.GetDataInformation()
cells = info.GetNumberOfCells()
points = info.GetNumberOfPoints()
lo, hi = mesh.PointData["Scalar"].GetRange()
print("HexahedralTestMesh: %d cells, %d points, Scalar in [%.3f, %.3f]" % (cells, points, lo, hi))
if cells != 3 * 8 * 2 or points != 4 * 9 * 3:
    print("FAIL: expected 48 cells and 108 points")
    sys.exit(1)
if not (hi - lo > 0.3):
    print("FAIL: scalar range too small")
    sys.exit(1)
# The proxy's properties reach the VTK object: a box of a polynomial field.
mesh.Shape = "Box"
mesh.Field = "Polynomial"
mesh.FieldCoefficients = [2.0, 0, 0, 0, 0, 0, 0, 0]
mesh.UpdatePipeline()
lo, hi = mesh.PointData["Scalar"].GetRange()
if abs(lo - 2.0) > 1e-12 or abs(hi - 2.0) > 1e-12:
    print("FAIL: constant field range [%g, %g]" % (lo, hi))
    sys.exit(1)
print("OK")
