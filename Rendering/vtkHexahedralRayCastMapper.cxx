#include "vtkHexahedralRayCastMapper.h"

#include "vtkDataArray.h"
#include "vtkMatrix4x4.h"
#include "vtkRenderer.h"
#include "vtkVolume.h"
#include "vtkHexVolumeBlending.h"
#include "vtkHexVolumeNumerics.h"
#include "vtkHexVolumeRayCastPasses.h"
#include "vtkHexahedralMesh.h"
#include "vtkLinearizedTransferFunction.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderWindow.h" // For vtkHexVolumeRayCastPasses
#include "vtkShaderProgram.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeMapper.h" // For the blend modes
#include "vtkVolumeProperty.h"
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
  // The shader definitions of the last variant, remade only when it changes; where some
  // refinement can be deferred (the true path, quadrature's), those of the variant that
  // defers its rays to the full one (else empty).
  std::string Definitions;
  std::string DeferringDefinitions;
  int DefinedMethod = -1;
  int DefinedOrder = -1;
  bool DefinedErrorControl = false;
  bool DefinedTruePath = false;
  // Cells the walk must treat apart, compiled in only where the mesh has them (on
  // llvmpipe code costs every lane whether any lane runs it): collapsed edges (their
  // segments mapped back to the cell) and faces with a repeated corner (their entry
  // found again on the cell's own parametrisation).
  bool HasCollapsedCells = false;
  bool HasRepeatedCorners = false;
  bool DefinedCollapsedCells = false;
  bool DefinedRepeatedCorners = false;
  int DefinedCellScalars = -1; // the variant's: cell data, or point data
  int DefinedTableTextures = -1;
  int DefinedBlendMode = -1;
  bool DefinedShade = false;
  // ISOSURFACE_BLEND: the volume property's iso-values, ascending, without repeats.
  std::vector<double> IsoValues;
  // Shading (composite and isosurface blending, the property's Shade on): the material
  // and lights, normals and points to world.
  bool Shade = false;
  hvn::LightingModel<float> Lighting;
  glm::mat3 WorldNormalMatrix = glm::mat3(1.0f);
  glm::mat4 ModelToWorld = glm::mat4(1.0f);
  unsigned long DefinedLayout = 0;
  // Error control: the mesh's bounding box (centred), the transfer function's largest
  // ScalarSensitivity (mapped scalars), where the curved-cell bits start.
  double Bounds[6] = { 0, 0, 0, 0, 0, 0 };
  double CurvedSensitivity = 0.0;
  uint32_t CurvedCellsOffset = 0;
  vtkIdType NumberOfCurvedCells = 0;
};

namespace
{
// The share of the tolerance the integration may spend; an eighth goes to stopping
// rays early, the rest covers the psi table and float rounding (docs/error-control.md).
constexpr double kIntegrationShare = 0.75;
constexpr double kTerminationShare = 0.125;
// The resolve's uniform array of iso-values (kMaxIsoValues in vtkHexVolumeNumerics.glsl).
constexpr size_t kMaxIsoValues = 32;

// The ScalarSensitivity of each interval of the transfer function (per unit of the
// mapped scalar): how much a pixel can move per unit of scalar error and length. Steps
// (coincident nodes) and the constant ends have none here: a step's crossing is found
// exactly on the cubic.
struct IntervalSensitivities
{
  std::vector<double> Scalars; // the nodes' (mapped) scalars
  std::vector<double> Values;  // interval k, between nodes k and k + 1
  double Largest = 0.0;

