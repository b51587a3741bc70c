/**
 * @class   vtkHexahedralRayCastMapper
 * @brief   GPU ray casting of unstructured hexahedral meshes, with the trilinear field.
 *
 * A vtkUnstructuredGridVolumeMapper (OpenGL2) that ray-casts the hexahedra
 * themselves, without splitting them into tetrahedra:
 *
 * 1. Boundary pass: every boundary face is rasterised (a geometry shader covers the
 *    screen footprint of its bilinear patch); per pixel the exact ray / patch
 *    intersection is computed and every crossing, entering or leaving the mesh, is
 *    appended to a per-pixel list (shader storage + atomics).
 * 2. Resolve pass: per pixel, the crossings are sorted; from each entry the ray walks
 *    from cell to cell through the face adjacency (the exit of a cell is the nearest
 *    hit on its other five bilinear faces; a shared face is evaluated in a canonical
 *    vertex order, so the walk is watertight), and each cell segment is integrated:
 *    the trilinear field along the segment is a cubic, split at its critical points and
 *    at every transfer-function node it crosses, and each piece is integrated by
 *    Gauss-Legendre quadrature (QuadratureOrder points, exact optical depth) or by
 *    partial pre-integration (AdaptiveLinear). The shader steps are those of
 *    vtkHexVolumeNumerics.h, whose float instantiation is tested on the CPU.
 *    Rays that leave a non-convex mesh continue at its next entry; a ray that starts
 *    inside the mesh (camera or near plane inside) finds its first cell by walking
 *    back from its first crossing; rays stop at opaque geometry already drawn (depth
 *    buffer) and once their opacity reaches EarlyRayTerminationOpacity.
 *
 * The transfer function is the one every HexVolume method uses
 * (vtkLinearizedTransferFunction: opacity = extinction per ScalarOpacityUnitDistance).
 *
 * Only what changed is sent to the GPU: the mesh (points relative to the mesh centre,
 * 8 point ids and 6 neighbours per cell, boundary faces) when the input geometry
 * changes, the scalars when the array changes, the transfer-function table when the
 * property changes; a camera move uploads nothing. The counters below say so, and
 * GetUploadedBytes() what the mesh costs on the GPU.
 *
 * Needs OpenGL 4.3 (shader storage buffers, image atomics); Mesa's llvmpipe has 4.5.
 */
#ifndef vtkHexahedralRayCastMapper_h
#define vtkHexahedralRayCastMapper_h

#include "HexVolumeModule.h" // For export macro
#include "vtkUnstructuredGridVolumeMapper.h"

#include <memory> // For the internals

class HEXVOLUME_EXPORT vtkHexahedralRayCastMapper : public vtkUnstructuredGridVolumeMapper
{
public:
  static vtkHexahedralRayCastMapper* New();
  vtkTypeMacro(vtkHexahedralRayCastMapper, vtkUnstructuredGridVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum IntegrationMethods
  {
    QUADRATURE = 0,
    ADAPTIVE_LINEAR = 1
  };

  ///@{
  /// How each piece of a cell segment is integrated (default QUADRATURE).
  vtkSetClampMacro(IntegrationMethod, int, QUADRATURE, ADAPTIVE_LINEAR);
  vtkGetMacro(IntegrationMethod, int);
  void SetIntegrationMethodToQuadrature() { this->SetIntegrationMethod(QUADRATURE); }
  void SetIntegrationMethodToAdaptiveLinear() { this->SetIntegrationMethod(ADAPTIVE_LINEAR); }
  ///@}

  ///@{
  /// Gauss-Legendre points per piece for QUADRATURE, 1..16 (default 4).
  vtkSetClampMacro(QuadratureOrder, int, 1, 16);
  vtkGetMacro(QuadratureOrder, int);
  ///@}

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
  /// How many times each kind of data was uploaded (or the psi table built).
  vtkGetMacro(GeometryUploadCount, int);
  vtkGetMacro(ScalarUploadCount, int);
  vtkGetMacro(TransferFunctionUploadCount, int);
  vtkGetMacro(PsiTableUploadCount, int);
  ///@}

  /// Bytes of mesh data resident on the GPU (points, cells, neighbours, scalars, boundary faces).
  vtkGetMacro(UploadedBytes, vtkIdType);
  /// UploadedBytes per hexahedron.
  double GetUploadedBytesPerCell() const;
  /// Hexahedra in the uploaded mesh.
  vtkGetMacro(NumberOfCells, vtkIdType);

  ///@{
  /// Statistics of the last frame: boundary crossings recorded, rays that lost their
  /// way (no exit found; 0 on a valid mesh), pixels with more crossings than the
  /// resolve pass keeps, rays cut by the step limit, cell segments integrated (summed
  /// over all rays: the work of the frame), and the time Render() took.
  vtkGetMacro(LastNumberOfCrossings, vtkIdType);
  vtkGetMacro(LastNumberOfLostRays, vtkIdType);
  vtkGetMacro(LastNumberOfTruncatedPixels, vtkIdType);
  vtkGetMacro(LastNumberOfStepLimitHits, vtkIdType);
  vtkGetMacro(LastNumberOfCellSegments, vtkIdType);
  vtkGetMacro(LastRenderTime, double);
  ///@}

protected:
  vtkHexahedralRayCastMapper();
  ~vtkHexahedralRayCastMapper() override;

  int IntegrationMethod = QUADRATURE;
  int QuadratureOrder = 4;
  double EarlyRayTerminationOpacity = 0.999;
  vtkIdType MaximumBufferSize = 0;
  bool UseDepthBuffer = true;
  int ScalarComponent = -1;

  int GeometryUploadCount = 0;
  int ScalarUploadCount = 0;
  int TransferFunctionUploadCount = 0;
  int PsiTableUploadCount = 0;
  vtkIdType UploadedBytes = 0;
  vtkIdType NumberOfCells = 0;
  vtkIdType LastNumberOfCrossings = 0;
  vtkIdType LastNumberOfLostRays = 0;
  vtkIdType LastNumberOfTruncatedPixels = 0;
  vtkIdType LastNumberOfStepLimitHits = 0;
  vtkIdType LastNumberOfCellSegments = 0;
  double LastRenderTime = 0.0;

  class Internals;
  std::unique_ptr<Internals> Impl;

private:
  vtkHexahedralRayCastMapper(const vtkHexahedralRayCastMapper&) = delete;
  void operator=(const vtkHexahedralRayCastMapper&) = delete;
};

#endif
