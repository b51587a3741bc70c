#include "vtkTetrahedralRayCastMapper.h"

#include "vtkControlPointTable.h"
#include "vtkDataArray.h"
#include "vtkHexVolumeRayCastPasses.h"
#include "vtkHexahedralMesh.h"
#include "vtkLinearizedTransferFunction.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderWindow.h" // For vtkHexVolumeRayCastPasses
#include "vtkShaderProgram.h"
#include "vtkTetrahedralMesh.h"
#include "vtkUnstructuredGrid.h"
#include "vtk_glew.h"

#include "vtkHexahedralRayCastResolveVS.h"
#include "vtkTetrahedralRayCastBoundaryFS.h"
#include "vtkTetrahedralRayCastBoundaryVS.h"
#include "vtkTetrahedralRayCastCommon.h"
#include "vtkTetrahedralRayCastResolveFS.h"

#include <algorithm>
#include <string>
#include <vector>

using Passes = vtkHexVolumeRayCastPasses;

namespace
{
// The mesh's arrays (vtkTetrahedralRayCastCommon.glsl), bound after the shared buffers
// in this order, each in as many storage blocks as it needs: the tetrahedra and the
// boundary faces with the geometry, the points (with their scalars) and the cell
// scalars (cell data only) with the scalars.
enum MeshArray
{
  TetrahedraArray = 0,
  BoundaryArray,
  PointsArray,
  CellScalarsArray
};

std::string ExpandShader(const char* source)
{
  return Passes::ExpandShader(source, "//VTK::TetrahedralRayCastCommon::Dec", vtkTetrahedralRayCastCommon);
}
}

class vtkTetrahedralRayCastMapper::Internals
{
public:
  vtkNew<vtkTetrahedralMesh> Mesh;
  vtkNew<vtkControlPointTable> ControlPoints;
  bool CellScalars = false; // the uploaded scalars are cell data (CellScalarsArray)
};

vtkStandardNewMacro(vtkTetrahedralRayCastMapper);

vtkTetrahedralRayCastMapper::vtkTetrahedralRayCastMapper()
  : Impl(new Internals)
{
  this->SetShaderSources(ExpandShader(vtkTetrahedralRayCastBoundaryVS), "", ExpandShader(vtkTetrahedralRayCastBoundaryFS),
    ExpandShader(vtkHexahedralRayCastResolveVS), ExpandShader(vtkTetrahedralRayCastResolveFS));
}

vtkTetrahedralRayCastMapper::~vtkTetrahedralRayCastMapper() = default;

double vtkTetrahedralRayCastMapper::GetUploadedBytesPerOriginalCell() const
{
  const vtkIdType original = this->Impl->Mesh->GetNumberOfOriginalCells();
  return original > 0 ? double(this->UploadedBytes) / double(original) : this->GetUploadedBytesPerCell();
}

const double* vtkTetrahedralRayCastMapper::GetMeshCenter() const
{
  return this->Impl->Mesh->GetCenter();
}

unsigned int vtkTetrahedralRayCastMapper::GetBoundaryMode() const
{
  return GL_TRIANGLES;
}

long long vtkTetrahedralRayCastMapper::GetNumberOfBoundaryVertices() const
{
  return 3 * static_cast<long long>(this->Impl->Mesh->GetBoundaryFaces().size() / vtkTetrahedralMesh::kBoundaryWords);
}

bool vtkTetrahedralRayCastMapper::UploadGeometry(vtkUnstructuredGrid* grid)
{
  vtkTetrahedralMesh* mesh = this->Impl->Mesh;
  if (!mesh->Build(grid))
  {
    return false;
  }
  // The points go up with the scalars they carry. The previous mesh's arrays go first:
  // they must not count against this one's binding budget. The resolve does not read
  // the boundary faces, the boundary pass not the tetrahedra.
  const std::vector<uint32_t>& records = mesh->GetRecords();
  const std::vector<uint32_t>& boundary = mesh->GetBoundaryFaces();
  constexpr size_t recordWords = vtkTetrahedralMesh::kRecordWords;
  constexpr size_t boundaryWords = vtkTetrahedralMesh::kBoundaryWords;
  this->GetPasses().ReleaseMeshArrays();
  this->Impl->CellScalars = false;
  if (!this->UploadMeshArray(TetrahedraArray, "tetrahedra", records.data(), records.size() / recordWords,
        recordWords * sizeof(uint32_t), true, false) ||
    !this->UploadMeshArray(BoundaryArray, "boundary faces", boundary.data(), boundary.size() / boundaryWords,
      boundaryWords * sizeof(uint32_t), false, true))
  {
    return false;
  }
  this->GetPasses().SetMeshArrayTexture(TetrahedraArray, "TetrahedraTexture", GL_RGBA32UI, 4 * sizeof(uint32_t));
  this->NumberOfCells = mesh->GetNumberOfTetrahedra();
  return true;
}