  explicit IntervalSensitivities(const std::vector<float>& nodes)
  {
    const size_t n = nodes.size() / 5;
    for (size_t k = 0; k < n; ++k)
    {
      this->Scalars.push_back(double(nodes[5 * k]));
    }
    for (size_t k = 0; k + 1 < n; ++k)
    {
      const float* lo = &nodes[5 * k];
      const float* hi = &nodes[5 * (k + 1)];
      const double ds = double(hi[0]) - double(lo[0]);
      double value = 0.0;
      if (ds > 0.0)
      {
        hvn::IntervalLinear<double> f;
        f.TauSlope = (double(hi[1]) - double(lo[1])) / ds;
        f.KappaSlope = hvn::Vec3<double>(hi[2] - lo[2], hi[3] - lo[3], hi[4] - lo[4]) / ds;
        const double tauMax = std::max(std::max(double(lo[1]), double(hi[1])), 0.0);
        const double kappaMax = std::max({ double(lo[2]), double(lo[3]), double(lo[4]), double(hi[2]),
          double(hi[3]), double(hi[4]) });
        value = hvn::ScalarSensitivity(f, tauMax, kappaMax);
      }
      this->Values.push_back(value);
      this->Largest = std::max(this->Largest, value);
    }
  }

  /// The largest sensitivity of the intervals that scalars in [lo, hi] reach.
  double LargestIn(double lo, double hi) const
  {
    const auto first = std::upper_bound(this->Scalars.begin(), this->Scalars.end(), lo);
    const auto last = std::lower_bound(this->Scalars.begin(), this->Scalars.end(), hi);
    // Intervals k with s_k < hi and s_k+1 > lo: from (first - 1) to (last - 1).
    const ptrdiff_t k0 = std::max<ptrdiff_t>(first - this->Scalars.begin() - 1, 0);
    const ptrdiff_t k1 = std::min<ptrdiff_t>(last - this->Scalars.begin() - 1, ptrdiff_t(this->Values.size()) - 1);
    double largest = 0.0;
    for (ptrdiff_t k = k0; k <= k1; ++k)
    {
      largest = std::max(largest, this->Values[static_cast<size_t>(k)]);
    }
    return largest;
  }
};

// How far the field along a straight parametric path is from the field along the ray
// (docs/error-control.md, section 4), measured on the cell's longest chords, its four
// body diagonals and twelve face diagonals: the world midpoint of each is mapped back
// (Newton) and the field there compared with the field at the parametric midpoint. A
// straight path's deviation is largest about its middle and grows with the square of
// its length, so the longest chords give the largest. Deviation: twice the largest,
// for the cubic part of the deviation and chords off the diagonals; Curvature: twice
// the largest over the chord's squared world length, so that a segment of world length
// L through the cell is taken to deviate by about Curvature L^2 (the shader's test
// before it maps anything back). Both 0 for a parallelepiped, infinite where Newton
// cannot tell.
struct StraightPath
{
  double Deviation = 0.0;
  double Curvature = 0.0;
};

StraightPath StraightPathDeviation(const hvn::Vec3<double> x[8], const double f[8])
{
  StraightPath path;
  hvn::Vec3<double> ax[8];
  hvn::TrilinearCoefficients(x, ax);
  if (!(glm::length(ax[4]) + glm::length(ax[5]) + glm::length(ax[6]) + glm::length(ax[7]) > 0.0))
  {
    return path;
  }
  double a[8];
  hvn::TrilinearCoefficients(f, a);
  const double size = glm::length(x[6] - x[0]) + glm::length(x[7] - x[1]);
  // Corner pairs of the diagonals: body (0-6, 1-7, 2-4, 3-5), then each face's two.
  static const int chords[16][2] = { { 0, 6 }, { 1, 7 }, { 2, 4 }, { 3, 5 }, { 0, 2 }, { 1, 3 }, { 4, 6 },
    { 5, 7 }, { 0, 5 }, { 1, 4 }, { 3, 6 }, { 2, 7 }, { 0, 7 }, { 3, 4 }, { 1, 6 }, { 2, 5 } };
  for (const auto& chord : chords)
  {
    const int* c0 = hvn::kCornerParametric[chord[0]];
    const int* c1 = hvn::kCornerParametric[chord[1]];
    const hvn::Vec3<double> middle(0.5 * (c0[0] + c1[0]), 0.5 * (c0[1] + c1[1]), 0.5 * (c0[2] + c1[2]));
    hvn::Vec3<double> p;
    const double squaredLength = glm::dot(x[chord[1]] - x[chord[0]], x[chord[1]] - x[chord[0]]);
    if (!hvn::InvertTrilinear(ax, 0.5 * (x[chord[0]] + x[chord[1]]), middle, 20, 1e-12, 1e-12 * size, p) ||
      !(squaredLength > 0.0))
    {
      // Too distorted to tell: follow the true path.
      path.Deviation = path.Curvature = std::numeric_limits<double>::infinity();
      return path;
    }
    const double deviation = 2.0 * std::abs(hvn::EvaluateTrilinear(a, p) - hvn::EvaluateTrilinear(a, middle));
    path.Deviation = std::max(path.Deviation, deviation);
    path.Curvature = std::max(path.Curvature, deviation / squaredLength);
  }
  return path;
}

// A curved cell's Curvature x sensitivity in 16 bits for the shader (CellCurvature):
// 1/64 of an octave per step, rounded up so that the shader never takes less; 0 is
// kept for cells that are not curved.
uint32_t EncodeCurvature(double q)
{
  if (!(q < std::numeric_limits<double>::infinity()))
  {
    return 0xffffu;
  }
  const double code = std::ceil(64.0 * std::log2(std::max(q, 1e-300))) + 32768.0;
  return static_cast<uint32_t>(std::min(std::max(code, 1.0), 65535.0));
}
}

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

