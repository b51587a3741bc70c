/**
 * @class   vtkHexVolumeMapper
 * @brief   One volume mapper for an unstructured hexahedral mesh, with every HexVolume method.
 *
 * What an application (or ParaView's representation) puts on a vtkVolume when its
 * users choose the speed/accuracy trade at run time:
 *
 * - QUADRATURE, ADAPTIVE_LINEAR: vtkHexahedralRayCastMapper on the hexahedra
 *   (Gauss-Legendre of QuadratureOrder, or partial pre-integration);
 * - TETRAHEDRA_5, TETRAHEDRA_6: vtkHexahedraToTetrahedra, then vtkTetrahedralRayCastMapper;
 * - REGULAR_POST, REGULAR_PREINTEGRATED: vtkResampleToImage at SampleDimensions (points
 *   outside the mesh masked), then vtkRegularGridRayCastMapper with SampleDistance.
 *
 * The methods, their names, mappers, preprocessing and labels are one table
 * (vtkHexVolumeMethods.def), which the CLI, the benchmark and ParaView's menu read
 * through GetNumberOfMethods(), GetMethodName() and GetMethodLabel().
 *
 * Switching methods keeps what each one has uploaded; the preprocessing filters (the
 * split, the scalar reduction and the resampling) run again only when the input (or
 * their settings) change. Scalars are selected on this mapper as on any VTK volume
 * mapper (point or cell data, by name or id); the resampled grid carries the same
 * array as point data. When the window cannot run the chosen method
 * (IsRenderSupported), the first method of the table that it can run is used, with a
 * warning; when it can run none, nothing is drawn, with an error.
 *
 * Blend modes (SetBlendMode, AverageIPScalarRange; docs/blend-modes.md) are rendered
 * by the hexahedral methods; the others render COMPOSITE_BLEND only and draw nothing,
 * with an error, in any other mode.
 */
#ifndef vtkHexVolumeMapper_h
#define vtkHexVolumeMapper_h

#include "HexVolumeModule.h" // For export macro
#include "vtkUnstructuredGridVolumeMapper.h"

#include <memory> // For the internals

class vtkAbstractVolumeMapper;
class vtkHexahedralRayCastMapper;
class vtkRenderWindow;
class vtkVolumeProperty;
class vtkRegularGridRayCastMapper;
class vtkTetrahedralRayCastMapper;

