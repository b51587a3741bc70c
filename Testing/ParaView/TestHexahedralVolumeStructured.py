"""pvbatch: a structured grid (../shared/data/bluntfin/bluntfin.vts) offers the
"Hexahedral Volume" representation, which renders all of its cells as hexahedra
(no tetrahedralisation) and shows the flow (non-background pixels).
Interaction: ParaView's interactive renders (the view allots 1/5 s for the frame) are
cast at a coarser pixel spacing and the still render after them at one ray per pixel;
with "Coarser While Interacting" off, interactive renders are full resolution too
(the HexVolumeImageSampleDistance information property). "Error Tolerance" reaches the
mapper: at 1/64 cells are marked curved (HexVolumeCurvedCells) and the image stays within
the tolerance + 2/255 of tolerance 0's; back at 0 none are. "Blend Mode" (ParaView's
entries and vtkVolumeMapper's values) and "Isosurfaces" reach the mapper and the volume
property. "Shade" (ParaView's, as its image volume representation has it) and the
display's Specular reach the volume property (the HexVolumeShade information property and
the representation's vtkVolumeProperty), and the shaded image differs from the unshaded
one. No render raises an OpenGL error (GLErrors.py)."""
import os
import sys
import tempfile
import time

from paraview.simple import *  # noqa: F401,F403
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))
import GLErrors  # noqa: E402

LoadPlugin(sys.argv[1], remote=False, ns=globals())
reader = XMLStructuredGridReader(  # noqa: F405
    FileName=[os.path.join(os.environ["HEXVOLUME_DATA_DIR"], "bluntfin", "bluntfin.vts")])
view = CreateView("RenderView")  # noqa: F405
view.ViewSize = [128, 128]
view.OrientationAxesVisibility = 0
if hasattr(view, "UseColorPaletteForBackground"):
    view.UseColorPaletteForBackground = 0
view.Background = [0.0, 0.0, 0.0]
display = Show(reader, view)  # noqa: F405
types = display.GetProperty("RepresentationTypesInfo").GetData()
if "Hexahedral Volume" not in types:
    print("FAIL: structured grids are not offered Hexahedral Volume:", types)
    sys.exit(1)
display.SetRepresentationType("Hexahedral Volume")
ColorBy(display, ("POINTS", "Density"))  # noqa: F405
Render(view)  # noqa: F405
GLErrors.check(view, "the first render")
display.SMProxy.UpdatePropertyInformation()
cells = display.SMProxy.GetProperty("HexVolumeRenderedCells").GetElement(0)


def screenshot():
    with tempfile.TemporaryDirectory() as tmp:
        SaveScreenshot(os.path.join(tmp, "shot.png"), view, ImageResolution=[128, 128])  # noqa: F405
        png = vtkPNGReader()
        png.SetFileName(os.path.join(tmp, "shot.png"))
        png.Update()
        return vtk_to_numpy(png.GetOutput().GetPointData().GetScalars()).astype(int)


image = screenshot()
lit = int((image[:, :3].max(axis=1) > 8).sum())
print("bluntfin.vts as Hexahedral Volume: %d cells rendered, %d of %d pixels lit" % (cells, lit, len(image)))
if cells != 39 * 31 * 31:
    print("FAIL: expected the 39 x 31 x 31 = 37479 hexahedra")
    sys.exit(1)
if lit < len(image) // 20:
    print("FAIL: nearly empty image")
    sys.exit(1)


def spacing():
    display.SMProxy.UpdatePropertyInformation()
    return display.SMProxy.GetProperty("HexVolumeImageSampleDistance").GetElement(0)


def interactive_render():
    view.GetActiveCamera().Azimuth(10.0)
    view.SMProxy.InteractiveRender()
    GLErrors.check(view, "an interactive render")


start = time.time()
Render(view)  # noqa: F405  (a frame that compiles no shader: the cost the spacing is chosen from)
still_seconds = time.time() - start
still = spacing()
interactive_render()
interactive = spacing()
Render(view)  # noqa: F405
after = spacing()
GLErrors.check(view, "the still renders")
display.HexVolumeAutoAdjustSampleDistances = 0
interactive_render()
off = spacing()
print("pixel spacing: still %d, interactive %d, still after it %d, interactive with the setting off %d; "
      "a still frame took %.3f s" % (still, interactive, after, off, still_seconds))
# ParaView allots an interactive frame at most 1/5 s: a still frame slower than that
# must be cast coarser when interacting (on a machine fast enough, it need not be).
coarser = interactive > 1 if still_seconds > 0.2 else interactive >= 1
if not (still == 1 and coarser and after == 1 and off == 1):
    print("FAIL: interactive renders should be coarser than still ones, and exact with the setting off")
    sys.exit(1)


def curved_cells():
    display.SMProxy.UpdatePropertyInformation()
    return display.SMProxy.GetProperty("HexVolumeCurvedCells").GetElement(0)


Render(view)  # noqa: F405
fixed = screenshot()
display.HexVolumeErrorTolerance = 1.0 / 64.0
Render(view)  # noqa: F405
controlled = screenshot()
marked = curved_cells()
display.HexVolumeErrorTolerance = 0.0
Render(view)  # noqa: F405
unmarked = curved_cells()
GLErrors.check(view, "the error-tolerance renders")
difference = int(abs(controlled[:, :3] - fixed[:, :3]).max())
print("error tolerance 1/64: %d curved cells, image within %d/255 of tolerance 0's; back at 0: %d curved cells"
      % (marked, difference, unmarked))
