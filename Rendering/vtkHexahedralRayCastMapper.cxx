#include "vtkHexahedralRayCastMapper.h"

#include "vtkCamera.h"
#include "vtkCellArray.h"
#include "vtkDataArray.h"
#include "vtkHexVolumeNumerics.h"
#include "vtkHexahedralMesh.h"
#include "vtkLinearizedTransferFunction.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkPartialPreIntegrationTable.h"
#include "vtkPoints.h"
#include "vtkRenderer.h"
#include "vtkShaderProgram.h"
#include "vtkSmartPointer.h"
#include "vtkTimerLog.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtk_glew.h"

#include "vtkHexVolumeRayCastPasses.h"
#include "vtkHexahedralRayCastBoundaryFS.h"
#include "vtkHexahedralRayCastBoundaryGS.h"
#include "vtkHexahedralRayCastBoundaryVS.h"
#include "vtkHexahedralRayCastCommon.h"
#include "vtkHexahedralRayCastResolveFS.h"
#include "vtkHexahedralRayCastResolveVS.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace hvn = vtkHexVolumeNumerics;

namespace
{
// Shader storage binding points of the mesh (vtkHexahedralRayCastCommon.glsl).
enum Binding
{
  PointsBinding = 0,
  CellsBinding,
  NeighborsBinding,
  ScalarsBinding,
  TransferFunctionBinding,
  PsiBinding,
  BoundaryBinding
};

constexpr uint32_t kInvertedBit = 0x80000000u;
constexpr uint32_t kDegenerateBit = 0x40000000u;
constexpr uint32_t kCollapsedBit = 0x80000000u; // on the second id: an edge collapsed
constexpr vtkIdType kMaxPoints = 0x40000000; // ids share 32 bits with the flags

std::string ExpandShader(const char* source)
{
  return vtkHexVolumeRayCastPasses::ExpandShader(source, "//VTK::HexahedralRayCastCommon::Dec", vtkHexahedralRayCastCommon);
}

}

class vtkHexahedralRayCastMapper::Internals
{
public:
  vtkNew<vtkHexahedralMesh> Mesh;
  vtkNew<vtkLinearizedTransferFunction> TransferFunction;
  vtkNew<vtkPartialPreIntegrationTable> Psi;

  // What the uploaded data was made from.
  vtkUnstructuredGrid* Grid = nullptr;
  vtkMTimeType GeometryTime = 0;
  vtkIdType GeometryCap = 0; // MaximumBufferSize the geometry was checked against
  vtkDataArray* Array = nullptr;
  vtkMTimeType ArrayTime = 0;
  int Association = -1;
  int Component = -2;
  vtkMTimeType PropertyTime = 0;
  vtkVolumeProperty* Property = nullptr;
  vtkMTimeType TransferFunctionUploadTime = 0;
  // Scalars reach the GPU as (s - ScalarOrigin) * ScalarScale, the nodes too.
  double ScalarOrigin = 0.0;
  double ScalarScale = 1.0;

  vtkHexVolumeRayCastPasses Passes;
  vtkIdType NumberOfBoundaryFaces = 0;
  bool GeometryValid = false;
  bool ScalarsValid = false;
  bool PsiUploaded = false;
  vtkHexVolumeRayCastPasses::Shaders Shaders{ ExpandShader(vtkHexahedralRayCastBoundaryVS),
    ExpandShader(vtkHexahedralRayCastBoundaryGS), ExpandShader(vtkHexahedralRayCastBoundaryFS),
    ExpandShader(vtkHexahedralRayCastResolveVS), ExpandShader(vtkHexahedralRayCastResolveFS) };

  void Release()
  {
    this->Passes.Release();
    this->GeometryValid = false;
    this->ScalarsValid = false;
    this->PsiUploaded = false;
    this->TransferFunctionUploadTime = 0;
  }
};

vtkStandardNewMacro(vtkHexahedralRayCastMapper);

vtkHexahedralRayCastMapper::vtkHexahedralRayCastMapper()
  : Impl(new Internals)
{
}

vtkHexahedralRayCastMapper::~vtkHexahedralRayCastMapper()
{
  this->Impl->Release();
}

double vtkHexahedralRayCastMapper::GetUploadedBytesPerCell() const
{
  return this->NumberOfCells > 0 ? double(this->UploadedBytes) / double(this->NumberOfCells) : 0.0;
}

