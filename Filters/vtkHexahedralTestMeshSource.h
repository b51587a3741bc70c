/**
 * @class   vtkHexahedralTestMeshSource
 * @brief   A genuinely unstructured, non-convex hexahedral mesh with a field tetrahedra get wrong.
 *
 * The built-in default mesh of HexVolume, reused by the tests and the benchmark.
 * A structured block of Resolution[0] x Resolution[1] x Resolution[2] cells is
 * mapped onto a thick annular sector (default: 270 degrees, so rays leave the mesh
 * and re-enter it) or a box, twisted about the z axis (so boundary faces are not
 * planar either), and its interior vertices are jittered (so interior faces are not
 * planar). It is then made unstructured: point ids permuted, cells shuffled, and each
 * cell's corner list rotated by a random symmetry of the cube (orientation kept).
 * InvertOrdering writes every cell with left-handed ordering instead, as many real
 * files do.
 *
 * Point array "Scalar" (the active scalars) and cell array "CellScalar" (the mean of
 * the cell's corners):
 * - Saddle (default): a smooth variation plus SaddleAmplitude * (-1)^(i+j), which
 *   puts a bilinear saddle inside every cell: trilinear interpolation renders it
 *   faithfully, a split into 5 or 6 tetrahedra (piecewise linear) visibly does not;
 * - Polynomial: c0 + c1 x + c2 y + c3 z + c4 xy + c5 xz + c6 yz + c7 xyz in world
 *   coordinates (FieldCoefficients), so a test knows the exact field: linear fields are
 *   reproduced exactly by any hexahedral mesh, trilinear ones by an axis-aligned grid.
 * The same Seed gives the same mesh on every platform.
 */
#ifndef vtkHexahedralTestMeshSource_h
#define vtkHexahedralTestMeshSource_h

#include "HexVolumeModule.h" // For export macro
#include "vtkUnstructuredGridAlgorithm.h"

class HEXVOLUME_EXPORT vtkHexahedralTestMeshSource : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkHexahedralTestMeshSource* New();
  vtkTypeMacro(vtkHexahedralTestMeshSource, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum ShapeType
  {
    ANNULAR_SECTOR = 0,
    BOX = 1
  };
  enum FieldType
  {
    SADDLE = 0,
    POLYNOMIAL = 1
  };

  ///@{
  /// Shape of the mesh (default ANNULAR_SECTOR).
  vtkSetClampMacro(Shape, int, ANNULAR_SECTOR, BOX);
  vtkGetMacro(Shape, int);
  void SetShapeToAnnularSector() { this->SetShape(ANNULAR_SECTOR); }
  void SetShapeToBox() { this->SetShape(BOX); }
  ///@}

  ///@{
  /// Cells along the three structured directions: radial, angular, axial for the
  /// sector; x, y, z for the box (default 6 x 24 x 6).
  vtkSetVector3Macro(Resolution, int);
  vtkGetVector3Macro(Resolution, int);
  ///@}

  ///@{
  /// Sector geometry: radii (0.5, 1), angle in degrees (270), height (0.5).
  vtkSetMacro(InnerRadius, double);
  vtkGetMacro(InnerRadius, double);
  vtkSetMacro(OuterRadius, double);
  vtkGetMacro(OuterRadius, double);
  vtkSetClampMacro(SectorAngle, double, 1.0, 359.0);
  vtkGetMacro(SectorAngle, double);
  vtkSetMacro(Height, double);
  vtkGetMacro(Height, double);
  ///@}

  ///@{
  /// Box geometry (default [0,1]^3).
  vtkSetVector6Macro(BoxBounds, double);
  vtkGetVector6Macro(BoxBounds, double);
  ///@}

  ///@{
  /// Interior vertex jitter, as a fraction of the cell size (default 0.3; below 0.5
  /// keeps every cell valid).
  vtkSetClampMacro(Jitter, double, 0.0, 0.49);
  vtkGetMacro(Jitter, double);
  ///@}

  ///@{
  /// Rotation about the z axis from bottom to top, degrees (default 30).
  vtkSetMacro(Twist, double);
  vtkGetMacro(Twist, double);
  ///@}

  ///@{
  /// Field (default SADDLE), saddle amplitude (0.2) and polynomial coefficients.
  vtkSetClampMacro(Field, int, SADDLE, POLYNOMIAL);
  vtkGetMacro(Field, int);
  void SetFieldToSaddle() { this->SetField(SADDLE); }
  void SetFieldToPolynomial() { this->SetField(POLYNOMIAL); }
  vtkSetMacro(SaddleAmplitude, double);
  vtkGetMacro(SaddleAmplitude, double);
  vtkSetVectorMacro(FieldCoefficients, double, 8);
  vtkGetVectorMacro(FieldCoefficients, double, 8);
  /// The same with eight arguments (for ParaView's client-server wrapping).
  void SetFieldCoefficients(double c0, double c1, double c2, double c3, double c4, double c5, double c6, double c7)
  {
    const double c[8] = { c0, c1, c2, c3, c4, c5, c6, c7 };
    this->SetFieldCoefficients(c);
  }
  ///@}

  ///@{
  /// Make it unstructured (all on by default), and with which random seed.
  vtkSetMacro(PermutePoints, bool);
  vtkGetMacro(PermutePoints, bool);
  vtkBooleanMacro(PermutePoints, bool);
  vtkSetMacro(ShuffleCells, bool);
  vtkGetMacro(ShuffleCells, bool);
  vtkBooleanMacro(ShuffleCells, bool);
  vtkSetMacro(RotateCells, bool);
  vtkGetMacro(RotateCells, bool);
  vtkBooleanMacro(RotateCells, bool);
  vtkSetMacro(Seed, int);
  vtkGetMacro(Seed, int);
  ///@}

  ///@{
  /// Write every cell with left-handed (inverted) corner order (default off).
  vtkSetMacro(InvertOrdering, bool);
  vtkGetMacro(InvertOrdering, bool);
  vtkBooleanMacro(InvertOrdering, bool);
  ///@}

protected:
  vtkHexahedralTestMeshSource();
  ~vtkHexahedralTestMeshSource() override;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int Shape = ANNULAR_SECTOR;
  int Resolution[3] = { 6, 24, 6 };
  double InnerRadius = 0.5;
  double OuterRadius = 1.0;
  double SectorAngle = 270.0;
  double Height = 0.5;
  double BoxBounds[6] = { 0, 1, 0, 1, 0, 1 };
  double Jitter = 0.3;
  double Twist = 30.0;
  int Field = SADDLE;
  double SaddleAmplitude = 0.2;
  double FieldCoefficients[8] = { 0, 1, 0, 0, 0, 0, 0, 0 };
  bool PermutePoints = true;
  bool ShuffleCells = true;
  bool RotateCells = true;
  int Seed = 1;
  bool InvertOrdering = false;

private:
  vtkHexahedralTestMeshSource(const vtkHexahedralTestMeshSource&) = delete;
  void operator=(const vtkHexahedralTestMeshSource&) = delete;
};

#endif
