// hexvolume-render: render a hexahedral mesh (or the built-in test mesh) to a PNG
// with one of HexVolume's methods, and report how long it took.
//
// Exit status: 0 on success, 2 on bad arguments or input (one line on stderr),
// 1 when rendering itself failed (an OpenGL error included: the image is written).

#include "Messages.h"
#include "Options.h"
#include "Output.h"
#include "Render.h"
#include "Scene.h"

#include "vtkLogger.h"
#include "vtkNew.h"

#include <iostream>

int main(int argc, char* argv[])
{
  vtkNew<vtkHexVolumeRenderOutputWindow> messages;
  vtkOutputWindow::SetInstance(messages);
  hexvolume::ReportLastErrorOnAbort();
  // VTK's logger would print every error again, in several lines.
  vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  try
  {
    hexvolume::Options options;
    switch (hexvolume::ParseOptions(argc, argv, options))
    {
      case hexvolume::Action::PrintHelp:
        hexvolume::PrintHelp(std::cout);
        return hexvolume::ExitSuccess;
      case hexvolume::Action::ListMethods:
        hexvolume::PrintMethodNames(std::cout);
        return hexvolume::ExitSuccess;
      case hexvolume::Action::Render:
        break;
    }
    hexvolume::Scene scene;
    hexvolume::BuildScene(options, messages, scene);
    // Held back until the input is known to be good, so that bad input is one line.
    messages->FlushWarnings();
    const hexvolume::RenderResult result = hexvolume::Render(scene, options, messages);
    hexvolume::WritePNG(result, options, messages);
    hexvolume::PrintReport(std::cout, result, scene, options);
    if (!result.GLErrors.empty())
    {
      // The image is written, but a renderer that raised an OpenGL error failed.
      hexvolume::PrintLine("OpenGL error: " + result.GLErrors);
      return hexvolume::ExitRenderFailed;
    }
    return hexvolume::ExitSuccess;
  }
  catch (const hexvolume::InputError& e)
  {
    hexvolume::PrintLine(e.what());
    return hexvolume::ExitBadInput;
  }
  catch (const hexvolume::RenderError& e)
  {
    hexvolume::PrintLine(e.what());
    return hexvolume::ExitRenderFailed;
  }
}
