// hexvolume-render: reading a file in a child process. A corrupt file can crash a
// third-party reader (VTK's Exodus and NetCDF stack, found by fuzzing) before any check
// of ours sees the data; read in a child, such a crash costs the child, and the user
// gets the one-line error and exit status 2 like for any other bad file.

#ifndef hexvolume_render_IsolatedRead_h
#define hexvolume_render_IsolatedRead_h

#include "vtkSmartPointer.h"
#include "vtkUnstructuredGrid.h"

#include <functional>
#include <string>

class vtkHexVolumeRenderOutputWindow;

namespace hexvolume
{
/**
 * Run `read` (which throws InputError for a bad file) in a forked child and return
 * the grid it made, shipped back through a pipe in VTK's legacy binary format (exact:
 * every array, with its type, name and components). The child's InputError is thrown
 * again here, and the messages it recorded (warnings) are recorded in `messages`. A
 * child killed by a signal or ending without an answer is an InputError naming `path`.
 * Where there is no fork(), `read` runs in this process.
 */
vtkSmartPointer<vtkUnstructuredGrid> ReadInChildProcess(const std::string& path,
  const std::function<vtkSmartPointer<vtkUnstructuredGrid>()>& read,
  vtkHexVolumeRenderOutputWindow* messages);
}

#endif
