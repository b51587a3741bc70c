// The reference image does not depend on how the mesh is numbered: the same
// geometry with cells shuffled, point ids permuted and corner lists rotated, or
// written with left-handed ordering, renders the same to 1e-6.
#include "HexVolumeTestUtilities.h"
#include "vtkHexahedralReferenceRenderer.h"
#include "vtkHexahedralTestMeshSource.h"

#include <cstdlib>

namespace
{
vtkSmartPointer<vtkImageData> Render(vtkUnstructuredGrid* mesh, vtkVolumeProperty* property, vtkCamera* camera)
{
  vtkNew<vtkHexahedralReferenceRenderer> renderer;
  renderer->SetInputData(mesh);
  renderer->SetVolumeProperty(property);
  renderer->SetCamera(camera);
  renderer->SetImageSize(48, 48);
  renderer->Update();
  return renderer->GetOutput();
}

vtkSmartPointer<vtkUnstructuredGrid> Mesh(bool unstructured, bool inverted)
{
  vtkNew<vtkHexahedralTestMeshSource> source;
  source->SetResolution(3, 10, 3);
  source->SetPermutePoints(unstructured);
  source->SetShuffleCells(unstructured);
  source->SetRotateCells(unstructured);
  source->SetInvertOrdering(inverted);
  source->Update();
  return source->GetOutput();
}
}

int TestReferenceInvariance(int, char*[])
{
  vtkNew<vtkColorTransferFunction> color;
  color->SetColorSpaceToDiverging();
  color->AddRGBPoint(0.0, 0.231, 0.299, 0.754);
  color->AddRGBPoint(1.0, 0.706, 0.016, 0.150);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0.0, 0.0);
  opacity->AddPoint(0.45, 2.0);
  opacity->AddPoint(0.5, 0.2);
  opacity->AddPoint(1.0, 1.0);
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(0.3);
  vtkNew<vtkCamera> camera;
  hvtest::SetCamera(camera, { 1.5, -3.0, 2.0 }, { 0.0, 0.0, 0.25 }, { 0, 0, 1 }, 35.0, 0.5, 10.0);

  vtkSmartPointer<vtkImageData> structured = Render(Mesh(false, false), property, camera);
  vtkNew<vtkHexVolumeImageComparison> compare;
  for (bool inverted : { false, true })
  {
    vtkSmartPointer<vtkImageData> other = Render(Mesh(true, inverted), property, camera);
    HV_CHECK(compare->Compare(structured, other), "compare");
    std::cout << (inverted ? "left-handed" : "shuffled and permuted") << ": max difference "
              << compare->GetMaximumAbsoluteError() << "\n";
    HV_CHECK(compare->GetMaximumAbsoluteError() <= 1e-6,
      (inverted ? "left-handed" : "shuffled") << " mesh differs by " << compare->GetMaximumAbsoluteError());
    HV_CHECK(compare->GetNumberOfNonFinitePixelsB() == 0, "non-finite pixels");
  }
  // The image is not trivially empty.
  double range[2];
  structured->GetPointData()->GetScalars()->GetRange(range, 3);
  HV_CHECK(range[1] > 0.3, "alpha range " << range[0] << " " << range[1]);
  return EXIT_SUCCESS;
}