class HEXVOLUME_EXPORT vtkHexVolumeMapper : public vtkUnstructuredGridVolumeMapper
{
public:
  static vtkHexVolumeMapper* New();
  vtkTypeMacro(vtkHexVolumeMapper, vtkUnstructuredGridVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum Methods
  {
    QUADRATURE = 0,
    ADAPTIVE_LINEAR,
    TETRAHEDRA_5,
    TETRAHEDRA_6,
    REGULAR_POST,
    REGULAR_PREINTEGRATED
  };

  ///@{
  /// The rendering method (default QUADRATURE).
  vtkSetClampMacro(Method, int, QUADRATURE, REGULAR_PREINTEGRATED);
  vtkGetMacro(Method, int);
  void SetMethodToQuadrature() { this->SetMethod(QUADRATURE); }
  void SetMethodToAdaptiveLinear() { this->SetMethod(ADAPTIVE_LINEAR); }
  void SetMethodToTetrahedra5() { this->SetMethod(TETRAHEDRA_5); }
  void SetMethodToTetrahedra6() { this->SetMethod(TETRAHEDRA_6); }
  void SetMethodToRegularPost() { this->SetMethod(REGULAR_POST); }
  void SetMethodToRegularPreIntegrated() { this->SetMethod(REGULAR_PREINTEGRATED); }
  /// How many methods there are (the Methods enum: 0 .. GetNumberOfMethods() - 1).
  static int GetNumberOfMethods();
  /// "quadrature", "adaptive", "tet5", "tet6", "regular-post", "regular-preint";
  /// nullptr for a number that is no method.
  static const char* GetMethodName(int method);
  /// What ParaView's menu shows, e.g. "Hexahedra: Gauss-Legendre quadrature".
  static const char* GetMethodLabel(int method);
  /// One line on what the method computes (help texts).
  static const char* GetMethodDescription(int method);
  /// The method of a name above; -1 if there is none.
  static int GetMethodFromName(const char* name);
  ///@}

  ///@{
  /// Gauss-Legendre points per piece for QUADRATURE, 1..16 (default 4).
  vtkSetClampMacro(QuadratureOrder, int, 1, 16);
  vtkGetMacro(QuadratureOrder, int);
  ///@}

  ///@{
  /**
   * For the hexahedral methods: the absolute error allowed per pixel and channel of the
   * premultiplied RGBA image, 0..0.1 (default 1/512, half an 8-bit step; 0: the fixed
   * rule and whole chords).
   * See vtkHexahedralRayCastMapper::SetErrorTolerance.
   */
  vtkSetClampMacro(ErrorTolerance, double, 0.0, 0.1);
  vtkGetMacro(ErrorTolerance, double);
  ///@}

  ///@{
  /**
   * Blend mode: SetBlendMode (inherited) with the values of vtkVolumeMapper's enum
   * (docs/blend-modes.md). The hexahedral methods render all of COMPOSITE_BLEND (0,
   * default), MAXIMUM_INTENSITY_BLEND, MINIMUM_INTENSITY_BLEND, AVERAGE_INTENSITY_BLEND,
   * ADDITIVE_BLEND and ISOSURFACE_BLEND (5; the values of the volume property's
   * GetIsoSurfaceValues()); the tetrahedral and regular methods render COMPOSITE_BLEND
   * only. A mode the method does not render (or no mode: SLICE_BLEND, unknown values)
   * draws nothing, with one error per change of method or mode.
   * IsBlendModeSupported(method, mode): whether `method` renders `mode`.
   */
  static bool IsBlendModeSupported(int method, int blendMode);
  /// "composite", "maximum", "minimum", "average", "additive", "isosurface";
  /// nullptr for a value that is none of them.
  static const char* GetBlendModeName(int blendMode);
  /// The mode of a name above; -1 if there is none.
  static int GetBlendModeFromName(const char* name);
  ///@}

  ///@{
  /**
   * AVERAGE_INTENSITY_BLEND averages over the parts of the ray where the scalar is in
   * this closed range (default: all); forwarded to the hexahedral methods
   * (vtkHexahedralRayCastMapper::SetAverageIPScalarRange).
   */
  vtkSetVector2Macro(AverageIPScalarRange, double);
  vtkGetVectorMacro(AverageIPScalarRange, double, 2);
  ///@}

  ///@{
  /// Points of the resampled grid for the REGULAR methods (default 128 x 128 x 128).
  vtkSetVector3Macro(SampleDimensions, int);
  vtkGetVector3Macro(SampleDimensions, int);
  ///@}

  ///@{
  /// Ray step of the REGULAR methods, world units; 0 (default): half the smallest grid
  /// spacing for REGULAR_POST, the spacing for REGULAR_PREINTEGRATED.
  vtkSetClampMacro(SampleDistance, double, 0.0, 1e300);
  vtkGetMacro(SampleDistance, double);
  ///@}

  ///@{
  /// Rays stop once their opacity reaches this value (default 0.999).
  vtkSetClampMacro(EarlyRayTerminationOpacity, double, 0.5, 1.0);
  vtkGetMacro(EarlyRayTerminationOpacity, double);
  ///@}

  ///@{
  /// Largest storage block the hexahedral and tetrahedral methods may give one mesh
  /// array, in bytes (default 0: OpenGL's own limit); larger arrays are split over
  /// several blocks (vtkMeshRayCastMapper::SetMaximumBufferSize), and a mesh is refused
  /// only when its blocks are more than the GPU can bind or hold.
  vtkSetClampMacro(MaximumBufferSize, vtkIdType, 0, VTK_ID_MAX);
  vtkGetMacro(MaximumBufferSize, vtkIdType);
  ///@}

  ///@{
  /// Component of a multi-component array; -1 (default) takes the magnitude.
  vtkSetClampMacro(ScalarComponent, int, -1, 1023);
  vtkGetMacro(ScalarComponent, int);
  ///@}

  ///@{
  /**
   * Image sample distance and its auto-adjustment to the allotted render time
   * (vtkMeshRayCastMapper's; defaults 1, 1, 10, on), forwarded to the hexahedral and
   * tetrahedral methods' mappers (the tetrahedral one ignores the distance: one ray per
   * pixel); the regular methods ignore them. GetLastImageSampleDistance(): the active
   * method's last frame's distance (1 for the methods that ignore it).
   */
  vtkSetClampMacro(ImageSampleDistance, int, 1, 32);
  vtkGetMacro(ImageSampleDistance, int);
  vtkSetClampMacro(MinimumImageSampleDistance, int, 1, 32);
  vtkGetMacro(MinimumImageSampleDistance, int);
  vtkSetClampMacro(MaximumImageSampleDistance, int, 1, 32);
  vtkGetMacro(MaximumImageSampleDistance, int);
  vtkSetMacro(AutoAdjustSampleDistances, bool);
  vtkGetMacro(AutoAdjustSampleDistances, bool);
  vtkBooleanMacro(AutoAdjustSampleDistances, bool);
  int GetLastImageSampleDistance();
  ///@}

  ///@{
  /// The mappers behind the methods (their counters say what was uploaded and when).
  vtkHexahedralRayCastMapper* GetHexahedralMapper();
  vtkTetrahedralRayCastMapper* GetTetrahedralMapper();
  vtkRegularGridRayCastMapper* GetRegularGridMapper();
  /// The one the current Method renders with.
  vtkAbstractVolumeMapper* GetActiveMapper();
  ///@}

  ///@{
  /// Of the last frame: rays that lost their way (hexahedral and tetrahedral methods),
  /// GPU bytes of the active method's data per input cell, and the time Render() took.
  vtkIdType GetLastNumberOfLostRays();
  double GetUploadedBytesPerCell();
  /// How often the active method uploaded geometry, scalars and its transfer-function
  /// table (the regular methods' geometry is the grid's scalars: 0 here).
  void GetUploadCounts(int counts[3]);
  vtkGetMacro(LastRenderTime, double);
  ///@}

  /**
   * Whether `window` can run the current Method (1) or not (0; GetSupportMessage()
   * says why). Render() falls back to another method when it cannot.
   */
  int IsRenderSupported(vtkRenderWindow* window, vtkVolumeProperty* property);
  const char* GetSupportMessage();
  /// The method the last Render() drew with (Method, or its fallback; -1 if none).
  vtkGetMacro(LastRenderedMethod, int);

  void Render(vtkRenderer* ren, vtkVolume* vol) override;
  void ReleaseGraphicsResources(vtkWindow* window) override;

protected:
  vtkHexVolumeMapper();
  ~vtkHexVolumeMapper() override;

  int Method = QUADRATURE;
  int QuadratureOrder = 4;
  double ErrorTolerance = 1.0 / 512.0;
  double AverageIPScalarRange[2] = { VTK_DOUBLE_MIN, VTK_DOUBLE_MAX };
  int SampleDimensions[3] = { 128, 128, 128 };
  double SampleDistance = 0.0;
  double EarlyRayTerminationOpacity = 0.999;
  vtkIdType MaximumBufferSize = 0;
  int ScalarComponent = -1;
  int ImageSampleDistance = 1;
  int MinimumImageSampleDistance = 1;
  int MaximumImageSampleDistance = 10;
  bool AutoAdjustSampleDistances = true;
  double LastRenderTime = 0.0;
  int LastRenderedMethod = -1;

  class Internals;
  std::unique_ptr<Internals> Impl;

private:
  vtkHexVolumeMapper(const vtkHexVolumeMapper&) = delete;
  void operator=(const vtkHexVolumeMapper&) = delete;
};

#endif
