/**
 * @class   vtkTetrahedralRayCastMapper
 * @brief   GPU ray casting of tetrahedral meshes (Espinha & Celes 2005): the comparison path.
 *
 * What a renderer that needs tetrahedra does with a hexahedral mesh split by
 * vtkHexahedraToTetrahedra, built as faithfully as the hexahedral mapper so that the
 * comparison is fair: each tetrahedron stores its four face planes, its four neighbours
 * and the gradient form of its linear scalar (96 bytes, appendix C.2); rays enter
 * through the boundary faces, leave each tetrahedron by the nearest plane they cross
 * (C-2), and between front and back scalar every transfer-function node is handled,
 * found with the control-point table (appendix A; vtkControlPointTable), each piece
 * integrated by partial pre-integration with the psi table. Everything else is shared
 * with vtkHexahedralRayCastMapper (vtkHexVolumeRayCastPasses): boundary crossings per
 * pixel for non-convex meshes, the camera inside the mesh, opaque geometry, and only
 * what changed is uploaded (counters below).
 *
 * The input is a vtkUnstructuredGrid of tetrahedra; other cells are skipped with a
 * warning, tetrahedra of zero volume too.
 */
#ifndef vtkTetrahedralRayCastMapper_h
#define vtkTetrahedralRayCastMapper_h

#include "HexVolumeModule.h" // For export macro
#include "vtkUnstructuredGridVolumeMapper.h"

#include <memory> // For the internals

class HEXVOLUME_EXPORT vtkTetrahedralRayCastMapper : public vtkUnstructuredGridVolumeMapper
{
public:
  static vtkTetrahedralRayCastMapper* New();
  vtkTypeMacro(vtkTetrahedralRayCastMapper, vtkUnstructuredGridVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Rays stop once their opacity reaches this value (default 0.999).
  vtkSetClampMacro(EarlyRayTerminationOpacity, double, 0.5, 1.0);
  vtkGetMacro(EarlyRayTerminationOpacity, double);
  ///@}

  ///@{
  /// Largest GPU buffer the mesh may take, in bytes (default 0: OpenGL's own limit).
  /// A mesh that needs more is refused with an error, not drawn.
  vtkSetClampMacro(MaximumBufferSize, vtkIdType, 0, VTK_ID_MAX);
  vtkGetMacro(MaximumBufferSize, vtkIdType);
  ///@}

  ///@{
  /// Stop rays at the depth of opaque geometry already rendered (default on).
  vtkSetMacro(UseDepthBuffer, bool);
  vtkGetMacro(UseDepthBuffer, bool);
  vtkBooleanMacro(UseDepthBuffer, bool);
  ///@}

  ///@{
  /// Component of a multi-component array; -1 (default) takes the magnitude.
  vtkSetClampMacro(ScalarComponent, int, -1, 1023);
  vtkGetMacro(ScalarComponent, int);
  ///@}

  void Render(vtkRenderer* ren, vtkVolume* vol) override;
  void ReleaseGraphicsResources(vtkWindow* window) override;

  ///@{
  /// How many times each kind of data was uploaded.
  vtkGetMacro(GeometryUploadCount, int);
  vtkGetMacro(ScalarUploadCount, int);
  vtkGetMacro(TransferFunctionUploadCount, int);
  ///@}

  /// Bytes of mesh data on the GPU (planes, neighbours, scalar gradients, boundary faces).
  vtkGetMacro(UploadedBytes, vtkIdType);
  vtkGetMacro(NumberOfTetrahedra, vtkIdType);
  /// UploadedBytes per tetrahedron.
  double GetUploadedBytesPerCell() const;
  /**
   * UploadedBytes per cell of the mesh before tetrahedralisation: the input's
   * "OriginalCellId" cell array (vtkHexahedraToTetrahedra) tells how many there were;
   * without it, per tetrahedron.
   */
  double GetUploadedBytesPerOriginalCell() const;

  ///@{
  /// Statistics of the last frame, as for vtkHexahedralRayCastMapper.
  vtkGetMacro(LastNumberOfCrossings, vtkIdType);
  vtkGetMacro(LastNumberOfLostRays, vtkIdType);
  vtkGetMacro(LastNumberOfTruncatedPixels, vtkIdType);
  vtkGetMacro(LastNumberOfCellSegments, vtkIdType);
  vtkGetMacro(LastRenderTime, double);
  ///@}

protected:
  vtkTetrahedralRayCastMapper();
  ~vtkTetrahedralRayCastMapper() override;

  double EarlyRayTerminationOpacity = 0.999;
  vtkIdType MaximumBufferSize = 0;
  bool UseDepthBuffer = true;
  int ScalarComponent = -1;
  int GeometryUploadCount = 0;
  int ScalarUploadCount = 0;
  int TransferFunctionUploadCount = 0;
  vtkIdType UploadedBytes = 0;
  vtkIdType NumberOfTetrahedra = 0;
  vtkIdType NumberOfOriginalCells = 0;
  vtkIdType LastNumberOfCrossings = 0;
  vtkIdType LastNumberOfLostRays = 0;
  vtkIdType LastNumberOfTruncatedPixels = 0;
  vtkIdType LastNumberOfCellSegments = 0;
  double LastRenderTime = 0.0;

  class Internals;
  std::unique_ptr<Internals> Impl;

private:
  vtkTetrahedralRayCastMapper(const vtkTetrahedralRayCastMapper&) = delete;
  void operator=(const vtkTetrahedralRayCastMapper&) = delete;
};

#endif
