#include "vtkHexahedralMesh.h"

#include "vtkCellArray.h"
#include "vtkCellType.h"
#include "vtkDataArray.h"
#include "vtkDataObject.h"
#include "vtkHexVolumeNumerics.h"
#include "vtkObjectFactory.h"
#include "vtkPoints.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <cmath>

vtkStandardNewMacro(vtkHexahedralMesh);

namespace hvn = vtkHexVolumeNumerics;

vtkHexahedralMesh::vtkHexahedralMesh() = default;
vtkHexahedralMesh::~vtkHexahedralMesh() = default;

namespace
{
// Orientation of a cell from its Jacobian at the centre, relative to its size.
// Whether the Jacobian at some corner has the sign opposite to the centre's (the cell
// folds over itself: a self-intersecting, twisted hexahedron). Corners where it
// vanishes (collapsed edges of wedges, pyramids, pinched cells) do not count.
bool IsTwisted(const double* points, const vtkIdType ids[8], signed char orientation)
{
  if (orientation == 0)
  {
    return false;
  }
  hvn::Vec3<double> x[8], a[8];
  double size = 0.0;
  for (int i = 0; i < 8; ++i)
  {
    const double* p = points + 3 * ids[i];
    x[i] = hvn::Vec3<double>(p[0], p[1], p[2]);
  }
  for (int i = 1; i < 8; ++i)
  {
    size = std::max(size, glm::length(x[i] - x[0]));
  }
  hvn::TrilinearCoefficients(x, a);
  for (int k = 0; k < 8; ++k)
  {
    const int* c = hvn::kCornerParametric[k];
    const double det = glm::determinant(hvn::TrilinearJacobian(a, hvn::Vec3<double>(c[0], c[1], c[2])));
    if (det * orientation < -1e-9 * size * size * size)
    {
      return true;
    }
  }
  return false;
}

signed char CellOrientation(const double* points, const vtkIdType ids[8])
{
  hvn::Vec3<double> x[8], a[8];
  double lo[3] = { 1e300, 1e300, 1e300 }, hi[3] = { -1e300, -1e300, -1e300 };
  for (int i = 0; i < 8; ++i)
  {
    const double* p = points + 3 * ids[i];
    x[i] = hvn::Vec3<double>(p[0], p[1], p[2]);
    for (int c = 0; c < 3; ++c)
    {
      lo[c] = std::min(lo[c], p[c]);
      hi[c] = std::max(hi[c], p[c]);
    }
  }
  hvn::TrilinearCoefficients(x, a);
  const double det = glm::determinant(hvn::TrilinearJacobian(a, hvn::Vec3<double>(0.5)));
  const double size = std::max(hi[0] - lo[0], std::max(hi[1] - lo[1], hi[2] - lo[2]));
  if (!(std::abs(det) > 1e-12 * size * size * size))
  {
    return 0;
  }
  return det > 0 ? 1 : -1;
}

struct KeyedFace
{
  std::array<vtkIdType, 4> Ids;
  vtkIdType CellFace; // cell * 6 + face
  bool operator<(const KeyedFace& o) const
  {
    return this->Ids != o.Ids ? this->Ids < o.Ids : this->CellFace < o.CellFace;
  }
};
}

void vtkHexahedralMesh::CanonicalFace(const vtkIdType ids[4], std::array<int, 4>& order, bool& reversed)
{
  int first = 0;
  for (int k = 1; k < 4; ++k)
  {
    if (ids[k] < ids[first])
    {
      first = k;
    }
  }
  // Towards the smaller neighbour; ties (collapsed faces) keep the cell's direction.
  reversed = ids[(first + 3) % 4] < ids[(first + 1) % 4];
  for (int k = 0; k < 4; ++k)
  {
    order[k] = reversed ? (first - k + 4) % 4 : (first + k) % 4;
  }
}