// Per point its position and, with point data, its scalar relative to the range of the
// values used (s - origin) * scale, in one vec4: the resolve reads a corner's position
// and value together. Cell data: one value per tetrahedron, in an array of its own,
// and the points' fourth word unused.
bool vtkTetrahedralRayCastMapper::UploadScalars(vtkDataArray* array, int association)
{
  vtkTetrahedralMesh* mesh = this->Impl->Mesh;
  const int component = this->ScalarComponent;
  auto value = [array, component](vtkIdType i) { return vtkHexahedralMesh::ScalarValue(array, i, component); };
  const bool cellScalars = association == vtkDataObject::FIELD_ASSOCIATION_CELLS;
  double range[2];
  const std::vector<double> scalars = mesh->Scalars(cellScalars, value, range);
  this->SetScalarRange(range[0], range[1]);
  // Non-finite values come as NaN, and stay NaN through the map (transparent), where an
  // infinite one would not.
  auto mapped = [this](double s) { return this->MapScalar(s); };
  const std::vector<double>& points = mesh->GetPoints();
  const size_t numPoints = points.size() / 3;
  std::vector<float> pointData(4 * numPoints);
  for (size_t i = 0; i < numPoints; ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      pointData[4 * i + c] = static_cast<float>(points[3 * i + c]);
    }
    pointData[4 * i + 3] = cellScalars ? 0.0f : mapped(scalars[i]);
  }
  if (this->Impl->CellScalars && !cellScalars)
  {
    this->GetPasses().ReleaseMeshArray(CellScalarsArray);
  }
  this->Impl->CellScalars = false;
  if (!this->UploadMeshArray(PointsArray, "points", pointData.data(), numPoints, 4 * sizeof(float), true, true))
  {
    return false;
  }
  this->GetPasses().SetMeshArrayTexture(PointsArray, "PointsTexture", GL_RGBA32F, 4 * sizeof(float));
  if (!cellScalars)
  {
    return true;
  }
  std::vector<float> cellData(scalars.size());
  std::transform(scalars.begin(), scalars.end(), cellData.begin(), mapped);
  this->Impl->CellScalars = true;
  if (!this->UploadMeshArray(
        CellScalarsArray, "cell scalars", cellData.data(), cellData.size(), sizeof(float), true, false))
  {
    return false;
  }
  this->GetPasses().SetMeshArrayTexture(CellScalarsArray, "CellScalarsTexture", GL_R32F, sizeof(float));
  return true;
}

void vtkTetrahedralRayCastMapper::UploadTables(vtkLinearizedTransferFunction* transferFunction)
{
  vtkControlPointTable* table = this->Impl->ControlPoints;
  table->Build(transferFunction);
  const std::vector<float> values = table->GetFloatTable(this->GetScalarOrigin(), this->GetScalarScale());
  this->GetPasses().Upload(Passes::TableBinding, values.data(), values.size() * sizeof(float));
}

std::string vtkTetrahedralRayCastMapper::GetShaderDefinitions()
{
  std::string d;
  d += this->MeshArrayDefinitions(TetrahedraArray, "TETRAHEDRA");
  d += this->MeshArrayDefinitions(BoundaryArray, "BOUNDARY");
  d += this->MeshArrayDefinitions(PointsArray, "POINTS");
  d += this->MeshArrayDefinitions(CellScalarsArray, "CELL_SCALARS");
  d += Passes::Define("HV_CELL_SCALARS", this->Impl->CellScalars ? 1 : 0);
  d += Passes::Define("HV_TABLE_TEXTURES", this->GetPasses().TablesFitTextures() ? 1 : 0);
  d += Passes::Define("HV_NEGATIVE_BIT", std::to_string(vtkTetrahedralMesh::kNegativeBit) + "u");
  return d;
}

void vtkTetrahedralRayCastMapper::SetShaderParameters(vtkShaderProgram* program)
{
  vtkControlPointTable* table = this->Impl->ControlPoints;
  const float range[2] = { this->MapScalar(table->GetRange()[0]), this->MapScalar(table->GetRange()[1]) };
  program->SetUniformi("ControlPointTableSize", table->GetSize());
  program->SetUniform2f("ControlPointRange", range);
}

void vtkTetrahedralRayCastMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "UploadedBytesPerOriginalCell: " << this->GetUploadedBytesPerOriginalCell() << "\n";
}
