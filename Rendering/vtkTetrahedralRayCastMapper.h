/**
 * @class   vtkTetrahedralRayCastMapper
 * @brief   GPU ray casting of tetrahedral meshes (Espinha & Celes 2005, "High-quality hardware-based
 *          ray-casting volume rendering using partial pre-integration"): the comparison path.
 *
 * What a renderer that needs tetrahedra does with a hexahedral mesh split by
 * vtkHexahedraToTetrahedra, built as faithfully as the hexahedral mapper so that the
 * comparison is fair: each tetrahedron stores its point ids (sorted) and its four
 * neighbours (32 bytes), each point its position and scalar (16 bytes); the face planes
 * and the linear scalar are computed from the corners as the walk enters a tetrahedron
 * (the thesis stores them: 96 bytes, which at 5*10^4 hexahedra needed more storage
 * blocks than a stage may declare once split; docs/tetrahedral-path.md); rays enter
 * through the boundary faces, leave each tetrahedron by the nearest plane they cross
 * (docs/tetrahedral-path.md), and between front and back scalar every transfer-function node is handled,
 * found with the control-point table (vtkControlPointTable), each piece
 * integrated by partial pre-integration with the psi table. Everything else is shared
 * with vtkHexahedralRayCastMapper through vtkMeshRayCastMapper: boundary crossings per
 * pixel for non-convex meshes, the camera inside the mesh, opaque geometry, scalars
 * relative to their range, and only what changed is uploaded (the counters).
 *
 * The input is a vtkUnstructuredGrid of tetrahedra (vtkTetrahedralMesh); other cells
 * are skipped with a warning, tetrahedra of zero volume too. See docs/tetrahedral-path.md.
 *
 * Composite blending only: for any other BlendMode nothing is drawn, with one error per
 * change of mode (docs/blend-modes.md: the other modes are vtkHexahedralRayCastMapper's).
 */
#ifndef vtkTetrahedralRayCastMapper_h
#define vtkTetrahedralRayCastMapper_h

#include "HexVolumeModule.h" // For export macro
#include "vtkMeshRayCastMapper.h"

#include <memory> // For the internals

class HEXVOLUME_EXPORT vtkTetrahedralRayCastMapper : public vtkMeshRayCastMapper
{
public:
  static vtkTetrahedralRayCastMapper* New();
  vtkTypeMacro(vtkTetrahedralRayCastMapper, vtkMeshRayCastMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Tetrahedra in the uploaded mesh (GetNumberOfCells()).
  vtkIdType GetNumberOfTetrahedra() { return this->GetNumberOfCells(); }
  /**
   * UploadedBytes per cell of the mesh before tetrahedralisation: the input's
   * "OriginalCellId" cell array (vtkHexahedraToTetrahedra) tells how many there were;
   * without it, per tetrahedron.
   */
  double GetUploadedBytesPerOriginalCell() const;

protected:
  vtkTetrahedralRayCastMapper();
  ~vtkTetrahedralRayCastMapper() override;

  bool UploadGeometry(vtkUnstructuredGrid* grid) override;
  bool UploadScalars(vtkDataArray* array, int association) override;
  void UploadTables(vtkLinearizedTransferFunction* transferFunction) override;
  std::string GetShaderDefinitions() override;
  void SetShaderParameters(vtkShaderProgram* program) override;
  unsigned int GetBoundaryMode() const override;
  long long GetNumberOfBoundaryVertices() const override;
  const double* GetMeshCenter() const override;

  class Internals;
  std::unique_ptr<Internals> Impl;

private:
  vtkTetrahedralRayCastMapper(const vtkTetrahedralRayCastMapper&) = delete;
  void operator=(const vtkTetrahedralRayCastMapper&) = delete;
};

#endif
