#include "vtkHexVolumeImageComparison.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"

#include <cmath>
#include <limits>

vtkStandardNewMacro(vtkHexVolumeImageComparison);

vtkHexVolumeImageComparison::vtkHexVolumeImageComparison() = default;
vtkHexVolumeImageComparison::~vtkHexVolumeImageComparison() = default;

bool vtkHexVolumeImageComparison::Compare(vtkImageData* a, vtkImageData* b)
{
  this->RMSE = 0.0;
  this->MaximumAbsoluteError = 0.0;
  this->MaximumErrorPixel[0] = this->MaximumErrorPixel[1] = -1;
  this->NumberOfNonFinitePixelsA = this->NumberOfNonFinitePixelsB = 0;
  this->NumberOfComparedPixels = 0;
  this->Modified();
  if (!a || !b)
  {
    vtkErrorMacro("Compare: an image is missing.");
    return false;
  }
  int da[3], db[3];
  a->GetDimensions(da);
  b->GetDimensions(db);
  if (da[0] != db[0] || da[1] != db[1] || da[2] != db[2])
  {
    vtkErrorMacro("Compare: dimensions differ (" << da[0] << "x" << da[1] << "x" << da[2] << " and "
                                                 << db[0] << "x" << db[1] << "x" << db[2] << ").");
    return false;
  }
  vtkDataArray* sa = a->GetPointData()->GetScalars();
  vtkDataArray* sb = b->GetPointData()->GetScalars();
  if (!sa || !sb)
  {
    vtkErrorMacro("Compare: an image has no scalars.");
    return false;
  }
  int nc = std::min(sa->GetNumberOfComponents(), sb->GetNumberOfComponents());
  if (this->NumberOfComponents > 0)
  {
    if (this->NumberOfComponents > nc)
    {
      vtkErrorMacro("Compare: " << this->NumberOfComponents << " components requested, the images have "
                                << sa->GetNumberOfComponents() << " and " << sb->GetNumberOfComponents() << ".");
      return false;
    }
    nc = this->NumberOfComponents;
  }
  const vtkIdType n = sa->GetNumberOfTuples();
  double sum = 0.0;
  vtkIdType values = 0;
  for (vtkIdType p = 0; p < n; ++p)
  {
    bool finiteA = true, finiteB = true;
    for (int c = 0; c < nc; ++c)
    {
      finiteA = finiteA && std::isfinite(sa->GetComponent(p, c));
      finiteB = finiteB && std::isfinite(sb->GetComponent(p, c));
    }
    this->NumberOfNonFinitePixelsA += finiteA ? 0 : 1;
    this->NumberOfNonFinitePixelsB += finiteB ? 0 : 1;
    if (!finiteA || !finiteB)
    {
      continue;
    }
    ++this->NumberOfComparedPixels;
    for (int c = 0; c < nc; ++c)
    {
      const double diff = this->ScaleA * sa->GetComponent(p, c) - this->ScaleB * sb->GetComponent(p, c);
      sum += diff * diff;
      ++values;
      if (std::abs(diff) > this->MaximumAbsoluteError)
      {
        this->MaximumAbsoluteError = std::abs(diff);
        this->MaximumErrorPixel[0] = static_cast<int>(p % da[0]);
        this->MaximumErrorPixel[1] = static_cast<int>((p / da[0]) % da[1]);
      }
    }
  }
  this->RMSE = values > 0 ? std::sqrt(sum / values) : 0.0;
  return true;
}

double vtkHexVolumeImageComparison::GetPSNR() const
{
  return this->RMSE > 0.0 ? -20.0 * std::log10(this->RMSE) : std::numeric_limits<double>::infinity();
}

void vtkHexVolumeImageComparison::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ScaleA: " << this->ScaleA << "\n";
  os << indent << "ScaleB: " << this->ScaleB << "\n";
  os << indent << "NumberOfComponents: " << this->NumberOfComponents << "\n";
  os << indent << "RMSE: " << this->RMSE << "\n";
  os << indent << "MaximumAbsoluteError: " << this->MaximumAbsoluteError << "\n";
  os << indent << "NumberOfNonFinitePixelsA: " << this->NumberOfNonFinitePixelsA << "\n";
  os << indent << "NumberOfNonFinitePixelsB: " << this->NumberOfNonFinitePixelsB << "\n";
}
