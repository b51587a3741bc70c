"""OpenGL errors after a render, for the ParaView tests (pvbatch, the GUI, and the
VTK-only comparison pipeline). VTK 9.2 has no Python call that reads glGetError, and
the mappers' own checks are compiled out of release builds, so the window's context is
made current and glGetError asked through libGL (the dispatching library VTK's
OpenGL2 module links: the call reaches the driver of the context made current)."""
import ctypes
import sys

_NAMES = {
    0x0500: "GL_INVALID_ENUM",
    0x0501: "GL_INVALID_VALUE",
    0x0502: "GL_INVALID_OPERATION",
    0x0503: "GL_STACK_OVERFLOW",
    0x0504: "GL_STACK_UNDERFLOW",
    0x0505: "GL_OUT_OF_MEMORY",
    0x0506: "GL_INVALID_FRAMEBUFFER_OPERATION",
    0x0507: "GL_CONTEXT_LOST",
}

_gl = ctypes.CDLL("libGL.so.1")
_gl.glGetError.restype = ctypes.c_uint
_gl.glGetError.argtypes = []


def errors(window):
    """The errors raised in `window`'s context since the last call, named."""
    window.MakeCurrent()
    found = []
    # A lost context reports forever; a few say enough.
    while len(found) < 8:
        code = _gl.glGetError()
        if code == 0:
            break
        found.append("%s (0x%04x)" % (_NAMES.get(code, "unknown"), code))
    return found


def window_of(view):
    """A render view's vtkRenderWindow (a paraview.simple view or its vtkSMViewProxy)."""
    proxy = getattr(view, "SMProxy", view)
    return proxy.GetRenderWindow()


def check(window_or_view, when):
    """Exit with status 1 and the errors' names if the render raised any."""
    window = window_or_view if hasattr(window_or_view, "MakeCurrent") else window_of(window_or_view)
    found = errors(window)
    if found:
        print("FAIL: OpenGL error after %s: %s" % (when, ", ".join(found)))
        sys.stdout.flush()
        sys.exit(1)
