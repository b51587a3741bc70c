#include "vtkTetrahedralMesh.h"

#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkHexVolumeNumerics.h"
#include "vtkIdTypeArray.h"
#include "vtkObjectFactory.h"
#include "vtkPoints.h"
#include "vtkUnstructuredGrid.h"

#include <set>

namespace hvn = vtkHexVolumeNumerics;

namespace
{
struct FaceKey
{
  std::array<vtkIdType, 3> Ids;
  vtkIdType TetFace; // tet * 4 + face
  bool operator<(const FaceKey& o) const { return this->Ids != o.Ids ? this->Ids < o.Ids : this->TetFace < o.TetFace; }
};

// The three vertices of face f (the one opposite vertex f), in increasing order: with the
// tetrahedron's point ids sorted, the face's canonical order (PrepareTetrahedron in
// vtkTetrahedralRayCastCommon.glsl).
void FaceVertices(int f, int v[3])
{
  int n = 0;
  for (int k = 0; k < 4; ++k)
  {
    if (k != f)
    {
      v[n++] = k;
    }
  }
}
}

vtkStandardNewMacro(vtkTetrahedralMesh);

vtkTetrahedralMesh::vtkTetrahedralMesh() = default;
vtkTetrahedralMesh::~vtkTetrahedralMesh() = default;

bool vtkTetrahedralMesh::Build(vtkUnstructuredGrid* grid)
{
  this->Tets.clear();
  this->CellIds.clear();
  double bounds[6];
  grid->GetBounds(bounds);
  double size = 0.0;
  for (int c = 0; c < 3; ++c)
  {
    this->Center[c] = 0.5 * (bounds[2 * c] + bounds[2 * c + 1]);
    size = std::max(size, bounds[2 * c + 1] - bounds[2 * c]);
  }
  vtkPoints* points = grid->GetPoints();
  this->Points.resize(3 * static_cast<size_t>(grid->GetNumberOfPoints()));
  for (vtkIdType i = 0; i < grid->GetNumberOfPoints(); ++i)
  {
    double p[3];
    points->GetPoint(i, p);
    for (int c = 0; c < 3; ++c)
    {
      this->Points[3 * i + c] = p[c] - this->Center[c];
    }
  }
  auto position = [this](vtkIdType id) {
    return hvn::Vec3<double>(this->Points[3 * id], this->Points[3 * id + 1], this->Points[3 * id + 2]);
  };

  // Tetrahedra, their point ids sorted (the shaders' canonical face order, below); flat
  // ones and other cells left out.
  std::vector<unsigned char> negative; // of the sorted order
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
    // Sorting by swaps: each swap reverses the orientation, so the sorted order's
    // follows from the input's without another (rounded) determinant.
    bool reversed = det < 0;
    for (int i = 1; i < 4; ++i)
    {
      for (int j = i; j > 0 && t[j - 1] > t[j]; --j)
      {
        std::swap(t[j - 1], t[j]);
        reversed = !reversed;
      }
    }
    this->Tets.push_back(t);
    this->CellIds.push_back(c);
    negative.push_back(reversed ? 1 : 0);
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
  if (this->Tets.empty())
  {
    vtkErrorMacro("The input has no tetrahedron.");
    return false;
  }
  if (grid->GetNumberOfPoints() > kMaxPoints || static_cast<vtkIdType>(this->Tets.size()) > kMaxTetrahedra)
  {
    vtkErrorMacro("Meshes of " << grid->GetNumberOfPoints() << " points and " << this->Tets.size()
                               << " tetrahedra are not supported (at most " << kMaxPoints << " and "
                               << kMaxTetrahedra << ").");
    this->Tets.clear();
    this->CellIds.clear();
    return false;
  }

  // Faces and their neighbours, by sorting the faces' point ids (already increasing:
  // the tetrahedron's are).
  const size_t numTets = this->Tets.size();
  std::vector<FaceKey> keys(4 * numTets);
  for (size_t t = 0; t < numTets; ++t)
  {
    for (int f = 0; f < 4; ++f)
    {
      int v[3];
      FaceVertices(f, v);
      FaceKey& k = keys[4 * t + f];
      for (int n = 0; n < 3; ++n)
      {
        k.Ids[n] = this->Tets[t][v[n]];
      }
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

  // The records, and the boundary faces with their corners' ids.
  this->Records.assign(kRecordWords * numTets, 0u);
  this->BoundaryFaces.clear();
  for (size_t t = 0; t < numTets; ++t)
  {
    uint32_t* record = &this->Records[kRecordWords * t];
    const uint32_t orientation = negative[t] ? kNegativeBit : 0u;
    for (int k = 0; k < 4; ++k)
    {
      record[k] = static_cast<uint32_t>(this->Tets[t][k]) | orientation;
    }
    for (int f = 0; f < 4; ++f)
    {
      record[4 + f] = static_cast<uint32_t>(neighbors[4 * t + f]);
      if (neighbors[4 * t + f] < 0)
      {
        int v[3];
        FaceVertices(f, v);
        this->BoundaryFaces.push_back(static_cast<uint32_t>(4 * t + f));
        for (int n = 0; n < 3; ++n)
        {
          this->BoundaryFaces.push_back(record[v[n]]);
        }
      }
    }
  }

  this->NumberOfOriginalCells = 0;
  if (auto* original = vtkIdTypeArray::SafeDownCast(grid->GetCellData()->GetArray("OriginalCellId")))
  {
    std::set<vtkIdType> distinct;
    for (vtkIdType c : this->CellIds)
    {
      distinct.insert(original->GetValue(c));
    }
    this->NumberOfOriginalCells = static_cast<vtkIdType>(distinct.size());
  }
  this->Modified();
  return true;
}

void vtkTetrahedralMesh::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfTetrahedra: " << this->GetNumberOfTetrahedra() << "\n";
  os << indent << "NumberOfOriginalCells: " << this->NumberOfOriginalCells << "\n";
}
