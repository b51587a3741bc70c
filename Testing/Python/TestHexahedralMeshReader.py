"""vtkHexahedralMeshReader reads every shared dataset with the cell counts that
../shared/data/SOURCES.md gives (XML files with appended data included: Debian 12's
patched expat breaks VTK 9.2's stock XML readers on those), and refuses the bad-input
corpus with an error."""
import os
import sys

import vtk  # noqa: F401
import hexvolume

data = os.environ["HEXVOLUME_DATA_DIR"]
bad = os.environ["HEXVOLUME_BAD_DATA_DIR"]


def fail(message):
    print("FAIL:", message)
    sys.exit(1)


expected = [
    (("bluntfin", "bluntfin.vts"), 37479, "Density"),
    (("disk_out_ref", "disk_out_ref.ex2"), 7472, "Temp"),
    (("disk_out_ref", "disk_out_ref.vtu"), 7472, "Temp"),
    (("office", "office.binary.vtk"), 7220, "scalars"),
    (("patch_antenna", "patch_antenna.vtu"), 3997, "ElectricField"),
    (("ironProt", "ironProt.vtk"), 67 ** 3, "scalars"),
]
for path, cells, array in expected:
    reader = hexvolume.vtkHexahedralMeshReader()
    reader.SetFileName(os.path.join(data, *path))
    reader.Update()
    grid = reader.GetOutput()
    print("%s: %d cells, %d points" % ("/".join(path), grid.GetNumberOfCells(), grid.GetNumberOfPoints()))
    if grid.GetNumberOfCells() != cells:
        fail("%s: %d cells, expected %d" % ("/".join(path), grid.GetNumberOfCells(), cells))
    if grid.GetPointData().GetArray(array) is None and grid.GetCellData().GetArray(array) is None:
        fail("%s: no array %s" % ("/".join(path), array))


# Bad input: the request fails (VTK prints the errors) and the output is empty.
# (unrenderable/ holds files that read fine and are refused by the renderers.)
for name in sorted(os.listdir(bad)) + ["does-not-exist.vtu"]:
    if name == "README.md" or os.path.isdir(os.path.join(bad, name)):
        continue
    reader = hexvolume.vtkHexahedralMeshReader()
    reader.SetFileName(os.path.join(bad, name))
    ok = reader.GetExecutive().Update()
    print("%s: request %s, %d cells" % (name, "succeeded" if ok else "failed", reader.GetOutput().GetNumberOfCells()))
    if ok or reader.GetOutput().GetNumberOfCells() != 0:
        fail("%s was accepted" % name)
print("OK")