bool vtkHexahedralMesh::HexahedronCorners(int type, vtkIdType npts, const vtkIdType* pts, vtkIdType ids[8])
{
  // Corner lists as hexahedra. The collapsed hexahedron's trilinear map restricted to
  // a wedge, pyramid or tetrahedron is that cell's own interpolation (VTK's shape
  // functions), so the field is exact. VTK's wedge runs its base the other way round.
  static const int voxel[8] = { 0, 1, 3, 2, 4, 5, 7, 6 };
  static const int wedge[8] = { 0, 2, 1, 1, 3, 5, 4, 4 };
  static const int pyramid[8] = { 0, 1, 2, 3, 4, 4, 4, 4 };
  static const int tetra[8] = { 0, 1, 2, 2, 3, 3, 3, 3 };
  const int* corners = nullptr;
  vtkIdType expected = 8;
  switch (type)
  {
    case VTK_HEXAHEDRON:
      break;
    case VTK_VOXEL:
      corners = voxel;
      break;
    case VTK_WEDGE:
      corners = wedge;
      expected = 6;
      break;
    case VTK_PYRAMID:
      corners = pyramid;
      expected = 5;
      break;
    case VTK_TETRA:
      corners = tetra;
      expected = 4;
      break;
    default:
      return false;
  }
  if (npts != expected)
  {
    return false;
  }
  for (int k = 0; k < 8; ++k)
  {
    ids[k] = pts[corners ? corners[k] : k];
  }
  return true;
}

bool vtkHexahedralMesh::Build(vtkUnstructuredGrid* grid)
{
  this->Points.clear();
  this->CellPoints.clear();
  this->FaceNeighbors.clear();
  this->NeighborFaces.clear();
  this->Orientation.clear();
  this->OriginalCellIds.clear();
  this->Scalars.clear();
  this->NumberOfSkippedCells = 0;
  this->NumberOfBoundaryFaces = 0;
  this->NumberOfInvertedCells = 0;
  this->NumberOfDegenerateCells = 0;
  this->NumberOfTwistedCells = 0;
  this->NumberOfNonFiniteCells = 0;
  this->NumberOfNonFiniteScalars = 0;
  this->Modified();
  if (!grid)
  {
    vtkErrorMacro("Build: no grid.");
    return false;
  }
  const vtkIdType numPoints = grid->GetNumberOfPoints();
  const vtkIdType numCells = grid->GetNumberOfCells();
  this->InputNumberOfPoints = numPoints;
  this->InputNumberOfCells = numCells;
  if (numPoints == 0 || numCells == 0 || !grid->GetPoints())
  {
    vtkErrorMacro("Build: the grid is empty (" << numPoints << " points, " << numCells << " cells).");
    return false;
  }

  // Bounds of the finite points (a NaN coordinate would make them NaN).
  vtkPoints* points = grid->GetPoints();
  std::vector<char> finite(static_cast<size_t>(numPoints));
  double lo[3] = { 1e300, 1e300, 1e300 }, hi[3] = { -1e300, -1e300, -1e300 };
  for (vtkIdType i = 0; i < numPoints; ++i)
  {
    double p[3];
    points->GetPoint(i, p);
    finite[i] = std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
    for (int c = 0; c < 3 && finite[i]; ++c)
    {
      lo[c] = std::min(lo[c], p[c]);
      hi[c] = std::max(hi[c], p[c]);
    }
  }
  for (int c = 0; c < 3; ++c)
  {
    this->Bounds[2 * c] = lo[c] <= hi[c] ? lo[c] : 0.0;
    this->Bounds[2 * c + 1] = lo[c] <= hi[c] ? hi[c] : 0.0;
    this->Center[c] = 0.5 * (this->Bounds[2 * c] + this->Bounds[2 * c + 1]);
  }
  this->Points.resize(3 * static_cast<size_t>(numPoints));
  for (vtkIdType i = 0; i < numPoints; ++i)
  {
    double p[3];
    points->GetPoint(i, p);
    for (int c = 0; c < 3; ++c)
    {
      this->Points[3 * i + c] = finite[i] ? p[c] - this->Center[c] : 0.0;
    }
  }

  vtkIdType npts = 0;
  const vtkIdType* pts = nullptr;
  for (vtkIdType cellId = 0; cellId < numCells; ++cellId)
  {
    grid->GetCellPoints(cellId, npts, pts);
    vtkIdType ids[8];
    if (!vtkHexahedralMesh::HexahedronCorners(grid->GetCellType(cellId), npts, pts, ids))
    {
      ++this->NumberOfSkippedCells;
      continue;
    }
    if (!std::all_of(ids, ids + 8, [&finite](vtkIdType id) { return finite[id] != 0; }))
    {
      ++this->NumberOfNonFiniteCells;
      continue;
    }
    const signed char orientation = CellOrientation(this->Points.data(), ids);
    this->NumberOfInvertedCells += orientation < 0 ? 1 : 0;
    this->NumberOfDegenerateCells += orientation == 0 ? 1 : 0;
    this->NumberOfTwistedCells += IsTwisted(this->Points.data(), ids, orientation) ? 1 : 0;
    this->CellPoints.insert(this->CellPoints.end(), ids, ids + 8);
    this->Orientation.push_back(orientation);
    this->OriginalCellIds.push_back(cellId);
  }
  if (this->NumberOfSkippedCells > 0 && this->WarnAboutSkippedCells)
  {
    vtkWarningMacro("Skipped " << this->NumberOfSkippedCells << " of " << numCells
                               << " cells that are neither hexahedra, wedges, pyramids nor tetrahedra"
                               << " (polyhedra, quadratic or lower-dimensional cells).");
  }
  if (this->NumberOfNonFiniteCells > 0 && this->WarnAboutSkippedCells)
  {
    vtkWarningMacro("Skipped " << this->NumberOfNonFiniteCells << " of " << numCells
                               << " cells that use points with NaN or infinite coordinates.");
  }
  if (this->WarnAboutSkippedCells)
  {
    this->WarnAboutBadCells();
  }
  if (this->Orientation.empty())
  {
    vtkErrorMacro("Build: the grid has no hexahedron, wedge, pyramid or tetrahedron"
      << (this->NumberOfNonFiniteCells > 0 ? " with finite coordinates" : "") << " (" << numCells
      << " cells: " << this->NumberOfSkippedCells << " of other types, " << this->NumberOfNonFiniteCells
      << " with NaN or infinite points).");
    return false;
  }
  this->BuildAdjacency();
  return true;
}

