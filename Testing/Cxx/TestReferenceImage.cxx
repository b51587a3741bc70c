// Regression image of the reference renderer on the built-in mesh (CPU, so the
// image is the same on every machine), compared with vtkTesting against
// Testing/Data/Baseline/TestReferenceImage.png.
#include "HexVolumeTestUtilities.h"
#include "vtkHexahedralReferenceRenderer.h"
#include "vtkHexahedralTestMeshSource.h"
#include "vtkPremultipliedOverBackground.h"
#include "vtkTesting.h"

#include <cstdlib>

int TestReferenceImage(int argc, char* argv[])
{
  vtkNew<vtkHexahedralTestMeshSource> source;
  vtkNew<vtkColorTransferFunction> color;
  color->SetColorSpaceToDiverging();
  color->AddRGBPoint(0.0, 0.231, 0.299, 0.754);
  color->AddRGBPoint(0.5, 0.865, 0.865, 0.865);
  color->AddRGBPoint(1.0, 0.706, 0.016, 0.150);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0.0, 0.0);
  opacity->AddPoint(1.0, 1.0);
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(0.08);
  vtkNew<vtkCamera> camera;
  hvtest::SetCamera(camera, { 1.8, -3.2, 2.4 }, { 0.0, 0.0, 0.25 }, { 0, 0, 1 }, 35.0, 1.0, 8.0);

  vtkNew<vtkHexahedralReferenceRenderer> renderer;
  renderer->SetInputConnection(source->GetOutputPort());
  renderer->SetVolumeProperty(property);
  renderer->SetCamera(camera);
  renderer->SetImageSize(128, 128);
  vtkNew<vtkPremultipliedOverBackground> over;
  over->SetInputConnection(renderer->GetOutputPort());
  over->SetBackground(0.0, 0.0, 0.0);
  over->Update();
  HV_CHECK(renderer->GetNumberOfUnclosedCrossings() == 0, "unclosed crossings");

  vtkNew<vtkTesting> testing;
  for (int i = 0; i < argc; ++i)
  {
    testing->AddArgument(argv[i]);
  }
  const int result = testing->RegressionTest(over, 0.05);
  return result == vtkTesting::PASSED ? EXIT_SUCCESS : EXIT_FAILURE;
}
