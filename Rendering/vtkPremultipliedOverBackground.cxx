#include "vtkPremultipliedOverBackground.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkUnsignedCharArray.h"

#include <algorithm>
#include <cmath>

vtkStandardNewMacro(vtkPremultipliedOverBackground);

vtkPremultipliedOverBackground::vtkPremultipliedOverBackground() = default;
vtkPremultipliedOverBackground::~vtkPremultipliedOverBackground() = default;

int vtkPremultipliedOverBackground::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkDataObject::SetPointDataActiveScalarInfo(outputVector->GetInformationObject(0), VTK_UNSIGNED_CHAR, 3);
  return 1;
}

int vtkPremultipliedOverBackground::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkImageData* input = vtkImageData::GetData(inputVector[0], 0);
  vtkImageData* output = vtkImageData::GetData(outputVector, 0);
  vtkDataArray* rgba = input ? input->GetPointData()->GetScalars() : nullptr;
  if (!rgba || rgba->GetNumberOfComponents() != 4)
  {
    vtkErrorMacro("The input needs 4-component (premultiplied RGBA) scalars.");
    return 0;
  }
  output->SetExtent(input->GetExtent());
  output->SetOrigin(input->GetOrigin());
  output->SetSpacing(input->GetSpacing());
  output->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  vtkUnsignedCharArray* rgb = vtkUnsignedCharArray::SafeDownCast(output->GetPointData()->GetScalars());
  rgb->SetName("RGB");
  for (vtkIdType p = 0; p < rgba->GetNumberOfTuples(); ++p)
  {
    const double alpha = rgba->GetComponent(p, 3);
    for (int c = 0; c < 3; ++c)
    {
      double v = rgba->GetComponent(p, c) + (1.0 - alpha) * this->Background[c];
      v = std::isfinite(v) ? std::min(std::max(v, 0.0), 1.0) : 0.0;
      rgb->SetValue(3 * p + c, static_cast<unsigned char>(std::lround(255.0 * v)));
    }
  }
  return 1;
}

void vtkPremultipliedOverBackground::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Background: " << this->Background[0] << " " << this->Background[1] << " "
     << this->Background[2] << "\n";
}
