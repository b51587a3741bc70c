// Regression images of the built-in mesh split into tetrahedra ("five" or "six" per
// hexahedron) and rendered by vtkTetrahedralRayCastMapper, 128x128.
#include "HexVolumeMapperTestUtilities.h"

#include "vtkHexahedraToTetrahedra.h"
#include "vtkRegressionTestImage.h"
#include "vtkRenderWindowInteractor.h"
#include "vtkTetrahedralRayCastMapper.h"

#include <cstdlib>
#include <cstring>

int TestTetrahedralRayCastMapperImage(int argc, char* argv[])
{
  bool five = false;
  for (int i = 0; i < argc; ++i)
  {
    five = five || std::strcmp(argv[i], "five") == 0;
  }
  vtkNew<vtkHexahedralTestMeshSource> source;
  vtkNew<vtkHexahedraToTetrahedra> split;
  split->SetInputConnection(source->GetOutputPort());
  split->SetSplitMode(five ? vtkHexahedraToTetrahedra::FIVE : vtkHexahedraToTetrahedra::SIX);
  vtkNew<vtkTetrahedralRayCastMapper> mapper;
  mapper->SetInputConnection(split->GetOutputPort());
  vtkNew<vtkVolumeProperty> property;
  hvtest::CoolToWarm(property, 0.0, 1.0, 0.08);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);
  vtkNew<vtkRenderer> renderer;
  renderer->AddVolume(volume);
  vtkNew<vtkRenderWindow> window;
  window->SetSize(128, 128);
  window->AddRenderer(renderer);
  hvtest::SetCamera(renderer->GetActiveCamera(), { 1.8, -3.2, 2.4 }, { 0.0, 0.0, 0.25 }, { 0, 0, 1 }, 35.0, 1.0, 8.0);
  vtkNew<vtkRenderWindowInteractor> interactor;
  interactor->SetRenderWindow(window);
  window->Render();
  HV_CHECK(mapper->GetLastNumberOfLostRays() == 0, "lost rays");
  const int result = vtkRegressionTestImageThreshold(window, 0.05);
  if (result == vtkRegressionTester::DO_INTERACTOR)
  {
    interactor->Start();
  }
  return result == vtkRegressionTester::FAILED ? EXIT_FAILURE : EXIT_SUCCESS;
}