vtkIdType vtkHexahedralRayCastMapper::GetNumberOfCurvedCells() const
{
  return this->Impl->NumberOfCurvedCells;
}

void vtkHexahedralRayCastMapper::SetErrorTolerance(double tolerance)
{
  tolerance = std::min(std::max(tolerance, 0.0), 0.1);
  if (tolerance != this->ErrorTolerance)
  {
    this->ErrorTolerance = tolerance;
    this->InvalidateTables(); // the curved-cell bits depend on it
    this->Modified();
  }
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
  this->Impl->HasCollapsedCells = false;
  this->Impl->HasRepeatedCorners = false;
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    const uint32_t code = CellCode(&cellPoints[8 * c], orientation[c]);
    this->Impl->HasCollapsedCells |= (code & kCollapsedBit) != 0u;
    for (int f = 0; f < 6; ++f)
    {
      this->Impl->HasRepeatedCorners |= ((code >> (4 * f)) & kFaceRepeatedCorner) != 0u;
    }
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
  // The resolve reads these on every step of every ray: through buffer textures where
  // they fit one (the boundary faces stay storage, read once per face).
  Passes& passes = this->GetPasses();
  passes.SetMeshArrayTexture(PointsArray, "PointsTexture", GL_RGB32F, 3 * sizeof(float));
  passes.SetMeshArrayTexture(CellsArray, "CellsTexture", GL_RGBA32UI, 4 * sizeof(uint32_t));
  passes.SetMeshArrayTexture(NeighborsArray, "NeighborsTexture", GL_R32I, sizeof(int32_t));
  this->Impl->NumberOfBoundaryFaces = static_cast<vtkIdType>(boundary.size());
  for (int k = 0; k < 6; ++k)
  {
    this->Impl->Bounds[k] = mesh->GetBounds()[k] - mesh->GetCenter()[k / 2];
  }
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
  if (!this->UploadMeshArray(ScalarsArray, "scalars", scalarData.data(), scalarData.size(), sizeof(float), true))
  {
    return false;
  }
  this->GetPasses().SetMeshArrayTexture(ScalarsArray, "ScalarsTexture", GL_R32F, sizeof(float));
  return true;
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
  this->Impl->CurvedCellsOffset = static_cast<uint32_t>(visible.size());
  this->Impl->NumberOfCurvedCells = 0;
  if (this->ErrorTolerance > 0.0 && !cellScalars)
  {
    this->AppendCurvedCells(transferFunction, visible);
  }
  this->GetPasses().Upload(Passes::TableBinding, visible.data(), visible.size() * sizeof(uint32_t));
}

