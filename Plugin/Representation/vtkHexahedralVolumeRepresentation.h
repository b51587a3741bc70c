/**
 * @class   vtkHexahedralVolumeRepresentation
 * @brief   ParaView's "Hexahedral Volume" representation: vtkHexVolumeMapper on the hexahedra.
 *
 * ParaView's unstructured volume representation tetrahedralises its input before any
 * mapper sees it. This one hands the cells to vtkHexVolumeMapper intact: composite
 * inputs are merged, structured grids become hexahedra, ghost cells are dropped; the
 * rest is the unstructured volume representation's set-up (delivery, LOD surface,
 * ordered compositing with redistribution for pvserver/pvbatch under MPI), so the
 * usual colour map and opacity editors, ScalarOpacityUnitDistance and the colouring
 * array apply. Only the mapper differs: SetActiveVolumeMapper() keeps HexVolume's.
 * With Use Data Partitions each rank keeps its piece, and reports its cell of
 * ComputeOrderingBoxes for ParaView to order the ranks by.
 *
 * The method and its settings (the blend mode among them; the iso-values, Shade and the
 * lighting coefficients go to the volume property, as ParaView's image volume
 * representation puts them) are forwarded
 * to vtkHexVolumeMapper; colouring by a
 * vector's component or magnitude (the colour map's vector mode) picks the mapper's
 * ScalarComponent.
 */
#ifndef vtkHexahedralVolumeRepresentation_h
#define vtkHexahedralVolumeRepresentation_h

#include "HexVolumeParaViewModule.h" // For export macro
#include "vtkBoundingBox.h"          // For ComputeOrderingBoxes
#include "vtkNew.h"                  // For the mapper
#include "vtkSmartPointer.h"         // For the grid
#include "vtkUnstructuredGridVolumeRepresentation.h"

#include <vector> // For ComputeOrderingBoxes

class vtkHexVolumeMapper;
class vtkMatrix4x4;
class vtkUnstructuredGrid;

class HEXVOLUMEPARAVIEW_EXPORT vtkHexahedralVolumeRepresentation
  : public vtkUnstructuredGridVolumeRepresentation
{
public:
  static vtkHexahedralVolumeRepresentation* New();
  vtkTypeMacro(vtkHexahedralVolumeRepresentation, vtkUnstructuredGridVolumeRepresentation);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The representation always renders with its vtkHexVolumeMapper; other names are ignored.
  void SetActiveVolumeMapper(const char*) override;

  ///@{
  /// Forwarded to vtkHexVolumeMapper.
  void SetMethod(int method);
  void SetQuadratureOrder(int order);
  void SetErrorTolerance(double tolerance);
  void SetHexVolumeSampleDimensions(int x, int y, int z);
  void SetHexVolumeSampleDistance(double distance);
  void SetEarlyRayTerminationOpacity(double opacity);
  void SetAutoAdjustSampleDistances(int adjust);
  void SetMaximumImageSampleDistance(int distance);
  /// vtkVolumeMapper's blend mode values (ParaView's "Blend Mode").
  void SetBlendMode(int mode);
  void SetAverageIPScalarRange(double lo, double hi);
  ///@}

  ///@{
  /// Forwarded to the volume property (component 0), as vtkImageVolumeRepresentation
  /// forwards them: ParaView's "Shade" and the display's lighting coefficients. The
  /// hexahedral methods shade in the Composite and Isosurface blend modes; the others
  /// do not.
  void SetShade(bool shade);
  void SetAmbient(double ambient);
  void SetDiffuse(double diffuse);
  void SetSpecular(double specular);
  void SetSpecularPower(double power);
  ///@}

  ///@{
  /// The volume property's iso-values (ParaView's "Isosurfaces"), as
  /// vtkImageVolumeRepresentation sets them.
  void SetIsosurfaceValue(int i, double value);
  void SetNumberOfIsosurfaces(int number);
  ///@}

  /// The mapper (its counters say what was uploaded and when).
  vtkHexVolumeMapper* GetHexVolumeMapper();

  ///@{
  /// For information properties (scripts and tests, in any session type): the active
  /// method's upload counts (geometry, scalars, transfer function), the cells this
  /// process renders, and the rays its last frame lost.
  int* GetHexVolumeUploadCounts() VTK_SIZEHINT(3);
  int GetHexVolumeRenderedCells();
  /// Cells marked for the true parametric path by the hexahedral mapper's error control.
  int GetHexVolumeCurvedCells();
  int GetHexVolumeLostRays();
  /// The ray spacing of the last frame (pixels): coarser in ParaView's interactive renders.
  int GetHexVolumeImageSampleDistance();
  /// The mapper's blend mode, and the number of iso-values the volume property has.
  int GetHexVolumeBlendMode();
  int GetHexVolumeNumberOfIsosurfaces();
  /// Whether the volume property shades (its Shade of component 0).
  int GetHexVolumeShade();
  ///@}

  int ProcessViewRequest(vtkInformationRequestKey* request_type, vtkInformation* inInfo,
    vtkInformation* outInfo) override;

#ifndef __VTK_WRAP__
  /**
   * The boxes ParaView is to order the ranks by when each keeps its piece (Use Data
   * Partitions), one per rank from the pieces' boxes (world coordinates): the cells of
   * an axis-aligned partition of the pieces' union, cut by planes through the space
   * between pieces, so that each piece lies in its cell and cells touch where pieces
   * face each other. ParaView orders two boxes only where they touch, so the pieces'
   * own boxes leave pieces apart unordered (composited in rank order, from any view).
   * Invalid boxes (empty pieces) stay invalid. Pieces whose boxes no plane parts (they
   * overlap, or interlock) keep their own boxes, which no order may suit from every
   * view: returns false.
   */
  static bool ComputeOrderingBoxes(
    const std::vector<vtkBoundingBox>& pieces, std::vector<vtkBoundingBox>& cells);
#endif

protected:
  vtkHexahedralVolumeRepresentation();
  ~vtkHexahedralVolumeRepresentation() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  void UpdateMapperParameters() override;

  /**
   * With more than one rank: this rank's cell of ComputeOrderingBoxes over all ranks'
   * pieces (uninitialized for an empty piece, as its bounds are), gathered from every
   * rank. False on one rank.
   */
  bool ComputeOrderingBounds(vtkMatrix4x4* matrix, double bounds[6]);

  vtkNew<vtkHexVolumeMapper> HexVolumeMapper;
  vtkSmartPointer<vtkUnstructuredGrid> Grid;
  int UploadCounts[3] = { 0, 0, 0 };
  // Overlapping pieces are reported once per update of the data, not at every render.
  bool OverlapReported = false;

private:
  vtkHexahedralVolumeRepresentation(const vtkHexahedralVolumeRepresentation&) = delete;
  void operator=(const vtkHexahedralVolumeRepresentation&) = delete;
};

#endif
