#include "vtkHexVolumeMapper.h"

#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkHexVolumeRayCastPasses.h"
#include "vtkHexahedraToTetrahedra.h"
#include "vtkHexahedralMesh.h"
#include "vtkHexahedralRayCastMapper.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderWindow.h" // For vtkHexVolumeRayCastPasses
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkRegularGridRayCastMapper.h"
#include "vtkResampleToImage.h"
#include "vtkTetrahedralRayCastMapper.h"
#include "vtkTimerLog.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

namespace
{
const char* const kMethodNames[] = { "quadrature", "adaptive", "tet5", "tet6", "regular-post", "regular-preint" };
}

class vtkHexVolumeMapper::Internals
{
public:
  vtkNew<vtkHexahedralRayCastMapper> Hexahedral;
  vtkNew<vtkHexahedraToTetrahedra> Split;
  vtkNew<vtkTetrahedralRayCastMapper> Tetrahedral;
  vtkNew<vtkResampleToImage> Resample;
  vtkNew<vtkRegularGridRayCastMapper> Regular;
  vtkIdType InputCells = 0;
  // The points last checked for NaN and Inf (the regular methods' resampling leaves
  // cells that use them out without a word).
  vtkMTimeType CheckedPointsTime = 0;
  vtkPoints* CheckedPoints = nullptr;
  // A multi-component array reduced to the one component (or the magnitude) the
  // hexahedral methods render, at the nodes, before resampling.
  vtkNew<vtkUnstructuredGrid> Reduced;
  vtkDataArray* ReducedFrom = nullptr;
  vtkMTimeType ReducedTime = 0;
  int ReducedComponent = -2;
};

vtkStandardNewMacro(vtkHexVolumeMapper);

vtkHexVolumeMapper::vtkHexVolumeMapper()
  : Impl(new Internals)
{
}

vtkHexVolumeMapper::~vtkHexVolumeMapper() = default;

const char* vtkHexVolumeMapper::GetMethodName(int method)
{
  return method >= QUADRATURE && method <= REGULAR_PREINTEGRATED ? kMethodNames[method] : nullptr;
}

int vtkHexVolumeMapper::GetMethodFromName(const char* name)
{
  for (int m = QUADRATURE; name && m <= REGULAR_PREINTEGRATED; ++m)
  {
    if (std::strcmp(name, kMethodNames[m]) == 0)
    {
      return m;
    }
  }
  return -1;
}

vtkHexahedralRayCastMapper* vtkHexVolumeMapper::GetHexahedralMapper()
{
  return this->Impl->Hexahedral;
}

vtkTetrahedralRayCastMapper* vtkHexVolumeMapper::GetTetrahedralMapper()
{
  return this->Impl->Tetrahedral;
}

vtkRegularGridRayCastMapper* vtkHexVolumeMapper::GetRegularGridMapper()
{
  return this->Impl->Regular;
}

vtkAbstractVolumeMapper* vtkHexVolumeMapper::GetActiveMapper()
{
  switch (this->Method)
  {
    case TETRAHEDRA_5:
    case TETRAHEDRA_6:
      return this->Impl->Tetrahedral;
    case REGULAR_POST:
    case REGULAR_PREINTEGRATED:
      return this->Impl->Regular;
    default:
      return this->Impl->Hexahedral;
  }
}

vtkIdType vtkHexVolumeMapper::GetLastNumberOfLostRays()
{
  switch (this->Method)
  {
    case TETRAHEDRA_5:
    case TETRAHEDRA_6:
      return this->Impl->Tetrahedral->GetLastNumberOfLostRays();
    case REGULAR_POST:
    case REGULAR_PREINTEGRATED:
      return 0; // a ray through a box cannot lose its way
    default:
      return this->Impl->Hexahedral->GetLastNumberOfLostRays();
  }
}

void vtkHexVolumeMapper::GetUploadCounts(int counts[3])
{
  switch (this->Method)
  {
    case TETRAHEDRA_5:
    case TETRAHEDRA_6:
    {
      vtkTetrahedralRayCastMapper* m = this->Impl->Tetrahedral;
      counts[0] = m->GetGeometryUploadCount();
      counts[1] = m->GetScalarUploadCount();
      counts[2] = m->GetTransferFunctionUploadCount();
      break;
    }
    case REGULAR_POST:
    case REGULAR_PREINTEGRATED:
      counts[0] = 0;
      counts[1] = this->Impl->Regular->GetScalarUploadCount();
      counts[2] = this->Impl->Regular->GetTransferFunctionUploadCount();
      break;
    default:
    {
      vtkHexahedralRayCastMapper* m = this->Impl->Hexahedral;
      counts[0] = m->GetGeometryUploadCount();
      counts[1] = m->GetScalarUploadCount();
      counts[2] = m->GetTransferFunctionUploadCount();
    }
  }
}