// Error control: 16 bits per cell after the visible bits, not 0 where a straight
// parametric path can be further from the ray's field than the tolerance allows along
// some ray (the budget per length of the longest ray, the bounding box's diagonal, with
// nothing in front). Only such cells pay for the true path (the shader's TruePathPart),
// and only on segments long enough for their curvature code to ask for it.
void vtkHexahedralRayCastMapper::AppendCurvedCells(
  vtkLinearizedTransferFunction* transferFunction, std::vector<uint32_t>& bits)
{
  Internals& impl = *this->Impl;
  vtkHexahedralMesh* mesh = impl.Mesh;
  const IntervalSensitivities sensitivities(
    transferFunction->GetShaderTable(this->GetScalarOrigin(), this->GetScalarScale()));
  impl.CurvedSensitivity = sensitivities.Largest;
  const double* b = impl.Bounds;
  const double diagonal = std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) +
    (b[5] - b[4]) * (b[5] - b[4]));
  const vtkIdType numCells = mesh->GetNumberOfCells();
  const size_t offset = bits.size();
  bits.resize(offset + static_cast<size_t>((numCells + 1) / 2), 0u); // 16 bits per cell
  if (!(impl.CurvedSensitivity > 0.0) || !(diagonal > 0.0))
  {
    return;
  }
  // The scalar error allowed per cell is the budget over the cell's own sensitivity
  // (the intervals its corner range reaches: the field stays within it).
  const double budget = 0.5 * kIntegrationShare * this->ErrorTolerance / diagonal; // the length share
  const std::vector<double>& points = mesh->GetPoints();
  const std::vector<double>& scalars = mesh->GetScalars();
  const std::vector<vtkIdType>& cellPoints = mesh->GetCellPoints();
  const std::vector<signed char>& orientation = mesh->GetOrientation();
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    if (orientation[c] == 0)
    {
      continue;
    }
    hvn::Vec3<double> x[8];
    double f[8];
    for (int k = 0; k < 8; ++k)
    {
      const size_t id = static_cast<size_t>(cellPoints[8 * c + k]);
      x[k] = hvn::Vec3<double>(points[3 * id], points[3 * id + 1], points[3 * id + 2]);
      f[k] = double(this->MapScalar(scalars[id]));
    }
    const double sensitivity = sensitivities.LargestIn(*std::min_element(f, f + 8), *std::max_element(f, f + 8));
    if (!(sensitivity > 0.0))
    {
      continue;
    }
    const StraightPath path = StraightPathDeviation(x, f);
    if (path.Deviation * sensitivity > budget)
    {
      bits[offset + static_cast<size_t>(c / 2)] |= EncodeCurvature(path.Curvature * sensitivity) << (16 * (c % 2));
      ++impl.NumberOfCurvedCells;
    }
  }
}

