/**
 * @class   vtkRegularGridRayCastMapper
 * @brief   GPU ray marching of a regular grid (docs/regular-grid-path.md): the other comparison path.
 *
 * What a user of an image-data volume renderer does with a hexahedral mesh: resample it
 * onto a vtkImageData (vtkResampleToImage; points outside the mesh are flagged in its
 * "vtkValidPointMask" array) and march rays through the grid at a constant step,
 * SampleDistance (world units). Rays enter and leave through the grid's box (the
 * interval between the unit cube's front and back faces, computed per pixel). Samples are trilinear, by the hardware's filter of a 3D texture (one float per
 * point, as vtkGPUVolumeRayCastMapper samples its vtkVolumeTexture); a sample with a
 * corner outside the mesh (or at a non-finite scalar) is empty, so the resampled volume
 * has no material where the mesh has none. Scalars and transfer-function nodes reach the
 * GPU relative to the data range, (s - min) / (max - min) computed in double, so that a
 * narrow range far from zero (width 1e-6 at 1) renders as well as a range of width 1.
 *
 * - POST classification: the transfer function at each sample, the step's
 *   opacity 1 - exp(-tau h) with tau = opacity / ScalarOpacityUnitDistance (not the
 *   opacity scaled linearly with the step, which is wrong for large steps).
 * - PREINTEGRATED (Röttger, Kraus & Ertl, "Hardware-accelerated volume and isosurface
 *   rendering based on cell-projection"): each step's RGBA from vtkPreIntegrationTable3D,
 *   indexed by front scalar, back scalar and step length, exact for a scalar linear
 *   along the step, looked up trilinearly in a 3D texture; the table is rebuilt
 *   (incrementally) when the transfer function changes, not when the camera moves.
 *
 * The transfer function is the one every HexVolume method uses. Point scalars only
 * (selected as usual; ScalarComponent picks a component of a vector array, or its
 * magnitude); the grid's direction matrix is taken as the identity. A grid with more
 * points a side than this OpenGL's largest 3D texture is refused with an error. It
 * shares the passes, the transfer-function table and the psi table with the mesh
 * mappers (vtkMeshRayCastMapper) by composition: its input is image data.
 *
 * Composite blending only: for any other BlendMode (vtkVolumeMapper's) nothing is
 * drawn, with one error per change of mode (docs/blend-modes.md: the other modes are
 * vtkHexahedralRayCastMapper's).
 */
#ifndef vtkRegularGridRayCastMapper_h
#define vtkRegularGridRayCastMapper_h

#include "HexVolumeModule.h" // For export macro
#include "vtkVolumeMapper.h"

#include <memory> // For the internals

class vtkImageData;
class vtkRenderWindow;
class vtkVolumeProperty;
class vtkPreIntegrationTable3D;

class HEXVOLUME_EXPORT vtkRegularGridRayCastMapper : public vtkVolumeMapper
{
public:
  static vtkRegularGridRayCastMapper* New();
  vtkTypeMacro(vtkRegularGridRayCastMapper, vtkVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum Classifications
  {
    POST = 0,
    PREINTEGRATED = 1
  };

  ///@{
  /// How samples are turned into colour (default POST).
  vtkSetClampMacro(Classification, int, POST, PREINTEGRATED);
  vtkGetMacro(Classification, int);
  void SetClassificationToPost() { this->SetClassification(POST); }
  void SetClassificationToPreIntegrated() { this->SetClassification(PREINTEGRATED); }
  ///@}

  ///@{
  /// Step length in world units (default 0: half the smallest grid spacing).
  vtkSetClampMacro(SampleDistance, double, 0.0, 1e300);
  vtkGetMacro(SampleDistance, double);
  ///@}

  ///@{
  /// Rays stop once their opacity reaches this value (default 0.999).
  vtkSetClampMacro(EarlyRayTerminationOpacity, double, 0.5, 1.0);
  vtkGetMacro(EarlyRayTerminationOpacity, double);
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

  /// The 3D pre-integration table (resolution settings; built on demand).
  vtkPreIntegrationTable3D* GetPreIntegrationTable();

  /**
   * Whether this mapper can render in `window` (an OpenGL window with OpenGL 4.3);
   * 1 or 0, as vtkGPUVolumeRayCastMapper's. GetSupportMessage() says why not.
   */
  virtual int IsRenderSupported(vtkRenderWindow* window, vtkVolumeProperty* property);
  const char* GetSupportMessage() const;

  void Render(vtkRenderer* ren, vtkVolume* vol) override;
  void ReleaseGraphicsResources(vtkWindow* window) override;

  ///@{
  /// Uploads and table builds so far, bytes of the grid on the GPU, the last frame's time.
  vtkGetMacro(ScalarUploadCount, int);
  vtkGetMacro(TransferFunctionUploadCount, int);
  vtkGetMacro(TableBuildCount, int);
  vtkGetMacro(LastTableBuildTime, double);
  vtkGetMacro(UploadedBytes, vtkIdType);
  vtkGetMacro(LastRenderTime, double);
  ///@}

protected:
  vtkRegularGridRayCastMapper();
  ~vtkRegularGridRayCastMapper() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;

  int Classification = POST;
  double SampleDistance = 0.0;
  double EarlyRayTerminationOpacity = 0.999;
  bool UseDepthBuffer = true;
  int ScalarComponent = -1;
  int ScalarUploadCount = 0;
  int TransferFunctionUploadCount = 0;
  int TableBuildCount = 0;
  double LastTableBuildTime = 0.0;
  vtkIdType UploadedBytes = 0;
  double LastRenderTime = 0.0;

  class Internals;
  std::unique_ptr<Internals> Impl;

private:
  vtkRegularGridRayCastMapper(const vtkRegularGridRayCastMapper&) = delete;
  void operator=(const vtkRegularGridRayCastMapper&) = delete;
};

#endif
