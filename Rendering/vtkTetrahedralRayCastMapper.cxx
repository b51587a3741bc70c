#include "vtkTetrahedralRayCastMapper.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkControlPointTable.h"
#include "vtkDataArray.h"
#include "vtkHexVolumeNumerics.h"
#include "vtkHexVolumeRayCastPasses.h"
#include "vtkHexahedralMesh.h"
#include "vtkIdTypeArray.h"
#include "vtkLinearizedTransferFunction.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkPartialPreIntegrationTable.h"
#include "vtkPoints.h"
#include "vtkRenderer.h"
#include "vtkShaderProgram.h"
#include "vtkTetrahedralRayCastBoundaryFS.h"
#include "vtkTetrahedralRayCastBoundaryVS.h"
#include "vtkTetrahedralRayCastCommon.h"
#include "vtkTetrahedralRayCastResolveFS.h"
#include "vtkTimerLog.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtk_glew.h"

#include "vtkHexahedralRayCastResolveVS.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <string>
#include <vector>

namespace hvn = vtkHexVolumeNumerics;

namespace
{
// Shader storage binding points (vtkTetrahedralRayCastCommon.glsl).
enum Binding
{
  PlanesBinding = 0,
  NeighborsBinding,
  FieldBinding,
  ControlPointsBinding,
  TransferFunctionBinding,
  PsiBinding,
  BoundaryBinding
};

std::string ExpandShader(const char* source)
{
  return vtkHexVolumeRayCastPasses::ExpandShader(source, "//VTK::TetrahedralRayCastCommon::Dec", vtkTetrahedralRayCastCommon);
}

struct FaceKey
{
  std::array<vtkIdType, 3> Ids;
  vtkIdType TetFace; // tet * 4 + face
  bool operator<(const FaceKey& o) const { return this->Ids != o.Ids ? this->Ids < o.Ids : this->TetFace < o.TetFace; }
};
}

class vtkTetrahedralRayCastMapper::Internals
{
public:
  vtkNew<vtkLinearizedTransferFunction> TransferFunction;
  vtkNew<vtkControlPointTable> ControlPoints;
  vtkNew<vtkPartialPreIntegrationTable> Psi;
  vtkHexVolumeRayCastPasses Passes;
  vtkHexVolumeRayCastPasses::Shaders Shaders{ ExpandShader(vtkTetrahedralRayCastBoundaryVS), "",
    ExpandShader(vtkTetrahedralRayCastBoundaryFS), ExpandShader(vtkHexahedralRayCastResolveVS),
    ExpandShader(vtkTetrahedralRayCastResolveFS) };

  // The tetrahedra kept: point ids (positively ordered), positions relative to Center.
  std::vector<std::array<vtkIdType, 4>> Tets;
  std::vector<vtkIdType> CellIds; // input cell of each kept tetrahedron
  std::vector<double> Points;
  double Center[3] = { 0, 0, 0 };
  vtkIdType NumberOfBoundaryFaces = 0;

  vtkUnstructuredGrid* Grid = nullptr;
  vtkMTimeType GeometryTime = 0;
  vtkIdType GeometryCap = 0; // MaximumBufferSize the geometry was checked against
  vtkDataArray* Array = nullptr;
  vtkMTimeType ArrayTime = 0;
  int Association = -1;
  int Component = -2;
  vtkVolumeProperty* Property = nullptr;
  vtkMTimeType PropertyTime = 0;
  vtkMTimeType TransferFunctionUploadTime = 0;
  bool GeometryValid = false;
  bool ScalarsValid = false;
  bool PsiUploaded = false;

  void Invalidate()
  {
    this->GeometryValid = this->ScalarsValid = this->PsiUploaded = false;
    this->TransferFunctionUploadTime = 0;
  }
};

vtkStandardNewMacro(vtkTetrahedralRayCastMapper);

