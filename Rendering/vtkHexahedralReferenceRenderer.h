/**
 * @class   vtkHexahedralReferenceRenderer
 * @brief   CPU ground truth: the exact emission-absorption integral through a hexahedral mesh.
 *
 * Input: a vtkUnstructuredGrid of hexahedra with point or cell scalars (chosen with
 * SetInputArrayToProcess(0, ...); by default the active point scalars, else the active
 * cell scalars). Output: a float RGBA vtkImageData of ImageSize pixels, VTK image row
 * order (row 0 at the bottom), premultiplied colour and alpha = 1 - transmittance,
 * for the rays of `Camera` through pixel centres from the near to the far plane.
 *
 * What "exact" means here, in double precision:
 * - traversal: each cell's six faces are intersected as bilinear patches (every
 *   crossing of a non-convex mesh, a camera or near plane inside the mesh);
 * - field: the isoparametric one; the trilinear map is inverted (Newton) at every
 *   sample, not approximated by a straight line in parametric space;
 * - integral: each segment is split where the field crosses a transfer-function node,
 *   and each piece is integrated by adaptive spectral quadrature (8-point
 *   Gauss-Legendre for colour, with the optical depth integrated at the same nodes)
 *   until the estimated error of every pixel channel is within ErrorTolerance;
 *   rays stop once their transmittance is below ErrorTolerance / 1000.
 * The transfer function is the linearised one every HexVolume method uses
 * (vtkLinearizedTransferFunction), with opacity read as extinction per
 * ScalarOpacityUnitDistance.
 *
 * Blend modes (SetBlendMode, the values of vtkVolumeMapper's enum; docs/blend-modes.md):
 * COMPOSITE_BLEND (0, default) is the integral above. MAXIMUM_INTENSITY_BLEND (1) and
 * MINIMUM_INTENSITY_BLEND (2) take the extremum m of the exact field along the ray
 * (probes, then golden-section refinement of every local extremum) and draw
 * (alpha(m) kappa(m), alpha(m)), alpha(s) = clamp(u tau(s), 0, 1);
 * AVERAGE_INTENSITY_BLEND (3) draws grey A / W, A the integral of alpha(s) n(s) and W the
 * length where s is in AverageIPScalarRange; ADDITIVE_BLEND (4) draws grey integral of
 * tau(s) n(s); ISOSURFACE_BLEND (5) composites every crossing of an iso-value of the
 * volume property (GetIsoSurfaceValues()) front to back. n(s) normalizes s by the range of
 * the input array's rendered component (vtkDataArray::GetRange). The integrals use the
 * same adaptive panels as composite mode, split where alpha, tau or the range indicator
 * has a kink. Any other mode is an error and gives an all-zero image.
 *
 * Work is spread over threads with vtkSMPTools (the STDThread back-end, also when
 * VTK's default back-end is Sequential). The mesh and its search structure are kept
 * between updates while the input is unchanged, so a camera move re-traces rays only.
 */
#ifndef vtkHexahedralReferenceRenderer_h
#define vtkHexahedralReferenceRenderer_h

#include "HexVolumeModule.h" // For export macro
#include "vtkImageAlgorithm.h"
#include "vtkLightCollection.h" // For the lights
#include "vtkNew.h"             // For the lights

#include <memory> // For the cache

class vtkCamera;
class vtkLight;
class vtkImageData;
class vtkVolumeProperty;

