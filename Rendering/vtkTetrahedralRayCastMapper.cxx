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

#include <string>
#include <vector>

using Passes = vtkHexVolumeRayCastPasses;

namespace
{
// The mesh's arrays (vtkTetrahedralRayCastCommon.glsl), bound after the shared buffers
// in this order, each in as many storage blocks as it needs.
enum MeshArray
{
  PlanesArray = 0,
  NeighborsArray,
  BoundaryArray,
  FieldArray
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
  // The field (4 floats per tetrahedron) goes up with the scalars. The previous mesh's
  // arrays go first: they must not count against this one's binding budget.
  const std::vector<float>& planes = mesh->GetPlanes();
  const std::vector<int32_t>& neighbors = mesh->GetNeighbors();
  const std::vector<float>& boundary = mesh->GetBoundaryFaces();
  constexpr size_t boundaryWords = vtkTetrahedralMesh::kBoundaryWords;
  this->GetPasses().ReleaseMeshArrays();
  if (!this->UploadMeshArray(PlanesArray, "planes", planes.data(), planes.size() / 16, 16 * sizeof(float),
        true) ||
    !this->UploadMeshArray(NeighborsArray, "neighbours", neighbors.data(), neighbors.size() / 4,
      4 * sizeof(int32_t), true) ||
    !this->UploadMeshArray(BoundaryArray, "boundary faces", boundary.data(), boundary.size() / boundaryWords,
      boundaryWords * sizeof(float), false))
  {
    return false;
  }
  this->NumberOfCells = mesh->GetNumberOfTetrahedra();
  return true;
}

// The gradient form of each tetrahedron's field, relative to the range of the values
// used: s' = (s - origin) * scale = (g scale) . x + (c - origin) scale.
bool vtkTetrahedralRayCastMapper::UploadScalars(vtkDataArray* array, int association)
{
  const int component = this->ScalarComponent;
  auto value = [array, component](vtkIdType i) { return vtkHexahedralMesh::ScalarValue(array, i, component); };
  double range[2];
  const std::vector<double> field =
    this->Impl->Mesh->LinearField(association == vtkDataObject::FIELD_ASSOCIATION_CELLS, value, range);
  this->SetScalarRange(range[0], range[1]);
  const double origin = this->GetScalarOrigin(), scale = this->GetScalarScale();
  std::vector<float> mapped(field.size());
  for (size_t i = 0; i < field.size(); i += 4)
  {
    for (int k = 0; k < 3; ++k)
    {
      mapped[i + k] = static_cast<float>(field[i + k] * scale);
    }
    mapped[i + 3] = static_cast<float>((field[i + 3] - origin) * scale);
  }
  return this->UploadMeshArray(
    FieldArray, "field", mapped.data(), mapped.size() / 4, 4 * sizeof(float), true);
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
  d += this->MeshArrayDefinitions(PlanesArray, "PLANES");
  d += this->MeshArrayDefinitions(NeighborsArray, "NEIGHBORS");
  d += this->MeshArrayDefinitions(BoundaryArray, "BOUNDARY");
  d += this->MeshArrayDefinitions(FieldArray, "FIELD");
  d += Passes::Define("HV_BOUNDARY_WORDS", vtkTetrahedralMesh::kBoundaryWords);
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
