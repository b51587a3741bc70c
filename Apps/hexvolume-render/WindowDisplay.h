// hexvolume-render: the X connection of its render window.

#ifndef hexvolume_render_WindowDisplay_h
#define hexvolume_render_WindowDisplay_h

class vtkRenderWindow;

namespace hexvolume
{
/**
 * Opens the X display for `window` (where VTK draws through X) before VTK would, and
 * closes it after the window is finalised. VTK 9.2's vtkXOpenGLRenderWindow aborts the
 * process when XOpenDisplay fails, and an X server refuses connections while it resets
 * (Xvfb, unless started with -noreset, resets whenever its last client leaves: the
 * fuzz test saw the CLI killed by SIGABRT about once in a few hundred runs under
 * load): here a refusal is tried again for about 10 s, then is a RenderError naming
 * the display. Nothing is done for other windows.
 */
class WindowDisplay
{
public:
  explicit WindowDisplay(vtkRenderWindow* window);
  ~WindowDisplay();
  WindowDisplay(const WindowDisplay&) = delete;
  WindowDisplay& operator=(const WindowDisplay&) = delete;

private:
  vtkRenderWindow* Window;
  void* Display = nullptr;
};
}

#endif
