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
 * The frame, the uploads (only what changed: points relative to the mesh centre,
 * 8 point ids and 6 neighbours per cell and the boundary faces when the geometry
 * changes, the scalars when the array does), the counters and the common settings
 * are vtkMeshRayCastMapper's. The integration method and the quadrature order are
 * compiled into the resolve shader (one program per variant, linked once).
 *
 * Needs OpenGL 4.3 (shader storage buffers, image atomics); Mesa's llvmpipe has 4.5.
 * The maths: docs/hexahedral-ray-casting.md.
 */
#ifndef vtkHexahedralRayCastMapper_h
#define vtkHexahedralRayCastMapper_h

#include "HexVolumeModule.h" // For export macro
#include "vtkMeshRayCastMapper.h"

#include <memory> // For the internals

class HEXVOLUME_EXPORT vtkHexahedralRayCastMapper : public vtkMeshRayCastMapper
{
public:
  static vtkHexahedralRayCastMapper* New();
  vtkTypeMacro(vtkHexahedralRayCastMapper, vtkMeshRayCastMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /**
   * Cells the current transfer function gives no extinction anywhere in their scalar
   * range (as of the last render): empty space, crossed without integration.
   */
  vtkIdType GetNumberOfEmptyCells() const;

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

protected:
  vtkHexahedralRayCastMapper();
  ~vtkHexahedralRayCastMapper() override;

  bool UploadGeometry(vtkUnstructuredGrid* grid) override;
  bool UploadScalars(vtkDataArray* array, int association) override;
  void UploadTables(vtkLinearizedTransferFunction* transferFunction) override;
  std::string GetShaderDefinitions() override;
  void SetShaderParameters(vtkShaderProgram* program) override;
  unsigned int GetBoundaryMode() const override;
  long long GetNumberOfBoundaryVertices() const override;
  const double* GetMeshCenter() const override;

  int IntegrationMethod = QUADRATURE;
  int QuadratureOrder = 4;

  class Internals;
  std::unique_ptr<Internals> Impl;

private:
  vtkHexahedralRayCastMapper(const vtkHexahedralRayCastMapper&) = delete;
  void operator=(const vtkHexahedralRayCastMapper&) = delete;
};

#endif
