"""Run inside the ParaView GUI (paraview --dr --script=THIS, under Xvfb): load the
HexVolume plugin, show its test mesh as "Hexahedral Volume" in the GUI's render view,
write what happened to $HEXVOLUME_GUI_RESULT (the ctest wrapper,
TestPluginLoadGUI.cmake, checks that file) and quit the GUI."""
import os
import traceback

result = os.environ["HEXVOLUME_GUI_RESULT"]
try:
    from paraview.simple import *  # noqa: F401,F403

    LoadPlugin(os.environ["HEXVOLUME_PLUGIN"], remote=False, ns=globals())
    mesh = HexahedralTestMesh()  # noqa: F405
    display = Show(mesh)
    types = display.GetProperty("RepresentationTypesInfo").GetData()
    display.SetRepresentationType("Hexahedral Volume")
    ColorBy(display, ("POINTS", "Scalar"))
    Render()
    lines = ["representation types: " + ", ".join(types)]
    lines.append("OK" if "Hexahedral Volume" in types else "FAIL: Hexahedral Volume not offered")
except Exception:  # noqa: BLE001 (everything goes to the result file)
    lines = ["FAIL: " + traceback.format_exc()]
with open(result, "w") as f:
    f.write("\n".join(lines) + "\n")
# --script has no "exit when done"; the result is written, so leave at once.
os._exit(0)