double vtkHexVolumeMapper::GetUploadedBytesPerCell()
{
  switch (this->Method)
  {
    case TETRAHEDRA_5:
    case TETRAHEDRA_6:
      return this->Impl->Tetrahedral->GetUploadedBytesPerOriginalCell();
    case REGULAR_POST:
    case REGULAR_PREINTEGRATED:
      return static_cast<double>(this->Impl->Regular->GetUploadedBytes()) /
        static_cast<double>(std::max<vtkIdType>(this->Impl->InputCells, 1));
    default:
      return this->Impl->Hexahedral->GetUploadedBytesPerCell();
  }
}

void vtkHexVolumeMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  const double start = vtkTimerLog::GetUniversalTime();
  Internals& impl = *this->Impl;
  auto* grid = vtkUnstructuredGrid::SafeDownCast(this->GetInput());
  if (!grid)
  {
    vtkErrorMacro("vtkHexVolumeMapper needs a vtkUnstructuredGrid input.");
    return;
  }
  impl.InputCells = grid->GetNumberOfCells();
  // The scalars chosen on this mapper, passed on to the mesh mappers as they are.
  auto selectScalars = [this](vtkAbstractVolumeMapper* mapper) {
    mapper->SetScalarMode(this->ScalarMode);
    if (this->ArrayAccessMode == VTK_GET_ARRAY_BY_NAME)
    {
      mapper->SelectScalarArray(this->ArrayName);
    }
    else
    {
      mapper->SelectScalarArray(this->ArrayId);
    }
  };

  vtkAbstractVolumeMapper* active = nullptr;
  if (this->Method == QUADRATURE || this->Method == ADAPTIVE_LINEAR)
  {
    vtkHexahedralRayCastMapper* m = impl.Hexahedral;
    m->SetInputData(grid);
    m->SetIntegrationMethod(this->Method == QUADRATURE ? vtkHexahedralRayCastMapper::QUADRATURE
                                                       : vtkHexahedralRayCastMapper::ADAPTIVE_LINEAR);
    m->SetQuadratureOrder(this->QuadratureOrder);
    m->SetEarlyRayTerminationOpacity(this->EarlyRayTerminationOpacity);
    m->SetMaximumBufferSize(this->MaximumBufferSize);
    m->SetScalarComponent(this->ScalarComponent);
    selectScalars(m);
    active = m;
  }
  else if (this->Method == TETRAHEDRA_5 || this->Method == TETRAHEDRA_6)
  {
    impl.Split->SetInputData(grid);
    impl.Split->SetSplitMode(
      this->Method == TETRAHEDRA_5 ? vtkHexahedraToTetrahedra::FIVE : vtkHexahedraToTetrahedra::SIX);
    impl.Split->Update();
    vtkTetrahedralRayCastMapper* m = impl.Tetrahedral;
    m->SetInputData(impl.Split->GetOutput());
    m->SetEarlyRayTerminationOpacity(this->EarlyRayTerminationOpacity);
    m->SetMaximumBufferSize(this->MaximumBufferSize);
    m->SetScalarComponent(this->ScalarComponent);
    selectScalars(m);
    active = m;
  }
  else
  {
    // The resampled grid holds point and cell arrays alike as point data, by name.
    int cellFlag = 0;
    vtkDataArray* array = vtkAbstractMapper::GetScalars(
      grid, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
    if (!array)
    {
      vtkErrorMacro(<< vtkHexVolumeRayCastPasses::NoScalarsMessage(this->ArrayAccessMode, this->ArrayName));
      return;
    }
    if (!array->GetName())
    {
      vtkErrorMacro("The regular-grid methods need a named scalar array (the selected one has no name).");
      return;
    }
    vtkPoints* points = grid->GetPoints();
    if (points && (points != impl.CheckedPoints || points->GetMTime() != impl.CheckedPointsTime))
    {
      impl.CheckedPoints = points;
      impl.CheckedPointsTime = points->GetMTime();
      vtkIdType nonFinite = 0;
      for (vtkIdType i = 0; i < points->GetNumberOfPoints(); ++i)
      {
        double p[3];
        points->GetPoint(i, p);
        nonFinite += std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]) ? 0 : 1;
      }
      if (nonFinite > 0)
      {
        vtkWarningMacro(<< nonFinite << " points have NaN or infinite coordinates; the resampling leaves"
                                        " the cells that use them out.");
      }
    }
    vtkDataObject* resampled = grid;
    std::string name = array->GetName();
    const int nc = array->GetNumberOfComponents();
    if (nc > 1)
    {
      if (this->ScalarComponent >= nc)
      {
        vtkErrorMacro("Component " << this->ScalarComponent << " of a " << nc << "-component array.");
        return;
      }
      name += this->ScalarComponent < 0 ? " (magnitude)" : " (component " + std::to_string(this->ScalarComponent) + ")";
      const vtkMTimeType time = std::max(grid->GetMTime(), array->GetMTime());
      if (impl.ReducedFrom != array || impl.ReducedTime != time || impl.ReducedComponent != this->ScalarComponent)
      {
        vtkNew<vtkDoubleArray> reduced;
        reduced->SetName(name.c_str());
        reduced->SetNumberOfTuples(array->GetNumberOfTuples());
        for (vtkIdType i = 0; i < array->GetNumberOfTuples(); ++i)
        {
          reduced->SetValue(i, vtkHexahedralMesh::ScalarValue(array, i, this->ScalarComponent));
        }
        impl.Reduced->ShallowCopy(grid);
        (cellFlag == 1 ? static_cast<vtkFieldData*>(impl.Reduced->GetCellData())
                       : static_cast<vtkFieldData*>(impl.Reduced->GetPointData()))
          ->AddArray(reduced);
        impl.ReducedFrom = array;
        impl.ReducedTime = time;
        impl.ReducedComponent = this->ScalarComponent;
      }
      resampled = impl.Reduced;
    }
    impl.Resample->SetInputDataObject(resampled);
    impl.Resample->SetSamplingDimensions(this->SampleDimensions);
    impl.Resample->Update();
    vtkRegularGridRayCastMapper* m = impl.Regular;
    m->SetInputData(impl.Resample->GetOutput());
    m->SetClassification(this->Method == REGULAR_POST ? vtkRegularGridRayCastMapper::POST
                                                      : vtkRegularGridRayCastMapper::PREINTEGRATED);
    const double* spacing = impl.Resample->GetOutput()->GetSpacing();
    const double h = std::min(spacing[0], std::min(spacing[1], spacing[2]));
    m->SetSampleDistance(this->SampleDistance > 0.0 ? this->SampleDistance
        : this->Method == REGULAR_POST            ? 0.5 * h
                                                  : h);
    m->SetEarlyRayTerminationOpacity(this->EarlyRayTerminationOpacity);
    m->SetScalarComponent(-1);
    m->SetScalarModeToUsePointFieldData();
    m->SelectScalarArray(name.c_str());
    active = m;
  }
  active->Render(ren, vol);
  this->LastRenderTime = vtkTimerLog::GetUniversalTime() - start;
}

void vtkHexVolumeMapper::ReleaseGraphicsResources(vtkWindow* window)
{
  this->Impl->Hexahedral->ReleaseGraphicsResources(window);
  this->Impl->Tetrahedral->ReleaseGraphicsResources(window);
  this->Impl->Regular->ReleaseGraphicsResources(window);
}

void vtkHexVolumeMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Method: " << kMethodNames[this->Method] << "\n";
  os << indent << "QuadratureOrder: " << this->QuadratureOrder << "\n";
  os << indent << "SampleDimensions: " << this->SampleDimensions[0] << " " << this->SampleDimensions[1] << " "
     << this->SampleDimensions[2] << "\n";
  os << indent << "SampleDistance: " << this->SampleDistance << "\n";
  os << indent << "EarlyRayTerminationOpacity: " << this->EarlyRayTerminationOpacity << "\n";
  os << indent << "MaximumBufferSize: " << this->MaximumBufferSize << "\n";
  os << indent << "ScalarComponent: " << this->ScalarComponent << "\n";
}