class HEXVOLUME_EXPORT vtkHexahedralReferenceRenderer : public vtkImageAlgorithm
{
public:
  static vtkHexahedralReferenceRenderer* New();
  vtkTypeMacro(vtkHexahedralReferenceRenderer, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The transfer function (colour, scalar opacity, ScalarOpacityUnitDistance of component 0).
  void SetVolumeProperty(vtkVolumeProperty* property);
  vtkGetObjectMacro(VolumeProperty, vtkVolumeProperty);
  ///@}

  ///@{
  /// The camera whose rays are traced (its clipping range bounds them).
  void SetCamera(vtkCamera* camera);
  vtkGetObjectMacro(Camera, vtkCamera);
  ///@}

  ///@{
  /**
   * Optional window depth per pixel, as an OpenGL depth buffer holds it (values in
   * [0, 1], 1 = nothing drawn; one component, ImageSize pixels): rays stop there, as
   * they stop at opaque geometry in a render window. Null (default): no limit.
   */
  void SetDepthImage(vtkImageData* depth);
  vtkGetObjectMacro(DepthImage, vtkImageData);
  ///@}

  ///@{
  /// Image size in pixels (default 256 x 256).
  vtkSetVector2Macro(ImageSize, int);
  vtkGetVector2Macro(ImageSize, int);
  ///@}

  ///@{
  /// Absolute error allowed per pixel and channel (default 1e-6).
  vtkSetClampMacro(ErrorTolerance, double, 1e-12, 0.1);
  vtkGetMacro(ErrorTolerance, double);
  ///@}

  ///@{
  /// Threads to use; 0 (default) lets vtkSMPTools decide.
  vtkSetClampMacro(NumberOfThreads, int, 0, 4096);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  ///@{
  /// Component of a multi-component array; -1 (default) takes the magnitude.
  vtkSetClampMacro(ScalarComponent, int, -1, 1023);
  vtkGetMacro(ScalarComponent, int);
  ///@}

  ///@{
  /**
   * Blend mode, vtkVolumeMapper's values: COMPOSITE_BLEND (0, default) to ISOSURFACE_BLEND
   * (5). Any other value is reported as an error at update and draws nothing.
   */
  vtkSetMacro(BlendMode, int);
  vtkGetMacro(BlendMode, int);
  ///@}

  ///@{
  /**
   * AVERAGE_INTENSITY_BLEND averages over the parts of the ray where the scalar is in
   * this closed range (vtkVolumeMapper's meaning; default: all).
   */
  vtkSetVector2Macro(AverageIPScalarRange, double);
  vtkGetVectorMacro(AverageIPScalarRange, double, 2);
  ///@}

  ///@{
  /**
   * Lights for shading (the volume property's Shade, in composite and isosurface
   * blending; docs/blend-modes.md), as a renderer's: world coordinates (transformed
   * position and focal point). None (default): one headlight, as vtkRenderer's
   * automatic light.
   */
  void AddLight(vtkLight* light);
  void RemoveAllLights();
  vtkLightCollection* GetLights();
  ///@}

  ///@{
  /// Two-sided lighting, as vtkRenderer's (default on).
  vtkSetMacro(TwoSidedLighting, bool);
  vtkGetMacro(TwoSidedLighting, bool);
  vtkBooleanMacro(TwoSidedLighting, bool);
  ///@}

  /// Seconds the last update spent tracing rays.
  vtkGetMacro(LastRenderTime, double);
  /// Exact field evaluations (trilinear inversions) in the last update.
  vtkGetMacro(NumberOfFieldEvaluations, vtkIdType);
  /// Samples where the Newton inversion did not converge (degenerate cells) in the last update.
  vtkGetMacro(NumberOfInversionFailures, vtkIdType);
  /// Cell crossings whose exit was not found (should be 0 on a valid mesh).
  vtkGetMacro(NumberOfUnclosedCrossings, vtkIdType);

  vtkMTimeType GetMTime() override;

protected:
  vtkHexahedralReferenceRenderer();
  ~vtkHexahedralReferenceRenderer() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  vtkVolumeProperty* VolumeProperty = nullptr;
  vtkCamera* Camera = nullptr;
  vtkImageData* DepthImage = nullptr;
  int ImageSize[2] = { 256, 256 };
  double ErrorTolerance = 1e-6;
  int NumberOfThreads = 0;
  int ScalarComponent = -1;
  int BlendMode = 0;
  double AverageIPScalarRange[2] = { VTK_DOUBLE_MIN, VTK_DOUBLE_MAX };
  vtkNew<vtkLightCollection> Lights;
  bool TwoSidedLighting = true;
  double LastRenderTime = 0.0;
  vtkIdType NumberOfFieldEvaluations = 0;
  vtkIdType NumberOfInversionFailures = 0;
  vtkIdType NumberOfUnclosedCrossings = 0;

  struct Cache;
  std::unique_ptr<Cache> MeshCache;

private:
  vtkHexahedralReferenceRenderer(const vtkHexahedralReferenceRenderer&) = delete;
  void operator=(const vtkHexahedralReferenceRenderer&) = delete;
};

#endif