void vtkHexahedralRayCastMapper::ReleaseGraphicsResources(vtkWindow* window)
{
  if (!window || this->Impl->Passes.GetContext() == window)
  {
    this->Impl->Release();
  }
}

void vtkHexahedralRayCastMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  const double start = vtkTimerLog::GetUniversalTime();
  Internals& impl = *this->Impl;
  std::string error;
  if (!impl.Passes.SetContext(ren, error))
  {
    impl.Release(); // a new context: everything is uploaded again
    vtkErrorMacro(<< error);
    return;
  }
  if (!impl.Passes.HasBuffer(CellsBinding))
  {
    impl.GeometryValid = impl.ScalarsValid = impl.PsiUploaded = false;
    impl.TransferFunctionUploadTime = 0;
  }

  auto* grid = vtkUnstructuredGrid::SafeDownCast(this->GetInput());
  vtkVolumeProperty* property = vol->GetProperty();
  if (!grid || grid->GetNumberOfCells() == 0)
  {
    vtkErrorMacro("No input, or an empty one: the mapper needs a vtkUnstructuredGrid of hexahedra.");
    return;
  }
  if (!property)
  {
    vtkErrorMacro("The volume has no property.");
    return;
  }

  // 1. Geometry and topology: only when the input's points or cells changed.
  const vtkMTimeType geometryTime = std::max(grid->GetPoints() ? grid->GetPoints()->GetMTime() : 0,
    grid->GetCells() ? grid->GetCells()->GetMTime() : 0);
  if (!impl.GeometryValid || impl.Grid != grid || impl.GeometryTime != geometryTime ||
    impl.GeometryCap != this->MaximumBufferSize)
  {
    impl.GeometryValid = false;
    impl.ScalarsValid = false;
    impl.Grid = nullptr;
    if (!impl.Mesh->Build(grid))
    {
      return;
    }
    if (impl.Mesh->GetNumberOfPoints() >= kMaxPoints)
    {
      vtkErrorMacro("Meshes of " << impl.Mesh->GetNumberOfPoints() << " points are not supported (at most "
                                 << kMaxPoints << ").");
      return;
    }
    const vtkIdType numCells = impl.Mesh->GetNumberOfCells();
    const std::vector<double>& points = impl.Mesh->GetPoints();
    const std::vector<vtkIdType>& cellPoints = impl.Mesh->GetCellPoints();
    const std::vector<vtkIdType>& neighbors = impl.Mesh->GetFaceNeighbors();
    const std::vector<signed char>& orientation = impl.Mesh->GetOrientation();
    std::vector<float> pointData(points.begin(), points.end());
    std::vector<uint32_t> cellData(cellPoints.size());
    for (size_t i = 0; i < cellPoints.size(); ++i)
    {
      cellData[i] = static_cast<uint32_t>(cellPoints[i]);
    }
    for (vtkIdType c = 0; c < numCells; ++c)
    {
      cellData[8 * c] |= orientation[c] < 0 ? kInvertedBit : (orientation[c] == 0 ? kDegenerateBit : 0u);
      cellData[8 * c + 1] |= hvn::HasCollapsedEdge(&cellPoints[8 * c]) ? kCollapsedBit : 0u;
    }
    // Neighbour and the face by which it is entered; collapsed faces have neither.
    const std::vector<signed char>& neighborFaces = impl.Mesh->GetNeighborFaces();
    std::vector<int32_t> neighborData(neighbors.size(), -1);
    std::vector<uint32_t> boundary;
    for (vtkIdType c = 0; c < numCells; ++c)
    {
      for (int f = 0; f < 6; ++f)
      {
        const vtkIdType n = neighbors[6 * c + f];
        if (n >= 0)
        {
          neighborData[6 * c + f] = static_cast<int32_t>(n << 3 | neighborFaces[6 * c + f]);
        }
        else if (n == -1 && orientation[c] != 0)
        {
          boundary.push_back(static_cast<uint32_t>(c << 3 | f));
        }
      }
    }
    const size_t largest =
      std::max(std::max(cellData.size(), neighborData.size()), std::max(pointData.size(), boundary.size())) * 4;
    if (!impl.Passes.FitsStorageBlock(largest, this->MaximumBufferSize, numCells, error))
    {
      vtkErrorMacro(<< error);
      return;
    }
    impl.Passes.Upload(PointsBinding, pointData.data(), pointData.size() * sizeof(float));
    impl.Passes.Upload(CellsBinding, cellData.data(), cellData.size() * sizeof(uint32_t));
    impl.Passes.Upload(NeighborsBinding, neighborData.data(), neighborData.size() * sizeof(int32_t));
    impl.Passes.Upload(BoundaryBinding, boundary.data(), boundary.size() * sizeof(uint32_t));
    impl.NumberOfBoundaryFaces = static_cast<vtkIdType>(boundary.size());
    impl.Grid = grid;
    impl.GeometryTime = geometryTime;
    impl.GeometryCap = this->MaximumBufferSize;
    impl.GeometryValid = true;
    this->NumberOfCells = numCells;
    ++this->GeometryUploadCount;
  }

  // 2. Scalars: only when the selected array (or its content) changed.
  int cellFlag = 0;
  vtkDataArray* array = vtkAbstractMapper::GetScalars(
    grid, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
  if (!array)
  {
    vtkErrorMacro(<< vtkHexVolumeRayCastPasses::NoScalarsMessage(this->ArrayAccessMode, this->ArrayName));
    return;
  }
  const int association =
    cellFlag == 1 ? vtkDataObject::FIELD_ASSOCIATION_CELLS : vtkDataObject::FIELD_ASSOCIATION_POINTS;
  if (!impl.ScalarsValid || impl.Array != array || impl.ArrayTime != array->GetMTime() ||
    impl.Association != association || impl.Component != this->ScalarComponent)
  {
    impl.ScalarsValid = false;
    if (!impl.Mesh->SetScalars(array, association, this->ScalarComponent))
    {
      return;
    }
    // Relative to the data range, in double, so that a narrow range far from zero
    // (width 1e-6 at 1) keeps its resolution in float; the nodes follow.
    const double* range = impl.Mesh->GetScalarRange();
    const double origin = range[0];
    const double scale = range[1] > range[0] ? 1.0 / (range[1] - range[0]) : 1.0;
    if (origin != impl.ScalarOrigin || scale != impl.ScalarScale)
    {
      impl.ScalarOrigin = origin;
      impl.ScalarScale = scale;
      impl.TransferFunctionUploadTime = 0;
    }
    const std::vector<double>& scalars = impl.Mesh->GetScalars();
    std::vector<float> scalarData(scalars.size());
    for (size_t i = 0; i < scalars.size(); ++i)
    {
      scalarData[i] = static_cast<float>((scalars[i] - origin) * scale);
    }
    impl.Passes.Upload(ScalarsBinding, scalarData.data(), scalarData.size() * sizeof(float));
    impl.Array = array;
    impl.ArrayTime = array->GetMTime();
    impl.Association = association;
    impl.Component = this->ScalarComponent;
    impl.ScalarsValid = true;
    ++this->ScalarUploadCount;
  }
  this->UploadedBytes = 0;
  for (int b : { PointsBinding, CellsBinding, NeighborsBinding, ScalarsBinding, BoundaryBinding })
  {
    this->UploadedBytes += static_cast<vtkIdType>(impl.Passes.GetBytes(b));
  }

  // 3. Transfer function: rebuilt when the property changed, uploaded when the table did.
  if (impl.Property != property || impl.PropertyTime != property->GetMTime())
  {
    if (!impl.TransferFunction->Build(property, 0))
    {
      return;
    }
    impl.Property = property;
    impl.PropertyTime = property->GetMTime();
  }
  if (impl.TransferFunctionUploadTime < impl.TransferFunction->GetMTime())
  {
    const std::vector<float> nodes = impl.TransferFunction->GetShaderTable(impl.ScalarOrigin, impl.ScalarScale);
    impl.Passes.Upload(TransferFunctionBinding, nodes.data(), nodes.size() * sizeof(float));
    impl.TransferFunctionUploadTime = impl.TransferFunction->GetMTime();
    ++this->TransferFunctionUploadCount;
  }
  if (!impl.PsiUploaded)
  {
    const size_t n = static_cast<size_t>(impl.Psi->GetSize());
    impl.Passes.Upload(PsiBinding, impl.Psi->GetTable(), n * n * sizeof(float));
    impl.PsiUploaded = true;
    ++this->PsiTableUploadCount;
  }
  auto report = [&]() {
    const auto& counters = impl.Passes.GetCounters();
    this->LastNumberOfCrossings = counters[vtkHexVolumeRayCastPasses::Crossings];
    this->LastNumberOfLostRays = counters[vtkHexVolumeRayCastPasses::LostRays];
    this->LastNumberOfTruncatedPixels = counters[vtkHexVolumeRayCastPasses::TruncatedPixels];
    this->LastNumberOfStepLimitHits = counters[vtkHexVolumeRayCastPasses::StepLimitHits];
    this->LastNumberOfCellSegments = counters[vtkHexVolumeRayCastPasses::CellSegments];
    this->LastRenderTime = vtkTimerLog::GetUniversalTime() - start;
  };
  if (impl.TransferFunction->IsTransparent())
  {
    impl.Passes.ClearCounters(); // nothing to draw, and the counters say so
    report();
    return;
  }

  // 4. Camera (in double, to the mesh centre) and integration settings for the shaders.
  vtkHexVolumeRayCastPasses::Camera camera(ren, vol, impl.Mesh->GetCenter());
  const hvn::GaussLegendreRule& rule = hvn::GetGaussLegendreRule(this->QuadratureOrder);
  float glNodes[16] = {}, glWeights[16] = {};
  for (int i = 0; i < this->QuadratureOrder; ++i)
  {
    glNodes[i] = static_cast<float>(rule.Nodes[i]);
    glWeights[i] = static_cast<float>(rule.Weights[i]);
  }
  const int maxSteps = static_cast<int>(std::min<vtkIdType>(8 * this->NumberOfCells + 64, 1 << 24));
  auto setUniforms = [&](vtkShaderProgram* program) {
    program->SetUniformi("NumberOfNodes", impl.TransferFunction->GetNumberOfNodes());
    program->SetUniformi("IntegrationMethod", this->IntegrationMethod);
    program->SetUniformi("QuadratureOrder", this->QuadratureOrder);
    program->SetUniform1fv("QuadratureNodes", 16, glNodes);
    program->SetUniform1fv("QuadratureWeights", 16, glWeights);
    program->SetUniformi("PsiTableSize", impl.Psi->GetSize());
    camera.SetUniforms(program);
    program->SetUniformi("CellScalars", impl.Mesh->GetCellScalars() ? 1 : 0);
    program->SetUniformi("MaxSteps", maxSteps);
    program->SetUniformf("PatchSlack", 1e-4f);
    program->SetUniformf("MinimumTransmittance", static_cast<float>(1.0 - this->EarlyRayTerminationOpacity));
    program->SetUniformf("CrossingTolerance", 2e-6f);
  };

  // 5. The two passes: boundary crossings per pixel, then walk and integrate.
  if (!impl.Passes.Render(ren, impl.Shaders, GL_POINTS, impl.NumberOfBoundaryFaces, this->UseDepthBuffer,
        setUniforms, error))
  {
    vtkErrorMacro(<< error);
    return;
  }
  report();
}

void vtkHexahedralRayCastMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "IntegrationMethod: " << (this->IntegrationMethod == QUADRATURE ? "Quadrature" : "AdaptiveLinear")
     << "\n";
  os << indent << "QuadratureOrder: " << this->QuadratureOrder << "\n";
  os << indent << "EarlyRayTerminationOpacity: " << this->EarlyRayTerminationOpacity << "\n";
  os << indent << "MaximumBufferSize: " << this->MaximumBufferSize << "\n";
  os << indent << "UseDepthBuffer: " << this->UseDepthBuffer << "\n";
  os << indent << "ScalarComponent: " << this->ScalarComponent << "\n";
  os << indent << "UploadedBytes: " << this->UploadedBytes << " (" << this->GetUploadedBytesPerCell()
     << " per cell)\n";
  os << indent << "GeometryUploadCount: " << this->GeometryUploadCount << "\n";
  os << indent << "ScalarUploadCount: " << this->ScalarUploadCount << "\n";
  os << indent << "TransferFunctionUploadCount: " << this->TransferFunctionUploadCount << "\n";
}
