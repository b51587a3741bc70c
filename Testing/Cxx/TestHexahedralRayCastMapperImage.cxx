// Regression images of the built-in mesh rendered by the GPU mapper, one per
// integration method (argument "quadrature" or "adaptive"), 128x128, compared with
// vtkRegressionTestImageThreshold against Testing/Data/Baseline.
#include "HexVolumeMapperTestUtilities.h"

#include "vtkRegressionTestImage.h"
#include "vtkRenderWindowInteractor.h"

#include <cstdlib>
#include <cstring>

int TestHexahedralRayCastMapperImage(int argc, char* argv[])
{
  bool adaptive = false;
  for (int i = 0; i < argc; ++i)
  {
    adaptive = adaptive || std::strcmp(argv[i], "adaptive") == 0;
  }
  vtkNew<vtkHexahedralTestMeshSource> source;
  hvtest::MapperScene scene(128, 128);
  hvtest::CoolToWarm(scene.Property, 0.0, 1.0, 0.08);
  scene.Mapper->SetInputConnection(source->GetOutputPort());
  if (adaptive)
  {
    scene.Mapper->SetIntegrationMethodToAdaptiveLinear();
  }
  else
  {
    scene.Mapper->SetIntegrationMethodToQuadrature();
    scene.Mapper->SetQuadratureOrder(4);
  }
  hvtest::SetCamera(scene.Camera(), { 1.8, -3.2, 2.4 }, { 0.0, 0.0, 0.25 }, { 0, 0, 1 }, 35.0, 1.0, 8.0);
  vtkNew<vtkRenderWindowInteractor> interactor;
  interactor->SetRenderWindow(scene.Window);
  scene.Window->Render();
  HV_CHECK(scene.Mapper->GetLastNumberOfLostRays() == 0, "lost rays");
  const int result = vtkRegressionTestImageThreshold(scene.Window, 0.05);
  if (result == vtkRegressionTester::DO_INTERACTOR)
  {
    interactor->Start();
  }
  return result == vtkRegressionTester::FAILED ? EXIT_FAILURE : EXIT_SUCCESS;
}
