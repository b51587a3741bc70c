// The image-comparison helper on images with known differences.
#include "HexVolumeTestUtilities.h"

#include <cmath>
#include <cstdlib>
#include <limits>

namespace
{
vtkSmartPointer<vtkImageData> Image(int type, double fill)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(10, 5, 1);
  image->AllocateScalars(type, 4);
  vtkDataArray* a = image->GetPointData()->GetScalars();
  for (vtkIdType i = 0; i < a->GetNumberOfValues(); ++i)
  {
    a->SetComponent(i / 4, i % 4, fill);
  }
  return image;
}
}

int TestImageComparison(int, char*[])
{
  vtkNew<vtkHexVolumeImageComparison> compare;
  vtkSmartPointer<vtkImageData> a = Image(VTK_FLOAT, 0.5);
  vtkSmartPointer<vtkImageData> b = Image(VTK_FLOAT, 0.5);
  HV_CHECK(compare->Compare(a, b) && compare->GetRMSE() == 0.0 && std::isinf(compare->GetPSNR()), "identical");
  // One value off by 0.2 among 200: RMSE = 0.2 / sqrt(200).
  b->GetPointData()->GetScalars()->SetComponent(13, 2, 0.7);
  HV_CHECK(compare->Compare(a, b), "compare");
  HV_CHECK(std::abs(compare->GetRMSE() - 0.2 / std::sqrt(200.0)) < 1e-7, "RMSE " << compare->GetRMSE());
  HV_CHECK(std::abs(compare->GetMaximumAbsoluteError() - 0.2) < 1e-7, "max " << compare->GetMaximumAbsoluteError());
  HV_CHECK(compare->GetMaximumErrorPixel()[0] == 3 && compare->GetMaximumErrorPixel()[1] == 1, "max pixel");
  // NaN and Inf pixels are counted, not compared.
  b->GetPointData()->GetScalars()->SetComponent(20, 0, std::numeric_limits<double>::quiet_NaN());
  b->GetPointData()->GetScalars()->SetComponent(21, 3, std::numeric_limits<double>::infinity());
  HV_CHECK(compare->Compare(a, b), "compare");
  HV_CHECK(compare->GetNumberOfNonFinitePixelsB() == 2 && compare->GetNumberOfComparedPixels() == 48,
    "non-finite " << compare->GetNumberOfNonFinitePixelsB());
  // 8-bit against float with a scale; 3 of 4 components.
  vtkSmartPointer<vtkImageData> c = Image(VTK_UNSIGNED_CHAR, 128);
  compare->SetScaleB(1.0 / 255.0);
  compare->SetNumberOfComponents(3);
  HV_CHECK(compare->Compare(a, c), "compare 8-bit");
  HV_CHECK(std::abs(compare->GetMaximumAbsoluteError() - std::abs(0.5 - 128.0 / 255.0)) < 1e-7, "8-bit max");
  // Mismatched sizes are refused.
  vtkSmartPointer<vtkImageData> d = vtkSmartPointer<vtkImageData>::New();
  d->SetDimensions(3, 3, 1);
  d->AllocateScalars(VTK_FLOAT, 4);
  HV_CHECK(!compare->Compare(a, d), "different sizes accepted");
  return EXIT_SUCCESS;
}