vtkTetrahedralRayCastMapper::vtkTetrahedralRayCastMapper()
  : Impl(new Internals)
{
}

vtkTetrahedralRayCastMapper::~vtkTetrahedralRayCastMapper()
{
  this->Impl->Passes.Release();
}

double vtkTetrahedralRayCastMapper::GetUploadedBytesPerCell() const
{
  return this->NumberOfTetrahedra > 0 ? double(this->UploadedBytes) / double(this->NumberOfTetrahedra) : 0.0;
}

double vtkTetrahedralRayCastMapper::GetUploadedBytesPerOriginalCell() const
{
  return this->NumberOfOriginalCells > 0 ? double(this->UploadedBytes) / double(this->NumberOfOriginalCells)
                                         : this->GetUploadedBytesPerCell();
}

void vtkTetrahedralRayCastMapper::ReleaseGraphicsResources(vtkWindow* window)
{
  if (!window || this->Impl->Passes.GetContext() == window)
  {
    this->Impl->Passes.Release();
    this->Impl->Invalidate();
  }
}

void vtkTetrahedralRayCastMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  const double start = vtkTimerLog::GetUniversalTime();
  Internals& impl = *this->Impl;
  std::string error;
  if (!impl.Passes.SetContext(ren, error))
  {
    impl.Invalidate();
    vtkErrorMacro(<< error);
    return;
  }
  if (!impl.Passes.HasBuffer(PlanesBinding))
  {
    impl.Invalidate();
  }
  auto* grid = vtkUnstructuredGrid::SafeDownCast(this->GetInput());
  vtkVolumeProperty* property = vol->GetProperty();
  if (!grid || grid->GetNumberOfCells() == 0 || !grid->GetPoints())
  {
    vtkErrorMacro("No input, or an empty one: the mapper needs a vtkUnstructuredGrid of tetrahedra.");
    return;
  }
  if (!property)
  {
    vtkErrorMacro("The volume has no property.");
    return;
  }

  // 1. Geometry: planes, neighbours, boundary faces, when the points or cells changed.
  const vtkMTimeType geometryTime = std::max(grid->GetPoints()->GetMTime(), grid->GetCells() ? grid->GetCells()->GetMTime() : 0);
  if (!impl.GeometryValid || impl.Grid != grid || impl.GeometryTime != geometryTime ||
    impl.GeometryCap != this->MaximumBufferSize)
  {
    impl.GeometryValid = impl.ScalarsValid = false;
    double bounds[6];
    grid->GetBounds(bounds);
    double size = 0.0;
    for (int c = 0; c < 3; ++c)
    {
      impl.Center[c] = 0.5 * (bounds[2 * c] + bounds[2 * c + 1]);
      size = std::max(size, bounds[2 * c + 1] - bounds[2 * c]);
    }
    vtkPoints* points = grid->GetPoints();
    impl.Points.resize(3 * static_cast<size_t>(grid->GetNumberOfPoints()));
    for (vtkIdType i = 0; i < grid->GetNumberOfPoints(); ++i)
    {
      double p[3];
      points->GetPoint(i, p);
      for (int c = 0; c < 3; ++c)
      {
        impl.Points[3 * i + c] = p[c] - impl.Center[c];
      }
    }
    auto position = [&impl](vtkIdType id) {
      return hvn::Vec3<double>(impl.Points[3 * id], impl.Points[3 * id + 1], impl.Points[3 * id + 2]);
    };
    impl.Tets.clear();
    impl.CellIds.clear();
    vtkIdType skipped = 0, flat = 0;
    vtkIdType npts;
    const vtkIdType* pts;
    for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
    {
      if (grid->GetCellType(c) != VTK_TETRA)
      {
        ++skipped;
        continue;
      }
      grid->GetCellPoints(c, npts, pts);
      std::array<vtkIdType, 4> t = { pts[0], pts[1], pts[2], pts[3] };
      const hvn::Vec3<double> p0 = position(t[0]);
      const double det = glm::dot(position(t[1]) - p0, glm::cross(position(t[2]) - p0, position(t[3]) - p0));
      if (!(std::abs(det) > 1e-14 * size * size * size))
      {
        ++flat;
        continue;
      }
      if (det < 0)
      {
        std::swap(t[1], t[2]);
      }
      impl.Tets.push_back(t);
      impl.CellIds.push_back(c);
    }
    if (skipped > 0)
    {
      vtkWarningMacro("Skipped " << skipped << " cells that are not tetrahedra (split hexahedra with "
                                               "vtkHexahedraToTetrahedra first).");
    }
    if (flat > 0)
    {
      vtkWarningMacro("Skipped " << flat << " tetrahedra of zero volume.");
    }
    if (impl.Tets.empty())
    {
      vtkErrorMacro("The input has no tetrahedron.");
      return;
    }
    const size_t numTets = impl.Tets.size();
    // Faces (opposite vertex f) and their neighbours, by sorting the faces' point ids.
    std::vector<FaceKey> keys(4 * numTets);
    for (size_t t = 0; t < numTets; ++t)
    {
      for (int f = 0; f < 4; ++f)
      {
        FaceKey& k = keys[4 * t + f];
        int n = 0;
        for (int v = 0; v < 4; ++v)
        {
          if (v != f)
          {
            k.Ids[n++] = impl.Tets[t][v];
          }
        }
        std::sort(k.Ids.begin(), k.Ids.end());
        k.TetFace = static_cast<vtkIdType>(4 * t + f);
      }
    }
    std::sort(keys.begin(), keys.end());
    std::vector<int32_t> neighbors(4 * numTets, -1);
    for (size_t i = 0; i < keys.size();)
    {
      size_t j = i + 1;
      while (j < keys.size() && keys[j].Ids == keys[i].Ids)
      {
        ++j;
      }
      if (j - i == 2)
      {
        neighbors[keys[i].TetFace] = static_cast<int32_t>(keys[i + 1].TetFace);
        neighbors[keys[i + 1].TetFace] = static_cast<int32_t>(keys[i].TetFace);
      }
      i = j;
    }
    // Face planes, outward: n . x + w = 0.
    std::vector<float> planes(16 * numTets);
    std::vector<float> boundary;
    for (size_t t = 0; t < numTets; ++t)
    {
      for (int f = 0; f < 4; ++f)
      {
        int v[3], n = 0;
        for (int k = 0; k < 4; ++k)
        {
          if (k != f)
          {
            v[n++] = k;
          }
        }
        const hvn::Vec3<double> a = position(impl.Tets[t][v[0]]), b = position(impl.Tets[t][v[1]]),
                                c = position(impl.Tets[t][v[2]]), opposite = position(impl.Tets[t][f]);
        hvn::Vec3<double> normal = glm::cross(b - a, c - a);
        if (glm::dot(normal, opposite - a) > 0)
        {
          normal = -normal;
        }
        const double w = -glm::dot(normal, a);
        float* plane = &planes[16 * t + 4 * f];
        plane[0] = static_cast<float>(normal.x);
        plane[1] = static_cast<float>(normal.y);
        plane[2] = static_cast<float>(normal.z);
        plane[3] = static_cast<float>(w);
        if (neighbors[4 * t + f] < 0)
        {
          const uint32_t id = static_cast<uint32_t>(4 * t + f);
          float idBits;
          std::memcpy(&idBits, &id, sizeof(id));
          boundary.push_back(idBits);
          for (const hvn::Vec3<double>& p : { a, b, c })
          {
            boundary.push_back(static_cast<float>(p.x));
            boundary.push_back(static_cast<float>(p.y));
            boundary.push_back(static_cast<float>(p.z));
          }
        }
      }
    }
    // The field (4 floats per tetrahedron) goes up with the scalars; planes are the largest.
    if (!impl.Passes.FitsStorageBlock(std::max(planes.size(), boundary.size()) * sizeof(float),
          this->MaximumBufferSize, static_cast<long long>(numTets), error))
    {
      vtkErrorMacro(<< error);
      return;
    }
    impl.Passes.Upload(PlanesBinding, planes.data(), planes.size() * sizeof(float));
    impl.Passes.Upload(NeighborsBinding, neighbors.data(), neighbors.size() * sizeof(int32_t));
    impl.Passes.Upload(BoundaryBinding, boundary.data(), boundary.size() * sizeof(float));
    impl.NumberOfBoundaryFaces = static_cast<vtkIdType>(boundary.size() / 10);
    this->NumberOfTetrahedra = static_cast<vtkIdType>(numTets);
    // Cells before tetrahedralisation, if the input says.
    this->NumberOfOriginalCells = 0;
    if (auto* original = vtkIdTypeArray::SafeDownCast(grid->GetCellData()->GetArray("OriginalCellId")))
    {
      std::set<vtkIdType> distinct;
      for (vtkIdType c : impl.CellIds)
      {
        distinct.insert(original->GetValue(c));
      }
      this->NumberOfOriginalCells = static_cast<vtkIdType>(distinct.size());
    }
    impl.Grid = grid;
    impl.GeometryTime = geometryTime;
    impl.GeometryCap = this->MaximumBufferSize;
    impl.GeometryValid = true;
    ++this->GeometryUploadCount;
  }

  // 2. Scalars, as the gradient form of each tetrahedron's linear field.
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
    const int nc = array->GetNumberOfComponents();
    if (this->ScalarComponent >= nc)
    {
      vtkErrorMacro("Component " << this->ScalarComponent << " of a " << nc << "-component array.");
      return;
    }
    auto value = [&](vtkIdType i) { return vtkHexahedralMesh::ScalarValue(array, i, this->ScalarComponent); };
    std::vector<float> field(4 * impl.Tets.size());
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (size_t t = 0; t < impl.Tets.size(); ++t)
    {
      float* g = &field[4 * t];
      if (cellFlag == 1)
      {
        const double s = value(impl.CellIds[t]);
        g[0] = g[1] = g[2] = 0.0f;
        g[3] = std::isfinite(s) ? static_cast<float>(s) : nan;
        continue;
      }
      // s(x) = grad . x + c from the four vertex values.
      const std::array<vtkIdType, 4>& v = impl.Tets[t];
      double s[4];
      hvn::Vec3<double> x[4];
      bool finite = true;
      for (int k = 0; k < 4; ++k)
      {
        s[k] = value(v[k]);
        finite = finite && std::isfinite(s[k]);
        x[k] = hvn::Vec3<double>(impl.Points[3 * v[k]], impl.Points[3 * v[k] + 1], impl.Points[3 * v[k] + 2]);
      }
      const hvn::Mat3<double> edges = glm::transpose(hvn::Mat3<double>(x[1] - x[0], x[2] - x[0], x[3] - x[0]));
      const hvn::Vec3<double> gradient =
        glm::inverse(edges) * hvn::Vec3<double>(s[1] - s[0], s[2] - s[0], s[3] - s[0]);
      const double c0 = s[0] - glm::dot(gradient, x[0]);
      g[0] = finite ? static_cast<float>(gradient.x) : nan;
      g[1] = finite ? static_cast<float>(gradient.y) : nan;
      g[2] = finite ? static_cast<float>(gradient.z) : nan;
      g[3] = finite ? static_cast<float>(c0) : nan;
    }
    impl.Passes.Upload(FieldBinding, field.data(), field.size() * sizeof(float));
    impl.Array = array;
    impl.ArrayTime = array->GetMTime();
    impl.Association = association;
    impl.Component = this->ScalarComponent;
    impl.ScalarsValid = true;
    ++this->ScalarUploadCount;
  }
  this->UploadedBytes = 0;
  for (int b : { PlanesBinding, NeighborsBinding, FieldBinding, BoundaryBinding })
  {
    this->UploadedBytes += static_cast<vtkIdType>(impl.Passes.GetBytes(b));
  }

  // 3. Transfer function, its control-point table, the psi table.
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
    const std::vector<float> nodes = impl.TransferFunction->GetShaderTable();
    impl.Passes.Upload(TransferFunctionBinding, nodes.data(), nodes.size() * sizeof(float));
    impl.ControlPoints->Build(impl.TransferFunction);
    const std::vector<float> table = impl.ControlPoints->GetFloatTable();
    impl.Passes.Upload(ControlPointsBinding, table.data(), table.size() * sizeof(float));
    impl.TransferFunctionUploadTime = impl.TransferFunction->GetMTime();
    ++this->TransferFunctionUploadCount;
  }
  if (!impl.PsiUploaded)
  {
    const size_t n = static_cast<size_t>(impl.Psi->GetSize());
    impl.Passes.Upload(PsiBinding, impl.Psi->GetTable(), n * n * sizeof(float));
    impl.PsiUploaded = true;
  }
  auto report = [&]() {
    const auto& counters = impl.Passes.GetCounters();
    this->LastNumberOfCrossings = counters[vtkHexVolumeRayCastPasses::Crossings];
    this->LastNumberOfLostRays = counters[vtkHexVolumeRayCastPasses::LostRays];
    this->LastNumberOfTruncatedPixels = counters[vtkHexVolumeRayCastPasses::TruncatedPixels];
    this->LastNumberOfCellSegments = counters[vtkHexVolumeRayCastPasses::CellSegments];
    this->LastRenderTime = vtkTimerLog::GetUniversalTime() - start;
  };
  if (impl.TransferFunction->IsTransparent())
  {
    impl.Passes.ClearCounters(); // nothing to draw, and the counters say so
    report();
    return;
  }

  // 4. The two passes.
  vtkHexVolumeRayCastPasses::Camera camera(ren, vol, impl.Center);
  const int maxSteps = static_cast<int>(std::min<vtkIdType>(4 * this->NumberOfTetrahedra + 64, 1 << 24));
  const float range[2] = { static_cast<float>(impl.ControlPoints->GetRange()[0]),
    static_cast<float>(impl.ControlPoints->GetRange()[1]) };
  auto setUniforms = [&](vtkShaderProgram* program) {
    camera.SetUniforms(program);
    program->SetUniformi("NumberOfNodes", impl.TransferFunction->GetNumberOfNodes());
    program->SetUniformi("PsiTableSize", impl.Psi->GetSize());
    program->SetUniformi("ControlPointTableSize", impl.ControlPoints->GetSize());
    program->SetUniform2f("ControlPointRange", range);
    program->SetUniformi("MaxSteps", maxSteps);
    program->SetUniformf("MinimumTransmittance", static_cast<float>(1.0 - this->EarlyRayTerminationOpacity));
    program->SetUniformf("CrossingTolerance", 2e-6f);
  };
  if (!impl.Passes.Render(ren, impl.Shaders, GL_TRIANGLES, 3 * impl.NumberOfBoundaryFaces, this->UseDepthBuffer,
        setUniforms, error))
  {
    vtkErrorMacro(<< error);
    return;
  }
  report();
}

void vtkTetrahedralRayCastMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "EarlyRayTerminationOpacity: " << this->EarlyRayTerminationOpacity << "\n";
  os << indent << "MaximumBufferSize: " << this->MaximumBufferSize << "\n";
  os << indent << "UseDepthBuffer: " << this->UseDepthBuffer << "\n";
  os << indent << "UploadedBytes: " << this->UploadedBytes << " (" << this->GetUploadedBytesPerCell()
     << " per tetrahedron, " << this->GetUploadedBytesPerOriginalCell() << " per original cell)\n";
}