std::string vtkHexahedralRayCastMapper::GetShaderDefinitions()
{
  Internals& impl = *this->Impl;
  const bool errorControl = this->ErrorTolerance > 0.0;
  const bool truePath = errorControl && impl.NumberOfCurvedCells > 0;
  const unsigned long layout = this->GetMeshLayoutVersion();
  const int tableTextures = this->GetPasses().TablesFitTextures() ? 1 : 0;
  if (impl.DefinedMethod == this->IntegrationMethod && impl.DefinedOrder == this->QuadratureOrder &&
    impl.DefinedErrorControl == errorControl && impl.DefinedTruePath == truePath && impl.DefinedLayout == layout &&
    impl.DefinedCollapsedCells == impl.HasCollapsedCells && impl.DefinedRepeatedCorners == impl.HasRepeatedCorners &&
    impl.DefinedCellScalars == (impl.Mesh->GetCellScalars() ? 1 : 0) && impl.DefinedTableTextures == tableTextures &&
    impl.DefinedBlendMode == this->BlendMode && impl.DefinedShade == impl.Shade)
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
    // Error control's estimate: the rule of half the order (vtkHexVolumeNumerics.h).
    const int estimateOrder = std::max(this->QuadratureOrder / 2, 1);
    const hvn::GaussLegendreRule& estimate = hvn::GetGaussLegendreRule(estimateOrder);
    const double errorFactor = hvn::GaussLegendreErrorFactor(this->QuadratureOrder);
    d += Passes::Define("HV_ESTIMATE_ORDER", estimateOrder);
    d += Passes::Define("HV_QUADRATURE_ERROR_FACTOR", RuleLiterals(&errorFactor, 1));
    d += Passes::Define("HV_ESTIMATE_NODES", RuleLiterals(estimate.Nodes.data(), estimateOrder));
    d += Passes::Define("HV_ESTIMATE_WEIGHTS", RuleLiterals(estimate.Weights.data(), estimateOrder));
  }
  if (errorControl)
  {
    d += Passes::Define("HV_ERROR_CONTROL", 1);
  }
  const size_t truePathAt = d.size(); // some cell is curved (AppendCurvedCells): HV_TRUE_PATH here
  d += Passes::Define("HV_CELL_SCALARS", impl.Mesh->GetCellScalars() ? 1 : 0);
  d += Passes::Define("HV_TABLE_TEXTURES", tableTextures);
  if (impl.HasCollapsedCells)
  {
    d += Passes::Define("HV_COLLAPSED_CELLS", 1);
  }
  if (impl.HasRepeatedCorners)
  {
    d += Passes::Define("HV_REPEATED_CORNERS", 1);
  }
  d += Passes::Define("HV_BLEND_COMPOSITE", vtkVolumeMapper::COMPOSITE_BLEND);
  d += Passes::Define("HV_BLEND_MAXIMUM", vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND);
  d += Passes::Define("HV_BLEND_MINIMUM", vtkVolumeMapper::MINIMUM_INTENSITY_BLEND);
  d += Passes::Define("HV_BLEND_AVERAGE", vtkVolumeMapper::AVERAGE_INTENSITY_BLEND);
  d += Passes::Define("HV_BLEND_ADDITIVE", vtkVolumeMapper::ADDITIVE_BLEND);
  d += Passes::Define("HV_BLEND_ISOSURFACE", vtkVolumeMapper::ISOSURFACE_BLEND);
  d += Passes::Define("HV_BLEND_MODE", this->BlendMode);
  if (impl.Shade)
  {
    d += Passes::Define("HV_SHADE", 1);
  }
  impl.DefinedBlendMode = this->BlendMode;
  impl.DefinedShade = impl.Shade;
  // The deferring variant (GetFirstDispatchDefinitions): without the true path, and
  // for quadrature without its refinement (composite, the blend mode that integrates
  // pieces by it; not shaded: a shaded piece has no bound).
  const bool deferQuadrature = errorControl && this->IntegrationMethod == QUADRATURE && !impl.Shade &&
    this->BlendMode == vtkVolumeMapper::COMPOSITE_BLEND;
  impl.DeferringDefinitions.clear();
  if (truePath || deferQuadrature)
  {
    d += Passes::Define("HV_DEFERRING", 1); // both variants count the rays that need the full one
    impl.DeferringDefinitions = d;
    if (deferQuadrature)
    {
      impl.DeferringDefinitions += Passes::Define("HV_QUADRATURE_DEFERRED", 1);
    }
    if (truePath)
    {
      impl.DeferringDefinitions.insert(truePathAt, Passes::Define("HV_TRUE_PATH_DEFERRED", 1));
    }
  }
  if (truePath)
  {
    d.insert(truePathAt, Passes::Define("HV_TRUE_PATH", 1));
  }
  impl.Definitions = d;
  impl.DefinedErrorControl = errorControl;
  impl.DefinedTruePath = truePath;
  impl.DefinedCollapsedCells = impl.HasCollapsedCells;
  impl.DefinedRepeatedCorners = impl.HasRepeatedCorners;
  impl.DefinedCellScalars = impl.Mesh->GetCellScalars() ? 1 : 0;
  impl.DefinedTableTextures = tableTextures;
  impl.DefinedMethod = this->IntegrationMethod;
  impl.DefinedOrder = this->QuadratureOrder;
  impl.DefinedLayout = layout;
  return d;
}

