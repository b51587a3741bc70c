/**
 * @class   vtkLinearizedTransferFunction
 * @brief   A volume property's colour and opacity as one piecewise-linear table.
 *
 * Every HexVolume method integrates the same transfer function: nodes
 * (s_i, kappa_i = RGB, tau_i) sorted by scalar, linear in s between nodes, constant
 * beyond the first and last node. Build() samples the vtkVolumeProperty the way VTK
 * evaluates it (colour in its own colour space, midpoint and sharpness honoured,
 * clamping or not) and inserts nodes until linear interpolation between nodes is
 * within Tolerance of VTK's evaluation, so that the methods that need linear pieces
 * (partial pre-integration, the exact polynomial optical depth, the pre-integration
 * tables) are exact for what they are given.
 *
 * Convention (that of VTK's unstructured-grid volume mappers): the scalar opacity
 * value alpha is an extinction coefficient per ScalarOpacityUnitDistance u, so
 * tau(s) = alpha(s) / u and kappa(s) = colour(s). Discontinuities (duplicate nodes,
 * clamping off at the ends) become two nodes at the same scalar.
 */
#ifndef vtkLinearizedTransferFunction_h
#define vtkLinearizedTransferFunction_h

#include "HexVolumeModule.h" // For export macro
#include "vtkObject.h"

#include <vector> // For the node arrays

#ifndef __VTK_WRAP__
#include "vtkHexVolumeNumerics.h" // For TransferFunctionView
#endif

class vtkVolumeProperty;

class HEXVOLUME_EXPORT vtkLinearizedTransferFunction : public vtkObject
{
public:
  static vtkLinearizedTransferFunction* New();
  vtkTypeMacro(vtkLinearizedTransferFunction, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /**
   * Sample component `component` of the property. Returns false (with an error)
   * for a null property. Marks the object modified only when the table changes, so
   * that tables built from it are rebuilt only when the transfer function changed.
   */
  bool Build(vtkVolumeProperty* property, int component = 0);

  ///@{
  /**
   * Largest deviation allowed between the linear table and VTK's evaluation, in
   * colour units (0..1) and in opacity-value units, at points inside each interval.
   * Default 1e-3.
   */
  vtkSetClampMacro(Tolerance, double, 1e-7, 0.5);
  vtkGetMacro(Tolerance, double);
  ///@}

  ///@{
  /**
   * Cap on the number of nodes (default 1024); reaching it leaves the deviation
   * above Tolerance and issues a warning.
   */
  vtkSetClampMacro(MaximumNumberOfNodes, int, 2, 1 << 20);
  vtkGetMacro(MaximumNumberOfNodes, int);
  ///@}

  int GetNumberOfNodes() const { return static_cast<int>(this->Scalars.size()); }
  double GetNodeScalar(int i) const { return this->Scalars[i]; }
  void GetNodeColor(int i, double rgb[3]) const;
  double GetNodeOpacity(int i) const { return this->Opacities[i]; }
  double GetNodeExtinction(int i) const { return this->Extinctions[i]; }

  /// ScalarOpacityUnitDistance used by the last Build().
  vtkGetMacro(UnitDistance, double);

  /// Largest deviation from VTK's evaluation found at the probe points of the last Build().
  vtkGetMacro(MaximumDeviation, double);

  /// Colour and extinction at s (right-continuous at steps), as every method sees them.
  void Evaluate(double s, double rgb[3], double* tau) const;

  /// True when no node has a positive extinction: every ray is transparent.
  bool IsTransparent() const;

  /**
   * Whether the extinction is positive anywhere in [lo, hi] (the table is piecewise
   * linear between its nodes and constant beyond its ends). False: a stretch of ray
   * whose scalars stay in [lo, hi] is empty space, and skipping it is exact.
   */
  bool HasExtinctionIn(double lo, double hi) const;

  /**
   * Set `target` to the medium of `source` in the opacity convention of VTK's image
   * ray caster (vtkGPUVolumeRayCastMapper reads opacity as 1 - exp(-tau u)): the same
   * colour function, the opacity alpha_img(s) = 1 - exp(-alpha(s)) sampled at 257
   * points over [lo, hi], the same unit distance, linear interpolation
   * (docs/optical-model.md). Every comparison with that mapper goes through this.
   */
  static void ToImageMapperConvention(vtkVolumeProperty* source, double lo, double hi, vtkVolumeProperty* target);

  /// Range [first node, last node]; (0, 0) for an empty table.
  void GetScalarRange(double range[2]) const;

#ifndef __VTK_WRAP__
  /// The table for the integrators (valid until the next Build()).
  vtkHexVolumeNumerics::TransferFunctionView<double> GetView() const;
  /// The same table in float, as the GPU sees it.
  vtkHexVolumeNumerics::TransferFunctionView<float> GetFloatView() const;
  const std::vector<double>& GetScalars() const { return this->Scalars; }
  const std::vector<double>& GetColors() const { return this->Colors; }
  const std::vector<double>& GetExtinctions() const { return this->Extinctions; }
  /**
   * The table as the shaders read it: per node (s, tau, r, g, b) in float, with the
   * scalar given as (s - origin) * scale, computed in double, so that it keeps its
   * precision next to scalars uploaded the same way (a data range of width 1e-6 at 1).
   */
  std::vector<float> GetShaderTable(double origin = 0.0, double scale = 1.0) const;
#endif

protected:
  vtkLinearizedTransferFunction();
  ~vtkLinearizedTransferFunction() override;

  double Tolerance = 1e-3;
  int MaximumNumberOfNodes = 1024;
  double UnitDistance = 1.0;
  double MaximumDeviation = 0.0;

  std::vector<double> Scalars;
  std::vector<double> Colors; // 3 per node
  std::vector<double> Opacities;
  std::vector<double> Extinctions;
  std::vector<float> FloatScalars;
  std::vector<float> FloatColors;
  std::vector<float> FloatExtinctions;

private:
  vtkLinearizedTransferFunction(const vtkLinearizedTransferFunction&) = delete;
  void operator=(const vtkLinearizedTransferFunction&) = delete;
};

#endif