void vtkHexahedralMesh::WarnAboutBadCells()
{
  const vtkIdType n = this->GetNumberOfCells();
  if (this->NumberOfDegenerateCells > 0)
  {
    vtkWarningMacro(<< this->NumberOfDegenerateCells << " of " << n
                    << " cells have no volume; they are left out (no ray enters them).");
  }
  // A whole mesh written left-handed is common and renders exactly; single inverted
  // cells among right-handed ones point at a broken mesh.
  const vtkIdType valid = n - this->NumberOfDegenerateCells;
  if (this->NumberOfInvertedCells > 0 && this->NumberOfInvertedCells < valid)
  {
    vtkWarningMacro(<< this->NumberOfInvertedCells << " of " << n
                    << " cells are written with left-handed (inverted) ordering among right-handed"
                       " ones; each is rendered by its own orientation.");
  }
  if (this->NumberOfTwistedCells > 0)
  {
    vtkWarningMacro(<< this->NumberOfTwistedCells << " of " << n
                    << " cells are twisted so far that they fold over themselves (the Jacobian changes"
                       " sign); the field inside them is not well defined and their image is approximate.");
  }
}

std::array<vtkIdType, 4> vtkHexahedralMesh::FaceKey(const vtkIdType ids[4])
{
  std::array<vtkIdType, 4> key = { ids[0], ids[1], ids[2], ids[3] };
  std::sort(key.begin(), key.end());
  // A triangle is the same face whichever corner a cell repeats: keep distinct ids.
  auto end = std::unique(key.begin(), key.end());
  std::fill(end, key.end(), vtkIdType(-1));
  return key;
}

void vtkHexahedralMesh::BuildAdjacency()
{
  const vtkIdType numCells = this->GetNumberOfCells();
  std::vector<KeyedFace> keys;
  keys.reserve(static_cast<size_t>(numCells) * 6);
  this->FaceNeighbors.assign(static_cast<size_t>(numCells) * 6, -1);
  this->NeighborFaces.assign(static_cast<size_t>(numCells) * 6, -1);
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    for (int f = 0; f < 6; ++f)
    {
      vtkIdType ids[4];
      for (int k = 0; k < 4; ++k)
      {
        ids[k] = this->CellPoints[8 * c + hvn::kHexFaces[f][k]];
      }
      KeyedFace key{ vtkHexahedralMesh::FaceKey(ids), 6 * c + f };
      if (key.Ids[2] < 0)
      {
        // Collapsed to an edge or a point (pinched cells): no area, no neighbour.
        this->FaceNeighbors[6 * c + f] = kCollapsedFace;
        continue;
      }
      keys.push_back(key);
    }
  }
  std::sort(keys.begin(), keys.end());
  for (size_t i = 0; i < keys.size();)
  {
    size_t j = i + 1;
    while (j < keys.size() && keys[j].Ids == keys[i].Ids)
    {
      ++j;
    }
    if (j - i == 2)
    {
      const vtkIdType a = keys[i].CellFace, b = keys[i + 1].CellFace;
      this->FaceNeighbors[a] = b / 6;
      this->FaceNeighbors[b] = a / 6;
      this->NeighborFaces[a] = static_cast<signed char>(b % 6);
      this->NeighborFaces[b] = static_cast<signed char>(a % 6);
    }
    // A face shared by more than two cells is non-manifold: left as boundary on all sides.
    i = j;
  }
  this->NumberOfBoundaryFaces = static_cast<vtkIdType>(
    std::count(this->FaceNeighbors.begin(), this->FaceNeighbors.end(), vtkIdType(-1)));
}