// Rays start in the variant without the true path (and quadrature's refinement) and are
// handed to the full one at their first segment that needs it
// (vtkHexVolumeRayCastPasses::SetFirstDispatchDefinitions; docs/error-control.md, section
// 4): on llvmpipe that code costs every step of every ray whether or not it runs, so the
// rays that never need it should not carry it. Where most rays need it (a mesh whose
// cells are all curved) they would only start in the light variant to be handed over:
// there the full variant runs alone, chosen from the last frame's rays (both variants
// count them alike, in their first dispatch), or, before any frame has walked a ray,
// where nearly every cell is curved.
std::string vtkHexahedralRayCastMapper::GetFirstDispatchDefinitions()
{
  const Internals& impl = *this->Impl;
  if (!this->DeferRefinement || impl.DeferringDefinitions.empty())
  {
    return std::string();
  }
  const auto& counters = this->GetPasses().GetCounters();
  const unsigned long long walked = counters[Passes::WalkedRays];
  const bool mostNeedIt = walked > 0 ? 2 * static_cast<unsigned long long>(counters[Passes::FullVariantRays]) > walked
                                     : 10 * impl.NumberOfCurvedCells > 9 * this->NumberOfCells;
  return mostNeedIt ? std::string() : impl.DeferringDefinitions;
}

void vtkHexahedralRayCastMapper::SetShaderParameters(vtkShaderProgram* program)
{
  program->SetUniformf("PatchSlack", 1e-4f);
  this->SetBlendParameters(program);
  this->SetShadingParameters(program);
  if (this->ErrorTolerance > 0.0)
  {
    const Internals& impl = *this->Impl;
    const float lo[3] = { float(impl.Bounds[0]), float(impl.Bounds[2]), float(impl.Bounds[4]) };
    const float hi[3] = { float(impl.Bounds[1]), float(impl.Bounds[3]), float(impl.Bounds[5]) };
    program->SetUniformf("IntegrationTolerance", static_cast<float>(kIntegrationShare * this->ErrorTolerance));
    program->SetUniform3f("MeshBoundsMin", lo);
    program->SetUniform3f("MeshBoundsMax", hi);
    program->SetUniformf("CurvedSensitivity", static_cast<float>(impl.CurvedSensitivity));
    program->SetUniformi("CurvedCellsOffset", static_cast<int>(impl.CurvedCellsOffset));
    const double stop = std::min(1.0 - this->EarlyRayTerminationOpacity, kTerminationShare * this->ErrorTolerance);
    program->SetUniformf("MinimumTransmittance", static_cast<float>(stop));
  }
}

bool vtkHexahedralRayCastMapper::IsSupportedBlendMode(int mode)
{
  return mode >= vtkVolumeMapper::COMPOSITE_BLEND && mode <= vtkVolumeMapper::ISOSURFACE_BLEND;
}

bool vtkHexahedralRayCastMapper::RendersBlendMode(int mode, std::string& why) const
{
  if (IsSupportedBlendMode(mode))
  {
    return true;
  }
  why = "Blend mode " + std::to_string(mode) +
    " is not supported (composite, maximum, minimum, average, additive or isosurface: 0 to 5); nothing is drawn.";
  return false;
}