if not (marked > 0 and unmarked == 0 and difference <= 255.0 / 64.0 + 2.0):
    print("FAIL: the Error Tolerance property should mark curved cells, keep the image close, and unmark at 0")
    sys.exit(1)


# Blend Mode and Isosurfaces, as ParaView's image volume representation names them, reach
# the mapper and the volume property (the HexVolumeBlendMode and
# HexVolumeNumberOfIsosurfaces information properties; the modes' images are the
# hexahedral mapper's tests).
def blend_state():
    display.SMProxy.UpdatePropertyInformation()
    return (display.SMProxy.GetProperty("HexVolumeBlendMode").GetElement(0),
            display.SMProxy.GetProperty("HexVolumeNumberOfIsosurfaces").GetElement(0))


entries = display.GetProperty("BlendMode").Available
if entries != ["Composite", "MaximumIntensity", "MinimumIntensity", "AverageIntensity", "Additive", "Isosurface"]:
    print("FAIL: Blend Mode entries", entries)
    sys.exit(1)
states = [blend_state()]
display.BlendMode = "MaximumIntensity"
Render(view)  # noqa: F405
states.append(blend_state())
display.IsosurfaceValues = [0.5, 1.0, 1.5]
display.BlendMode = "Isosurface"
Render(view)  # noqa: F405
states.append(blend_state())
display.HexVolumeAverageIPScalarRange = [0.4, 1.2]
display.BlendMode = "AverageIntensity"
Render(view)  # noqa: F405
states.append(blend_state())
display.BlendMode = "Composite"
Render(view)  # noqa: F405
states.append(blend_state())
GLErrors.check(view, "the blend-mode renders")
print("blend modes (mode, iso-values) after Composite, MaximumIntensity, Isosurface, AverageIntensity, Composite:",
      states)
# Isosurfaces starts with one value (its domain's default, the middle of the range, as in
# ParaView's own volume representation).
if states != [(0, 1), (1, 1), (5, 3), (3, 3), (0, 3)]:
    print("FAIL: the Blend Mode and Isosurfaces properties should reach the mapper and the volume property")
    sys.exit(1)

# Shade, as ParaView's image volume representation has it, and the display's lighting
# coefficients (its SurfaceRepresentation's, shared with the volume subproxy as ParaView
# shares them with its image volume representation) reach the volume property.
def shade_state():
    display.SMProxy.UpdatePropertyInformation()
    return display.SMProxy.GetProperty("HexVolumeShade").GetElement(0)


names = display.ListProperties()
print("display lighting properties:", [n for n in names if n in ("Shade", "Ambient", "Diffuse", "Specular",
                                                                  "SpecularPower", "HexVolumeShade")])
missing = [n for n in ("Shade", "Ambient", "Diffuse", "Specular", "SpecularPower") if n not in names]
if missing:
    print("FAIL: the display lacks", missing)
    sys.exit(1)
# The representation itself (builtin session): the composite's active one, ours.
hexvolume = display.SMProxy.GetClientSideObject().GetActiveRepresentation()
if not hexvolume.IsA("vtkHexahedralVolumeRepresentation"):
    print("FAIL: the active representation is a", hexvolume.GetClassName())
    sys.exit(1)
if display.Shade != 0 or shade_state() != 0:
    print("FAIL: Shade should default to off: property %r, volume property %r" % (display.Shade, shade_state()))
    sys.exit(1)
Render(view)  # noqa: F405
unshaded = screenshot()
display.Shade = 1
display.Specular = 0.6
display.SpecularPower = 20.0
Render(view)  # noqa: F405
shaded = screenshot()
GLErrors.check(view, "the shaded render")
volume_property = hexvolume.GetActor().GetProperty()
print("Shade 1, Specular 0.6, SpecularPower 20 (display Ambient %g, Diffuse %g): HexVolumeShade %d; "
      "volume property Shade %d, Ambient %g, Diffuse %g, Specular %g, SpecularPower %g"
      % (display.Ambient, display.Diffuse, shade_state(), volume_property.GetShade(),
         volume_property.GetAmbient(), volume_property.GetDiffuse(), volume_property.GetSpecular(),
         volume_property.GetSpecularPower()))
if not (shade_state() == 1 and volume_property.GetShade() == 1 and volume_property.GetSpecular() == 0.6
        and volume_property.GetSpecularPower() == 20.0
        and volume_property.GetAmbient() == display.Ambient and volume_property.GetDiffuse() == display.Diffuse):
    print("FAIL: Shade and the display's Specular, SpecularPower, Ambient, Diffuse should reach the volume property")
    sys.exit(1)
# Measured 7.1/255 (llvmpipe, 128 x 128); the bound leaves a margin of more than 3x.
SHADING_BOUND = 2.0
shading_difference = float(abs(shaded[:, :3] - unshaded[:, :3]).mean())
print("shaded against unshaded: mean absolute difference %.3f/255 per channel" % shading_difference)
if not shading_difference > SHADING_BOUND:
    print("FAIL: the shaded image should differ from the unshaded one by more than %g/255" % SHADING_BOUND)
    sys.exit(1)
display.Shade = 0
Render(view)  # noqa: F405
if shade_state() != 0:
    print("FAIL: Shade 0 should turn shading off")
    sys.exit(1)
print("OK")