bool vtkHexahedralMesh::SetScalars(vtkDataArray* array, int association, int component)
{
  this->Scalars.clear();
  this->NumberOfNonFiniteScalars = 0;
  this->ScalarRange[0] = this->ScalarRange[1] = 0.0;
  this->Modified();
  if (!array)
  {
    vtkErrorMacro("SetScalars: no array.");
    return false;
  }
  const int numComponents = array->GetNumberOfComponents();
  if (component >= numComponents || component < -1)
  {
    vtkErrorMacro("SetScalars: component " << component << " of array '"
                                           << (array->GetName() ? array->GetName() : "(unnamed)")
                                           << "' which has " << numComponents << " components.");
    return false;
  }
  const bool cells = association == vtkDataObject::FIELD_ASSOCIATION_CELLS;
  const vtkIdType expected = cells ? this->InputNumberOfCells : this->InputNumberOfPoints;
  if (array->GetNumberOfTuples() != expected)
  {
    vtkErrorMacro("SetScalars: array '" << (array->GetName() ? array->GetName() : "(unnamed)")
                                        << "' has " << array->GetNumberOfTuples()
                                        << " tuples; the grid has " << expected
                                        << (cells ? " cells." : " points."));
    return false;
  }
  const vtkIdType n = cells ? this->GetNumberOfCells() : this->InputNumberOfPoints;
  this->Scalars.resize(static_cast<size_t>(n));
  double lo = 1e300, hi = -1e300;
  for (vtkIdType i = 0; i < n; ++i)
  {
    const double s = vtkHexahedralMesh::ScalarValue(array, cells ? this->OriginalCellIds[i] : i, component);
    this->Scalars[i] = s;
    if (std::isfinite(s))
    {
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
    else
    {
      ++this->NumberOfNonFiniteScalars;
    }
  }
  if (lo <= hi)
  {
    this->ScalarRange[0] = lo;
    this->ScalarRange[1] = hi;
  }
  this->CellScalars = cells;
  if (this->NumberOfNonFiniteScalars > 0)
  {
    vtkWarningMacro(<< this->NumberOfNonFiniteScalars
                    << " scalars are NaN or infinite; the cells that use them are rendered transparent.");
  }
  return true;
}

double vtkHexahedralMesh::ScalarValue(vtkDataArray* array, vtkIdType i, int component)
{
  const int n = array->GetNumberOfComponents();
  if (n == 1 || component >= 0)
  {
    return array->GetComponent(i, n == 1 ? 0 : component);
  }
  double sum = 0.0;
  for (int c = 0; c < n; ++c)
  {
    const double x = array->GetComponent(i, c);
    sum += x * x;
  }
  return std::sqrt(sum);
}

double vtkHexahedralMesh::GetSize() const
{
  return std::max(this->Bounds[1] - this->Bounds[0],
    std::max(this->Bounds[3] - this->Bounds[2], this->Bounds[5] - this->Bounds[4]));
}

void vtkHexahedralMesh::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfCells: " << this->GetNumberOfCells() << "\n";
  os << indent << "NumberOfPoints: " << this->GetNumberOfPoints() << "\n";
  os << indent << "NumberOfSkippedCells: " << this->NumberOfSkippedCells << "\n";
  os << indent << "NumberOfBoundaryFaces: " << this->NumberOfBoundaryFaces << "\n";
  os << indent << "NumberOfInvertedCells: " << this->NumberOfInvertedCells << "\n";
  os << indent << "NumberOfDegenerateCells: " << this->NumberOfDegenerateCells << "\n";
  os << indent << "NumberOfTwistedCells: " << this->NumberOfTwistedCells << "\n";
  os << indent << "CellScalars: " << this->CellScalars << "\n";
  os << indent << "Center: " << this->Center[0] << " " << this->Center[1] << " " << this->Center[2] << "\n";
}
