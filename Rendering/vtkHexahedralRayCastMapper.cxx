#include "vtkHexahedralRayCastMapper.h"

#include "vtkDataArray.h"
#include "vtkHexVolumeNumerics.h"
#include "vtkHexVolumeRayCastPasses.h"
#include "vtkHexahedralMesh.h"
#include "vtkLinearizedTransferFunction.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderWindow.h" // For vtkHexVolumeRayCastPasses
#include "vtkShaderProgram.h"
#include "vtkUnstructuredGrid.h"
#include "vtk_glew.h"

#include "vtkHexahedralRayCastBoundaryFS.h"
#include "vtkHexahedralRayCastBoundaryGS.h"
#include "vtkHexahedralRayCastBoundaryVS.h"
#include "vtkHexahedralRayCastCommon.h"
#include "vtkHexahedralRayCastResolveCS.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace hvn = vtkHexVolumeNumerics;
using Passes = vtkHexVolumeRayCastPasses;

namespace
{
// The mesh's arrays (vtkHexahedralRayCastCommon.glsl), bound after the shared buffers
// in this order, each in as many storage blocks as it needs.
enum MeshArray
{
  PointsArray = 0,
  CellsArray,
  NeighborsArray,
  BoundaryArray,
  ScalarsArray
};

// A cell's facts, prepared at upload so that no step of the walk recomputes them: 4 bits
// in the top of each of its 8 point ids (bits 4k..4k+3 of the shader's Cell.Code are
// word k's). Word f < 6: face f's canonical order (first corner, reversed) and whether
// it has a repeated corner; words 6 and 7: orientation and collapse.
constexpr int kIdBits = 28;
constexpr uint32_t kIdMask = (1u << kIdBits) - 1u;
constexpr uint32_t kFaceReversed = 4u;        // in a face's 4 bits
constexpr uint32_t kFaceRepeatedCorner = 8u;  // in a face's 4 bits
constexpr uint32_t kInvertedBit = 1u << 24;   // of the code: left-handed ordering
constexpr uint32_t kDegenerateBit = 1u << 25; // no volume
constexpr uint32_t kCollapsedBit = 1u << 28;  // an edge collapsed
constexpr vtkIdType kMaxPoints = vtkIdType(kIdMask) + 1;

// The 32 bits of facts of a cell (its corner ids in vtkHexahedron order).
uint32_t CellCode(const vtkIdType ids[8], int orientation)
{
  uint32_t code = 0;
  for (int f = 0; f < 6; ++f)
  {
    vtkIdType face[4];
    for (int k = 0; k < 4; ++k)
    {
      face[k] = ids[hvn::kHexFaces[f][k]];
    }
    std::array<int, 4> order;
    bool reversed = false;
    vtkHexahedralMesh::CanonicalFace(face, order, reversed);
    const bool repeated = face[0] == face[1] || face[1] == face[2] || face[2] == face[3] || face[3] == face[0] ||
      face[0] == face[2] || face[1] == face[3];
    const uint32_t facts =
      static_cast<uint32_t>(order[0]) | (reversed ? kFaceReversed : 0u) | (repeated ? kFaceRepeatedCorner : 0u);
    code |= facts << (4 * f);
  }
  code |= orientation < 0 ? kInvertedBit : (orientation == 0 ? kDegenerateBit : 0u);
  code |= hvn::HasCollapsedEdge(ids) ? kCollapsedBit : 0u;
  return code;
}

std::string ExpandShader(const char* source)
{
  return Passes::ExpandShader(source, "//VTK::HexahedralRayCastCommon::Dec", vtkHexahedralRayCastCommon);
}

std::string HexLiteral(uint32_t value)
{
  std::ostringstream s;
  s << "0x" << std::hex << std::uppercase << value << "u";
  return s.str();
}

// The n-point Gauss-Legendre rule as GLSL float literals, comma-separated.
std::string RuleLiterals(const double* values, int n)
{
  std::ostringstream s;
  s.precision(9);
  for (int i = 0; i < n; ++i)
  {
    s << (i ? ", " : "") << std::showpoint << static_cast<float>(values[i]);
  }
  return s.str();
}
}

class vtkHexahedralRayCastMapper::Internals
{
public:
  vtkNew<vtkHexahedralMesh> Mesh;
  vtkIdType NumberOfBoundaryFaces = 0;
  vtkIdType NumberOfEmptyCells = 0; // under the current transfer function
  // The shader definitions of the last variant, remade only when it changes.
  std::string Definitions;
  int DefinedMethod = -1;
  int DefinedOrder = -1;
  unsigned long DefinedLayout = 0;
};

vtkStandardNewMacro(vtkHexahedralRayCastMapper);

