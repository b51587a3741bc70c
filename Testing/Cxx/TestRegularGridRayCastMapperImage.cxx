// Regression images of the built-in mesh resampled onto a 48^3 grid (vtkResampleToImage,
// outside points masked) and rendered by vtkRegularGridRayCastMapper, "post" or
// "preint" classification, 128x128.
#include "HexVolumeMapperTestUtilities.h"

#include "vtkRegressionTestImage.h"
#include "vtkRegularGridRayCastMapper.h"
#include "vtkRenderWindowInteractor.h"
#include "vtkResampleToImage.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>

int TestRegularGridRayCastMapperImage(int argc, char* argv[])
{
  bool preintegrated = false;
  for (int i = 0; i < argc; ++i)
  {
    preintegrated = preintegrated || std::strcmp(argv[i], "preint") == 0;
  }
  vtkNew<vtkHexahedralTestMeshSource> source;
  vtkNew<vtkResampleToImage> resample;
  resample->SetInputConnection(source->GetOutputPort());
  resample->SetSamplingDimensions(48, 48, 48);
  vtkNew<vtkRegularGridRayCastMapper> mapper;
  mapper->SetInputConnection(resample->GetOutputPort());
  if (preintegrated)
  {
    // One step per (smallest) grid spacing: what pre-integration affords.
    resample->Update();
    const double* spacing = resample->GetOutput()->GetSpacing();
    mapper->SetClassificationToPreIntegrated();
    mapper->SetSampleDistance(std::min(spacing[0], std::min(spacing[1], spacing[2])));
  }
  else
  {
    mapper->SetClassificationToPost();
  }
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
  const int result = vtkRegressionTestImageThreshold(window, 0.05);
  if (result == vtkRegressionTester::DO_INTERACTOR)
  {
    interactor->Start();
  }
  return result == vtkRegressionTester::FAILED ? EXIT_FAILURE : EXIT_SUCCESS;
}
