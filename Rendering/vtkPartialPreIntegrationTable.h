/**
 * @class   vtkPartialPreIntegrationTable
 * @brief   The psi table of partial pre-integration (Moreland & Angel, "A fast high accuracy volume renderer for unstructured data").
 *
 * For a ray piece of length D whose extinction is linear from tau_f to tau_b,
 * psi = int_0^1 exp(-tau_f D x - (tau_b - tau_f) D x^2 / 2) dx. The table samples psi
 * on a Size x Size grid over gamma = tau D / (1 + tau D) in [0, 1] for front and back
 * (docs/partial-pre-integration.md), so it is independent of the transfer function
 * and built once (the mappers share GetDefault(), built once per process). The
 * samples are spaced uniformly in u = 1 - sqrt(1 - gamma) = 1 - 1/sqrt(1 + tau D)
 * rather than in gamma: psi has a square-root singularity at gamma_back = 1, where a
 * uniform gamma grid loses two decimal digits (vtkHexVolumeNumerics::PsiTableCoordinate).
 * Lookups interpolate bilinearly, by hand, exactly as the shaders do.
 */
#ifndef vtkPartialPreIntegrationTable_h
#define vtkPartialPreIntegrationTable_h

#include "HexVolumeModule.h" // For export macro
#include "vtkObject.h"

#include <vector> // For the table

class HEXVOLUME_EXPORT vtkPartialPreIntegrationTable : public vtkObject
{
public:
  static vtkPartialPreIntegrationTable* New();
  /// One table of the default size for the whole process, built on first use.
  static vtkPartialPreIntegrationTable* GetDefault();
  vtkTypeMacro(vtkPartialPreIntegrationTable, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Number of samples along each gamma axis (default 512). Changing it clears the table.
  void SetSize(int size);
  vtkGetMacro(Size, int);
  ///@}

  /// Compute the table if it is not built yet for the current Size.
  void Build();

  /// Bilinear lookup of psi (builds the table on first use).
  double Psi(double tauFrontTimesD, double tauBackTimesD);

  /// psi by adaptive quadrature, to about 1e-13 (the table's entries are checked against it).
  static double ExactPsi(double tauFrontTimesD, double tauBackTimesD);

  /// How many times the table was computed (a rebuild counter for tests).
  vtkGetMacro(BuildCount, int);

  /// Seconds the last Build() took.
  vtkGetMacro(LastBuildTime, double);

#ifndef __VTK_WRAP__
  /// Row-major table, row = back gamma, column = front gamma (built on demand).
  const float* GetTable();
#endif

protected:
  vtkPartialPreIntegrationTable();
  ~vtkPartialPreIntegrationTable() override;

  int Size = 512;
  int BuildCount = 0;
  double LastBuildTime = 0.0;
  std::vector<float> Table;

private:
  vtkPartialPreIntegrationTable(const vtkPartialPreIntegrationTable&) = delete;
  void operator=(const vtkPartialPreIntegrationTable&) = delete;
};

#endif