vtkHexahedralRayCastMapper::vtkHexahedralRayCastMapper()
  : Impl(new Internals)
{
  this->SetShaderSources(ExpandShader(vtkHexahedralRayCastBoundaryVS), ExpandShader(vtkHexahedralRayCastBoundaryGS),
    ExpandShader(vtkHexahedralRayCastBoundaryFS), "", "", ExpandShader(vtkHexahedralRayCastResolveCS));
}

vtkHexahedralRayCastMapper::~vtkHexahedralRayCastMapper() = default;

vtkIdType vtkHexahedralRayCastMapper::GetNumberOfEmptyCells() const
{
  return this->Impl->NumberOfEmptyCells;
}

const double* vtkHexahedralRayCastMapper::GetMeshCenter() const
{
  return this->Impl->Mesh->GetCenter();
}

unsigned int vtkHexahedralRayCastMapper::GetBoundaryMode() const
{
  return GL_POINTS; // one point per boundary face, expanded by the geometry shader
}

long long vtkHexahedralRayCastMapper::GetNumberOfBoundaryVertices() const
{
  return this->Impl->NumberOfBoundaryFaces;
}

bool vtkHexahedralRayCastMapper::UploadGeometry(vtkUnstructuredGrid* grid)
{
  vtkHexahedralMesh* mesh = this->Impl->Mesh;
  if (!mesh->Build(grid))
  {
    return false;
  }
  if (mesh->GetNumberOfPoints() >= kMaxPoints)
  {
    vtkErrorMacro("Meshes of " << mesh->GetNumberOfPoints() << " points are not supported (at most " << kMaxPoints
                               << ").");
    return false;
  }
  const vtkIdType numCells = mesh->GetNumberOfCells();
  const std::vector<double>& points = mesh->GetPoints();
  const std::vector<vtkIdType>& cellPoints = mesh->GetCellPoints();
  const std::vector<vtkIdType>& neighbors = mesh->GetFaceNeighbors();
  const std::vector<signed char>& orientation = mesh->GetOrientation();
  std::vector<float> pointData(points.begin(), points.end());
  std::vector<uint32_t> cellData(cellPoints.size());
  for (size_t i = 0; i < cellPoints.size(); ++i)
  {
    cellData[i] = static_cast<uint32_t>(cellPoints[i]);
  }
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    const uint32_t code = CellCode(&cellPoints[8 * c], orientation[c]);
    for (int k = 0; k < 8; ++k)
    {
      cellData[8 * c + k] |= ((code >> (4 * k)) & 15u) << kIdBits;
    }
  }
  // Neighbour and the face by which it is entered; collapsed faces have neither.
  const std::vector<signed char>& neighborFaces = mesh->GetNeighborFaces();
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
  // The previous mesh's arrays (its scalars too) go first: they must not count against
  // the binding budget of this one, nor hold memory while it is uploaded.
  this->GetPasses().ReleaseMeshArrays();
  if (!this->UploadMeshArray(PointsArray, "points", pointData.data(), pointData.size() / 3, 3 * sizeof(float), true) ||
    !this->UploadMeshArray(CellsArray, "cells", cellData.data(), cellData.size() / 8, 8 * sizeof(uint32_t), true) ||
    !this->UploadMeshArray(NeighborsArray, "neighbours", neighborData.data(), neighborData.size() / 6,
      6 * sizeof(int32_t), true) ||
    !this->UploadMeshArray(BoundaryArray, "boundary faces", boundary.data(), boundary.size(), sizeof(uint32_t),
      false))
  {
    return false;
  }
  this->Impl->NumberOfBoundaryFaces = static_cast<vtkIdType>(boundary.size());
  this->NumberOfCells = numCells;
  return true;
}

bool vtkHexahedralRayCastMapper::UploadScalars(vtkDataArray* array, int association)
{
  vtkHexahedralMesh* mesh = this->Impl->Mesh;
  if (!mesh->SetScalars(array, association, this->ScalarComponent))
  {
    return false;
  }
  const double* range = mesh->GetScalarRange();
  this->SetScalarRange(range[0], range[1]);
  const std::vector<double>& scalars = mesh->GetScalars();
  std::vector<float> scalarData(scalars.size());
  std::transform(scalars.begin(), scalars.end(), scalarData.begin(), [this](double s) { return this->MapScalar(s); });
  return this->UploadMeshArray(
    ScalarsArray, "scalars", scalarData.data(), scalarData.size(), sizeof(float), true);
}

