/**
 * @class   vtkTetrahedralMesh
 * @brief   A tetrahedral unstructured grid prepared for ray casting (the comparison path).
 *
 * What vtkTetrahedralRayCastMapper walks, built once from a vtkUnstructuredGrid: the
 * tetrahedra kept (other cells and tetrahedra of zero volume are skipped with one
 * warning each), each with its point ids in increasing order and its orientation, points
 * in double relative to the mesh centre, the face adjacency (faces matched by their
 * sorted point ids) and the boundary faces. No face plane is stored: the shaders compute
 * each face's plane from its three corners in increasing id order, so the two
 * tetrahedra sharing a face compute the same plane. Scalars are separate (Scalars), so a
 * new array does not redo the topology. See docs/tetrahedral-path.md.
 */
#ifndef vtkTetrahedralMesh_h
#define vtkTetrahedralMesh_h

#include "HexVolumeModule.h" // For export macro
#include "vtkObject.h"

#include <algorithm> // For std::min
#include <array>     // For the tetrahedra
#include <cstdint>   // For int32_t
#include <vector>    // For the arrays

class vtkDataArray;
class vtkUnstructuredGrid;

class HEXVOLUME_EXPORT vtkTetrahedralMesh : public vtkObject
{
public:
  static vtkTetrahedralMesh* New();
  vtkTypeMacro(vtkTetrahedralMesh, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Take the tetrahedra of `grid`; false (with an error) when there is none.
  bool Build(vtkUnstructuredGrid* grid);

  vtkIdType GetNumberOfTetrahedra() const { return static_cast<vtkIdType>(this->Tets.size()); }
  /// Cells of the input before tetrahedralisation (distinct values of its
  /// "OriginalCellId" cell array, vtkHexahedraToTetrahedra); 0 without that array.
  vtkGetMacro(NumberOfOriginalCells, vtkIdType);
  const double* GetCenter() const VTK_SIZEHINT(3) { return this->Center; }

#ifndef __VTK_WRAP__
  /// Points relative to the centre, 3 doubles each.
  const std::vector<double>& GetPoints() const { return this->Points; }
  /**
   * Per tetrahedron kRecordWords words: its 4 point ids in increasing order, then per
   * face f (opposite vertex f) (neighbour << 2) | neighbour's face, or -1 (all bits) on
   * the boundary. Each id carries the tetrahedron's orientation in kNegativeBit (set
   * when its corners in that order are negatively oriented), so that a walk entering it
   * knows it from the one id it reads.
   */
  const std::vector<uint32_t>& GetRecords() const { return this->Records; }
  static constexpr int kRecordWords = 8;
  /// Per boundary face kBoundaryWords words: (tetrahedron << 2) | face, then the face's
  /// 3 point ids in increasing order, with the tetrahedron's kNegativeBit.
  const std::vector<uint32_t>& GetBoundaryFaces() const { return this->BoundaryFaces; }
  static constexpr int kBoundaryWords = 4;
  static constexpr uint32_t kNegativeBit = 0x80000000u;
  /// Meshes of at most this many points and tetrahedra (point ids below kNegativeBit,
  /// neighbour words (tet << 2) | face in an int).
  static constexpr vtkIdType kMaxPoints = vtkIdType(1) << 31;
  static constexpr vtkIdType kMaxTetrahedra = vtkIdType(1) << 29;

  /**
   * The scalars the tetrahedra use, from point or cell scalars through `value(id)`: one
   * per point (`cellScalars` false) or per tetrahedron, NaN where not finite. `range`
   * receives the range of the values of the tetrahedra whose values are all finite
   * (with point scalars, a tetrahedron with a non-finite corner is transparent, and its
   * other corners count only through the other tetrahedra they belong to).
   */
  template <typename ValueFunction>
  std::vector<double> Scalars(bool cellScalars, ValueFunction value, double range[2]) const;
#endif

protected:
  vtkTetrahedralMesh();
  ~vtkTetrahedralMesh() override;

private:
  vtkTetrahedralMesh(const vtkTetrahedralMesh&) = delete;
  void operator=(const vtkTetrahedralMesh&) = delete;

  std::vector<std::array<vtkIdType, 4>> Tets; // point ids in increasing order
  std::vector<vtkIdType> CellIds;              // input cell of each kept tetrahedron
  std::vector<double> Points;
  std::vector<uint32_t> Records;
  std::vector<uint32_t> BoundaryFaces;
  double Center[3] = { 0, 0, 0 };
  vtkIdType NumberOfOriginalCells = 0;
};

#ifndef __VTK_WRAP__
#include <cmath>  // For std::isfinite
#include <limits> // For NaN

template <typename ValueFunction>
std::vector<double> vtkTetrahedralMesh::Scalars(bool cellScalars, ValueFunction value, double range[2]) const
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> values(cellScalars ? this->Tets.size() : this->Points.size() / 3, nan);
  range[0] = std::numeric_limits<double>::infinity();
  range[1] = -range[0];
  if (cellScalars)
  {
    for (size_t t = 0; t < this->Tets.size(); ++t)
    {
      const double s = value(this->CellIds[t]);
      if (std::isfinite(s))
      {
        values[t] = s;
        range[0] = std::min(range[0], s);
        range[1] = std::max(range[1], s);
      }
    }
  }
  else
  {
    for (size_t t = 0; t < this->Tets.size(); ++t)
    {
      double s[4];
      bool finite = true;
      for (int k = 0; k < 4; ++k)
      {
        s[k] = value(this->Tets[t][k]);
        finite = finite && std::isfinite(s[k]);
      }
      for (int k = 0; k < 4; ++k)
      {
        if (std::isfinite(s[k]))
        {
          values[this->Tets[t][k]] = s[k];
        }
        if (finite)
        {
          range[0] = std::min(range[0], s[k]);
          range[1] = std::max(range[1], s[k]);
        }
      }
    }
  }
  if (!(range[0] <= range[1]))
  {
    range[0] = 0.0;
    range[1] = 1.0;
  }
  return values;
}
#endif

#endif
