/**
 * @class   vtkHexahedralMesh
 * @brief   A hexahedral unstructured grid prepared for ray casting.
 *
 * Built once from a vtkUnstructuredGrid and shared by the reference renderer and
 * the GPU mapper: points in double relative to the mesh centre (so meshes far from
 * the origin keep their precision), eight point ids per cell, the face adjacency
 * (found by hashing each face's sorted point ids), the boundary faces, and each
 * cell's orientation (+1, or -1 for a cell written with left-handed ordering, whose
 * faces then point inwards; 0 for a cell of zero volume). Scalars are set
 * separately (SetScalars), so a new array does not redo the topology.
 *
 * Faces are evaluated in a canonical vertex order (starting at the smallest global
 * point id, then towards its smaller neighbour), so that the two cells sharing a
 * face compute it with the same arithmetic: a ray cannot slip through a crack
 * between them or hit the face twice.
 */
#ifndef vtkHexahedralMesh_h
#define vtkHexahedralMesh_h

#include "HexVolumeModule.h" // For export macro
#include "vtkObject.h"

#include <array>  // For CanonicalFace
#include <vector> // For the arrays

class vtkDataArray;
class vtkUnstructuredGrid;

class HEXVOLUME_EXPORT vtkHexahedralMesh : public vtkObject
{
public:
  static vtkHexahedralMesh* New();
  vtkTypeMacro(vtkHexahedralMesh, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /**
   * Take the hexahedra and voxels of `grid`, and its wedges, pyramids and tetrahedra
   * as collapsed hexahedra (HexahedronCorners). Cells of other types are skipped and
   * counted (GetNumberOfSkippedCells), with one warning; so are, one warning each,
   * cells of zero volume, inverted cells among right-handed ones and twisted cells.
   * Returns false, with an error, when the grid is null or has none of these cells.
   */
  bool Build(vtkUnstructuredGrid* grid);

  /**
   * Scalars of the mesh: a point or cell array (association
   * vtkDataObject::FIELD_ASSOCIATION_POINTS or _CELLS) of the grid given to Build().
   * For several components, `component` selects one; -1 takes the magnitude.
   * Returns false, with an error, on a size mismatch or a bad component.
   */
  bool SetScalars(vtkDataArray* array, int association, int component = -1);

  ///@{
  /// Whether Build() warns about skipped, flat, inverted and twisted cells (default true).
  vtkSetMacro(WarnAboutSkippedCells, bool);
  vtkGetMacro(WarnAboutSkippedCells, bool);
  ///@}

  vtkIdType GetNumberOfCells() const { return static_cast<vtkIdType>(this->Orientation.size()); }
  vtkIdType GetNumberOfPoints() const { return static_cast<vtkIdType>(this->Points.size() / 3); }
  vtkGetMacro(NumberOfSkippedCells, vtkIdType);
  vtkGetMacro(NumberOfBoundaryFaces, vtkIdType);
  /// Cells with negative orientation (left-handed ordering) and with zero volume.
  vtkGetMacro(NumberOfInvertedCells, vtkIdType);
  vtkGetMacro(NumberOfDegenerateCells, vtkIdType);
  /// Cells whose Jacobian changes sign between the centre and a corner (self-intersecting).
  vtkGetMacro(NumberOfTwistedCells, vtkIdType);
  /// Cells left out because a point has a NaN or infinite coordinate (one warning).
  vtkGetMacro(NumberOfNonFiniteCells, vtkIdType);
  /// Scalars that are NaN or infinite (rendered transparent).
  vtkGetMacro(NumberOfNonFiniteScalars, vtkIdType);
  const double* GetCenter() const VTK_SIZEHINT(3) { return this->Center; }
  const double* GetBounds() const VTK_SIZEHINT(6) { return this->Bounds; }
  /// Largest edge of the bounding box.
  double GetSize() const;
  /// True for cell scalars, false for point scalars.
  bool GetCellScalars() const { return this->CellScalars; }
  const double* GetScalarRange() const VTK_SIZEHINT(2) { return this->ScalarRange; }

#ifndef __VTK_WRAP__
  /// Points relative to GetCenter(), 3 per point.
  const std::vector<double>& GetPoints() const { return this->Points; }
  /// 8 point ids per cell, VTK hexahedron order.
  const std::vector<vtkIdType>& GetCellPoints() const { return this->CellPoints; }
  /// 6 per cell: neighbour cell across face f (vtkHexahedron face order), -1 on the
  /// boundary, kCollapsedFace for a face collapsed to an edge or a point.
  const std::vector<vtkIdType>& GetFaceNeighbors() const { return this->FaceNeighbors; }
  static constexpr vtkIdType kCollapsedFace = -2;
  /// 6 per cell: the neighbour's face (0..5) that is face f, or -1 where there is none.
  const std::vector<signed char>& GetNeighborFaces() const { return this->NeighborFaces; }
  /// +1, -1 or 0 per cell.
  const std::vector<signed char>& GetOrientation() const { return this->Orientation; }
  /// Cell id in the input grid of each kept cell.
  const std::vector<vtkIdType>& GetOriginalCellIds() const { return this->OriginalCellIds; }
  /// Scalars per point (point data) or per cell (cell data).
  const std::vector<double>& GetScalars() const { return this->Scalars; }

  /**
   * Canonical order of a face's four corners: order[k] is the position (0..3) in the
   * cell's cyclic face list of canonical corner k; `reversed` tells whether the
   * canonical cycle runs against the cell's (then its normal points the other way).
   */
  static void CanonicalFace(const vtkIdType ids[4], std::array<int, 4>& order, bool& reversed);

  /**
   * The point ids of a face as a set: sorted, distinct, padded with -1 (a triangle
   * written as a quad with a repeated corner has a -1 last; a collapsed face two).
   */
  static std::array<vtkIdType, 4> FaceKey(const vtkIdType ids[4]);

  /**
   * The eight corners (VTK hexahedron order) of a cell of the given type as a
   * hexahedron: voxels reordered, wedges, pyramids and tetrahedra collapsed (repeated
   * points). False for any other type or a wrong number of points.
   */
  static bool HexahedronCorners(int type, vtkIdType npts, const vtkIdType* pts, vtkIdType ids[8]);

  /**
   * Tuple i of `array` as every renderer reads it: a one-component array's value, else
   * component `component`, or the magnitude for -1 (VTK's convention). The caller
   * checks that `component` is below the number of components.
   */
  static double ScalarValue(vtkDataArray* array, vtkIdType i, int component);
#endif

protected:
  vtkHexahedralMesh();
  ~vtkHexahedralMesh() override;

  void BuildAdjacency();
  void WarnAboutBadCells();

  std::vector<double> Points;
  std::vector<vtkIdType> CellPoints;
  std::vector<vtkIdType> FaceNeighbors;
  std::vector<signed char> NeighborFaces;
  std::vector<signed char> Orientation;
  std::vector<vtkIdType> OriginalCellIds;
  std::vector<double> Scalars;
  double Center[3] = { 0, 0, 0 };
  double Bounds[6] = { 0, 0, 0, 0, 0, 0 };
  double ScalarRange[2] = { 0, 0 };
  bool CellScalars = false;
  bool WarnAboutSkippedCells = true;
  vtkIdType NumberOfSkippedCells = 0;
  vtkIdType NumberOfBoundaryFaces = 0;
  vtkIdType NumberOfInvertedCells = 0;
  vtkIdType NumberOfDegenerateCells = 0;
  vtkIdType NumberOfTwistedCells = 0;
  vtkIdType NumberOfNonFiniteCells = 0;
  vtkIdType NumberOfNonFiniteScalars = 0;
  vtkIdType InputNumberOfPoints = 0;
  vtkIdType InputNumberOfCells = 0;

private:
  vtkHexahedralMesh(const vtkHexahedralMesh&) = delete;
  void operator=(const vtkHexahedralMesh&) = delete;
};

#endif
