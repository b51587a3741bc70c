#include "WindowDisplay.h"

#include "Messages.h"

#include "vtkRenderWindow.h"
#include "vtkRenderingOpenGLConfigure.h" // For VTK_USE_X

#if defined(VTK_USE_X) && defined(HEXVOLUME_HAVE_X11)
#include "vtkXOpenGLRenderWindow.h"

#include <X11/Xlib.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>
#endif

hexvolume::WindowDisplay::WindowDisplay(vtkRenderWindow* window)
  : Window(window)
{
#if defined(VTK_USE_X) && defined(HEXVOLUME_HAVE_X11)
  vtkXOpenGLRenderWindow* x = vtkXOpenGLRenderWindow::SafeDownCast(window);
  if (!x)
  {
    return;
  }
  const char* name = std::getenv("DISPLAY");
  if (!name || !*name)
  {
    throw RenderError("no X display to render with (DISPLAY is not set; run under xvfb-run, say)");
  }
  // The refusals seen come from a server resetting after its last client left: they
  // pass in well under a second. Tries 50 ms, 100 ms, ... apart, about 10 s in all.
  const int tries = 20;
  for (int i = 0; i < tries && !this->Display; ++i)
  {
    if (i > 0)
    {
      std::this_thread::sleep_for(std::chrono::milliseconds(50 * i));
    }
    this->Display = XOpenDisplay(nullptr);
  }
  if (!this->Display)
  {
    throw RenderError(
      "cannot connect to the X display '" + std::string(name) + "' (" + std::to_string(tries) + " tries)");
  }
  x->SetDisplayId(this->Display);
#endif
}

hexvolume::WindowDisplay::~WindowDisplay()
{
#if defined(VTK_USE_X) && defined(HEXVOLUME_HAVE_X11)
  if (this->Display)
  {
    // The window lets go of the display (its context, its X window) before it closes.
    this->Window->Finalize();
    vtkXOpenGLRenderWindow::SafeDownCast(this->Window)->SetDisplayId(static_cast<void*>(nullptr));
    XCloseDisplay(static_cast<::Display*>(this->Display));
  }
#endif
}