bool vtkHexahedralRayCastMapper::PrepareBlendMode(vtkRenderer* ren, vtkVolume* vol)
{
  vtkVolumeProperty* property = vol->GetProperty();
  this->PrepareShading(ren, vol);
  std::vector<double>& values = this->Impl->IsoValues;
  values.clear();
  if (this->BlendMode != vtkVolumeMapper::ISOSURFACE_BLEND)
  {
    return true;
  }
  values = vtkHexVolumeBlending::IsoValues(property);
  if (values.empty())
  {
    vtkWarningMacro("Isosurface blending with no (finite) iso-values in the volume property: nothing is drawn.");
    return false;
  }
  if (values.size() > kMaxIsoValues)
  {
    vtkWarningMacro("Isosurface blending draws at most " << kMaxIsoValues << " iso-values; " << values.size()
                                                         << " given, the " << values.size() - kMaxIsoValues
                                                         << " largest are not drawn.");
    values.resize(kMaxIsoValues);
  }
  return true;
}

// VTK shades composite and isosurface blending (vtkVolumeShaderComposer); the lights
// are the renderer's that are on, in world coordinates, as vtkGPUVolumeRayCastMapper
// takes them: one headlight alone is its default lighting.
void vtkHexahedralRayCastMapper::PrepareShading(vtkRenderer* ren, vtkVolume* vol)
{
  Internals& impl = *this->Impl;
  vtkVolumeProperty* property = vol->GetProperty();
  impl.Shade = vtkHexVolumeBlending::Shades(property, this->BlendMode);
  if (!impl.Shade)
  {
    return;
  }
  hvn::LightingModel<double> model;
  const int on = vtkHexVolumeBlending::MakeLightingModel(property, ren->GetLights(), ren->GetTwoSidedLighting() != 0, model);
  if (on > hvn::kMaxLights)
  {
    vtkWarningMacro("Shading uses the first " << hvn::kMaxLights << " of the renderer's " << on << " lights.");
  }
  impl.Lighting = hvn::CastLightingModel<float>(model);
  // Normals to world: the inverse transpose of the volume's linear part; sample points
  // from the centred model coordinates the GPU works in.
  vtkMatrix4x4* matrix = vol->GetMatrix();
  glm::dmat3 linear;
  glm::dmat4 modelToWorld(1.0);
  for (int row = 0; row < 3; ++row)
  {
    for (int col = 0; col < 3; ++col)
    {
      linear[col][row] = matrix->GetElement(row, col);
    }
  }
  const double* center = this->GetMeshCenter();
  for (int row = 0; row < 4; ++row)
  {
    for (int col = 0; col < 4; ++col)
    {
      modelToWorld[col][row] = matrix->GetElement(row, col);
    }
  }
  modelToWorld[3] = modelToWorld * glm::dvec4(center[0], center[1], center[2], 1.0); // x + center, then the matrix
  impl.WorldNormalMatrix = glm::mat3(glm::inverse(glm::transpose(linear)));
  impl.ModelToWorld = glm::mat4(modelToWorld);
}