// Empty space: one bit per cell, set when the transfer function gives the cell's scalar
// range some extinction. The field of a trilinear cell stays within its corner values,
// so a cell without the bit contributes nothing, and the walk crosses it without
// building or integrating its segment. Recomputed when the transfer function or the
// scalars change (the base calls this after either).
void vtkHexahedralRayCastMapper::UploadTables(vtkLinearizedTransferFunction* transferFunction)
{
  vtkHexahedralMesh* mesh = this->Impl->Mesh;
  const std::vector<double>& scalars = mesh->GetScalars();
  const std::vector<vtkIdType>& cellPoints = mesh->GetCellPoints();
  const vtkIdType numCells = mesh->GetNumberOfCells();
  const bool cellScalars = mesh->GetCellScalars();
  // The GPU evaluates the field in float: a cell is given a little more range than its
  // corners, so that rounding cannot reach a node the bit did not look at.
  const double* range = mesh->GetScalarRange();
  const double pad = 1e-5 * std::max(range[1] - range[0], std::abs(range[0]) + std::abs(range[1]));
  std::vector<uint32_t> visible(static_cast<size_t>((numCells + 31) / 32), 0u);
  vtkIdType empty = 0;
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    for (int k = 0; k < (cellScalars ? 1 : 8); ++k)
    {
      const double s = scalars[static_cast<size_t>(cellScalars ? c : cellPoints[8 * c + k])];
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
    // Non-finite scalars keep the bit: the shader skips such cells itself.
    const bool finite = std::isfinite(lo) && std::isfinite(hi);
    if (!finite || transferFunction->HasExtinctionIn(lo - pad, hi + pad))
    {
      visible[static_cast<size_t>(c / 32)] |= 1u << (c % 32);
    }
    else
    {
      ++empty;
    }
  }
  this->Impl->NumberOfEmptyCells = empty;
  this->GetPasses().Upload(Passes::TableBinding, visible.data(), visible.size() * sizeof(uint32_t));
}

std::string vtkHexahedralRayCastMapper::GetShaderDefinitions()
{
  Internals& impl = *this->Impl;
  const unsigned long layout = this->GetMeshLayoutVersion();
  if (impl.DefinedMethod == this->IntegrationMethod && impl.DefinedOrder == this->QuadratureOrder &&
    impl.DefinedLayout == layout)
  {
    return impl.Definitions;
  }
  std::string d;
  d += this->MeshArrayDefinitions(PointsArray, "POINTS");
  d += this->MeshArrayDefinitions(CellsArray, "CELLS");
  d += this->MeshArrayDefinitions(NeighborsArray, "NEIGHBORS");
  d += this->MeshArrayDefinitions(BoundaryArray, "BOUNDARY");
  d += this->MeshArrayDefinitions(ScalarsArray, "SCALARS");
  d += Passes::Define("HV_VISIBLE_CELLS_BINDING", Passes::TableBinding);
  d += Passes::Define("HV_INVERTED_BIT", HexLiteral(kInvertedBit));
  d += Passes::Define("HV_DEGENERATE_BIT", HexLiteral(kDegenerateBit));
  d += Passes::Define("HV_COLLAPSED_BIT", HexLiteral(kCollapsedBit));
  d += Passes::Define("HV_FACE_REVERSED", HexLiteral(kFaceReversed));
  d += Passes::Define("HV_FACE_REPEATED_CORNER", HexLiteral(kFaceRepeatedCorner));
  d += Passes::Define("HV_ID_BITS", kIdBits);
  d += Passes::Define("HV_ID_MASK", HexLiteral(kIdMask));
  d += Passes::Define("HV_QUADRATURE", QUADRATURE);
  d += Passes::Define("HV_ADAPTIVE_LINEAR", ADAPTIVE_LINEAR);
  d += Passes::Define("HV_INTEGRATION_METHOD", this->IntegrationMethod);
  if (this->IntegrationMethod == QUADRATURE)
  {
    const hvn::GaussLegendreRule& rule = hvn::GetGaussLegendreRule(this->QuadratureOrder);
    d += Passes::Define("HV_QUADRATURE_ORDER", this->QuadratureOrder);
    d += Passes::Define("HV_QUADRATURE_NODES", RuleLiterals(rule.Nodes.data(), this->QuadratureOrder));
    d += Passes::Define("HV_QUADRATURE_WEIGHTS", RuleLiterals(rule.Weights.data(), this->QuadratureOrder));
  }
  impl.Definitions = d;
  impl.DefinedMethod = this->IntegrationMethod;
  impl.DefinedOrder = this->QuadratureOrder;
  impl.DefinedLayout = layout;
  return d;
}

void vtkHexahedralRayCastMapper::SetShaderParameters(vtkShaderProgram* program)
{
  program->SetUniformi("CellScalars", this->Impl->Mesh->GetCellScalars() ? 1 : 0);
  program->SetUniformf("PatchSlack", 1e-4f);
}

void vtkHexahedralRayCastMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "IntegrationMethod: " << (this->IntegrationMethod == QUADRATURE ? "Quadrature" : "AdaptiveLinear")
     << "\n";
  os << indent << "QuadratureOrder: " << this->QuadratureOrder << "\n";
}
