// Render the built-in mesh with the reference renderer; exit 0 if the image is not empty.
#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkHexahedralReferenceRenderer.h"
#include "vtkHexahedralTestMeshSource.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkVolumeProperty.h"

#include <iostream>

int main()
{
  vtkNew<vtkHexahedralTestMeshSource> mesh;
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(0.0, 0.2, 0.3, 1.0);
  color->AddRGBPoint(1.0, 1.0, 0.3, 0.2);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0.0, 0.0);
  opacity->AddPoint(1.0, 1.0);
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(0.1);
  vtkNew<vtkCamera> camera;
  camera->SetPosition(1.8, -3.2, 2.4);
  camera->SetFocalPoint(0.0, 0.0, 0.25);
  camera->SetViewUp(0, 0, 1);
  camera->SetClippingRange(1, 8);
  vtkNew<vtkHexahedralReferenceRenderer> renderer;
  renderer->SetInputConnection(mesh->GetOutputPort());
  renderer->SetVolumeProperty(property);
  renderer->SetCamera(camera);
  renderer->SetImageSize(32, 32);
  renderer->Update();
  double range[2];
  renderer->GetOutput()->GetPointData()->GetScalars()->GetRange(range, 3);
  std::cout << "max alpha " << range[1] << "\n";
  return range[1] > 0.1 ? 0 : 1;
}