void vtkHexahedralRayCastMapper::SetShadingParameters(vtkShaderProgram* program)
{
  const Internals& impl = *this->Impl;
  if (!impl.Shade)
  {
    return;
  }
  const hvn::LightingModel<float>& m = impl.Lighting;
  const float material[4] = { m.Ambient, m.Diffuse, m.Specular, m.SpecularPower };
  program->SetUniform4f("Material", material);
  program->SetUniformi("TwoSidedLighting", m.TwoSided ? 1 : 0);
  program->SetUniformi("Headlight", m.Headlight ? 1 : 0);
  program->SetUniformi("NumberOfLights", m.NumberOfLights);
  std::array<float, 3 * hvn::kMaxLights> direction{}, position{}, ambient{}, diffuse{}, specular{}, attenuation{};
  std::array<float, hvn::kMaxLights> cone{}, exponent{};
  std::array<int, hvn::kMaxLights> positional{};
  for (int i = 0; i < m.NumberOfLights; ++i)
  {
    const hvn::Light<float>& l = m.Lights[i];
    for (int k = 0; k < 3; ++k)
    {
      direction[3 * i + k] = l.Direction[k];
      position[3 * i + k] = l.Position[k];
      ambient[3 * i + k] = l.Ambient[k];
      diffuse[3 * i + k] = l.Diffuse[k];
      specular[3 * i + k] = l.Specular[k];
      attenuation[3 * i + k] = l.Attenuation[k];
    }
    cone[i] = l.ConeAngle;
    exponent[i] = l.Exponent;
    positional[i] = l.Positional ? 1 : 0;
  }
  auto vec3s = [&](const char* name, const std::array<float, 3 * hvn::kMaxLights>& values) {
    program->SetUniform3fv(name, hvn::kMaxLights, reinterpret_cast<const float(*)[3]>(values.data()));
  };
  vec3s("LightDirection", direction);
  vec3s("LightPosition", position);
  vec3s("LightAmbient", ambient);
  vec3s("LightDiffuse", diffuse);
  vec3s("LightSpecular", specular);
  vec3s("LightAttenuation", attenuation);
  program->SetUniform1fv("LightConeAngle", hvn::kMaxLights, cone.data());
  program->SetUniform1fv("LightExponent", hvn::kMaxLights, exponent.data());
  program->SetUniform1iv("LightPositional", hvn::kMaxLights, positional.data());
  program->SetUniformMatrix3x3("WorldNormalMatrix", const_cast<float*>(&impl.WorldNormalMatrix[0][0]));
  program->SetUniformMatrix4x4("ModelToWorld", const_cast<float*>(&impl.ModelToWorld[0][0]));
}

bool vtkHexahedralRayCastMapper::BlendModeNeedsOpacity() const
{
  // An average or a sum over a transparent function is black, and opaque.
  return this->BlendMode != vtkVolumeMapper::AVERAGE_INTENSITY_BLEND &&
    this->BlendMode != vtkVolumeMapper::ADDITIVE_BLEND;
}

void vtkHexahedralRayCastMapper::SetBlendParameters(vtkShaderProgram* program)
{
  program->SetUniformf("UnitDistance", static_cast<float>(this->GetTransferFunction()->GetUnitDistance()));
  if (this->BlendMode == vtkVolumeMapper::AVERAGE_INTENSITY_BLEND)
  {
    // Mapped as the scalars are, clamped so that float holds the ends of the default (all).
    const float lo = std::max(this->MapScalar(this->AverageIPScalarRange[0]), -1e30f);
    const float hi = std::min(this->MapScalar(this->AverageIPScalarRange[1]), 1e30f);
    program->SetUniform2f("AverageScalarRange", std::array<float, 2>{ lo, hi }.data());
  }
  if (this->BlendMode == vtkVolumeMapper::ISOSURFACE_BLEND)
  {
    const std::vector<double>& values = this->Impl->IsoValues;
    std::array<float, kMaxIsoValues> mapped{};
    std::transform(values.begin(), values.end(), mapped.begin(), [this](double v) { return this->MapScalar(v); });
    program->SetUniform1fv("IsoValues", kMaxIsoValues, mapped.data());
    program->SetUniformi("NumberOfIsoValues", static_cast<int>(values.size()));
  }
}

void vtkHexahedralRayCastMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "IntegrationMethod: " << (this->IntegrationMethod == QUADRATURE ? "Quadrature" : "AdaptiveLinear")
     << "\n";
  os << indent << "QuadratureOrder: " << this->QuadratureOrder << "\n";
  os << indent << "ErrorTolerance: " << this->ErrorTolerance << "\n";
  os << indent << "DeferRefinement: " << this->DeferRefinement << "\n";
  os << indent << "AverageIPScalarRange: " << this->AverageIPScalarRange[0] << " " << this->AverageIPScalarRange[1]
     << "\n";
}
