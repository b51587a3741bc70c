#include "vtkPartialPreIntegrationTable.h"

#include "vtkHexVolumeNumerics.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkSMPTools.h"
#include "vtkTimerLog.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <vector>

vtkStandardNewMacro(vtkPartialPreIntegrationTable);

vtkPartialPreIntegrationTable::vtkPartialPreIntegrationTable() = default;

vtkPartialPreIntegrationTable* vtkPartialPreIntegrationTable::GetDefault()
{
  // Built once per process (512 x 512 entries, about 0.1 s).
  static vtkNew<vtkPartialPreIntegrationTable> table;
  static std::once_flag built;
  std::call_once(built, [] { table->Build(); });
  return table;
}
vtkPartialPreIntegrationTable::~vtkPartialPreIntegrationTable() = default;

void vtkPartialPreIntegrationTable::SetSize(int size)
{
  size = std::max(size, 2);
  if (size != this->Size)
  {
    this->Size = size;
    this->Table.clear();
    this->Modified();
  }
}

namespace
{
/// Nodes and weights of one composite rule that integrates psi over [0, 1] for every
/// tau D of a table whose largest finite entry is `largestTauD`: 12-point
/// Gauss-Legendre on [0, 2^-M] and on each [2^-m, 2^-(m-1)], m = M..1.
struct PsiTableRule
{
  std::vector<double> Nodes;
  std::vector<double> Weights;

  explicit PsiTableRule(double largestTauD)
  {
    // The first panel: the exponent (below tau D x) at most 1e-3 at its end.
    const int panels = std::max(1, int(std::ceil(std::log2(1000.0 * (1.0 + largestTauD)))));
    const vtkHexVolumeNumerics::GaussLegendreRule& gauss = vtkHexVolumeNumerics::GetGaussLegendreRule(12);
    double x0 = 0.0;
    for (int m = panels; m >= 0; --m)
    {
      const double x1 = std::ldexp(1.0, -m);
      const double h = 0.5 * (x1 - x0);
      for (size_t k = 0; k < gauss.Nodes.size(); ++k)
      {
        this->Nodes.push_back(x0 + h * (gauss.Nodes[k] + 1.0));
        this->Weights.push_back(h * gauss.Weights[k]);
      }
      x0 = x1;
    }
  }
};
}

void vtkPartialPreIntegrationTable::Build()
{
  const size_t n = static_cast<size_t>(this->Size);
  if (this->Table.size() == n * n)
  {
    return;
  }
  const double start = vtkTimerLog::GetUniversalTime();
  // Table coordinate u = i / (n - 1); the last sample is tau D = infinity, psi = 0.
  std::vector<double> tauD(n);
  for (size_t i = 0; i < n; ++i)
  {
    tauD[i] = vtkHexVolumeNumerics::PsiTableTauD(double(i) / double(n - 1));
  }
  // psi(a, b) = int_0^1 exp(-a (x - x^2/2)) exp(-b x^2/2) dx: a factor of the front's
  // depth times one of the back's, so with one rule for every entry the table is the
  // product of a front and a back matrix of samples (n^2 K multiply-adds and 2 n K
  // exponentials instead of n^2 adaptive quadratures, 5-10x faster). One rule serves
  // all: on [x, 2x] the exponent grows at most 4-fold, so wherever the integrand is not
  // negligible it changes by a few units per panel, which 12 points integrate to
  // rounding (TestPartialPreIntegration checks the entries against ExactPsi).
  const PsiTableRule rule(n > 1 ? tauD[n - 2] : 0.0);
  const size_t K = rule.Nodes.size();
  // front[k * n + i] (node-major, so that a row's sums run over contiguous columns);
  // back[j * K + k]. The infinite last sample keeps its zeros.
  std::vector<double> front(K * n, 0.0), back(n * K, 0.0);
  for (size_t i = 0; i + 1 < n; ++i)
  {
    for (size_t k = 0; k < K; ++k)
    {
      const double x = rule.Nodes[k];
      front[k * n + i] = rule.Weights[k] * std::exp(-tauD[i] * (x - 0.5 * x * x));
      back[i * K + k] = std::exp(-tauD[i] * 0.5 * x * x);
    }
  }
  this->Table.assign(n * n, 0.0f);
  float* table = this->Table.data();
  vtkSMPTools::For(0, static_cast<vtkIdType>(n), [&](vtkIdType begin, vtkIdType end) {
    std::vector<double> row(n);
    for (vtkIdType j = begin; j < end; ++j)
    {
      std::fill(row.begin(), row.end(), 0.0);
      for (size_t k = 0; k < K; ++k)
      {
        const double b = back[j * K + k];
        const double* f = front.data() + k * n;
        for (size_t i = 0; i < n; ++i)
        {
          row[i] += f[i] * b;
        }
      }
      std::copy(row.begin(), row.end(), table + j * n);
    }
  });
  ++this->BuildCount;
  this->LastBuildTime = vtkTimerLog::GetUniversalTime() - start;
  this->Modified();
}

const float* vtkPartialPreIntegrationTable::GetTable()
{
  this->Build();
  return this->Table.data();
}

double vtkPartialPreIntegrationTable::Psi(double tauFrontTimesD, double tauBackTimesD)
{
  return vtkHexVolumeNumerics::LookupPsi(this->GetTable(), this->Size, tauFrontTimesD, tauBackTimesD);
}

double vtkPartialPreIntegrationTable::ExactPsi(double tauFrontTimesD, double tauBackTimesD)
{
  return vtkHexVolumeNumerics::ExactPsi(tauFrontTimesD, tauBackTimesD);
}

void vtkPartialPreIntegrationTable::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Size: " << this->Size << "\n";
  os << indent << "Built: " << (this->Table.empty() ? "no" : "yes") << "\n";
  os << indent << "BuildCount: " << this->BuildCount << "\n";
}
