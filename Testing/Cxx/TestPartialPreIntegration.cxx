// The psi table against direct integration, its limits, and the partial
// pre-integration formula against a brute-force ray integral.
#include "HexVolumeTestUtilities.h"
#include "vtkHexVolumeNumerics.h"
#include "vtkNew.h"
#include "vtkPartialPreIntegrationTable.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>

namespace hvn = vtkHexVolumeNumerics;

namespace
{
// psi by composite Simpson with many intervals: independent of ExactPsi.
double SimpsonPsi(double a, double b, int n = 20000)
{
  auto f = [a, b](double x) { return std::exp(-a * x - (b - a) * 0.5 * x * x); };
  double sum = f(0.0) + f(1.0);
  for (int i = 1; i < n; ++i)
  {
    sum += (i % 2 ? 4.0 : 2.0) * f(double(i) / n);
  }
  return sum / (3.0 * n);
}
}

int TestPartialPreIntegration(int, char*[])
{
  // ExactPsi against the closed form with erf where it is well conditioned (b > a).
  for (double a : { 0.0, 0.3, 1.0, 2.5 })
  {
    for (double k : { 0.5, 1.0, 4.0 })
    {
      const double b = a + k;
      const double z = std::sqrt(k / 2.0);
      const double closed = std::exp(a * a / (2.0 * k)) * std::sqrt(M_PI / (2.0 * k)) *
        (std::erf(z * (1.0 + a / k)) - std::erf(z * a / k));
      const double exact = hvn::ExactPsi(a, b);
      HV_CHECK(std::abs(exact - closed) < 1e-12, "ExactPsi(" << a << "," << b << ") = " << exact << " vs erf form " << closed);
    }
  }
  // ... and against Simpson elsewhere (including decreasing extinction, b < a).
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int i = 0; i < 200; ++i)
  {
    const double a = 30.0 * uniform(rng) * uniform(rng);
    const double b = 30.0 * uniform(rng) * uniform(rng);
    const double e = std::abs(hvn::ExactPsi(a, b) - SimpsonPsi(a, b));
    HV_CHECK(e < 1e-10, "ExactPsi(" << a << "," << b << ") off Simpson by " << e);
  }

  // Limits: tau D -> 0 gives psi -> 1 (psi = 1 - (2a + b)/6 + O(tau D^2));
  // large tau D gives psi ~ 1 / (tau_f D).
  for (double small : { 1e-3, 1e-6, 1e-9 })
  {
    const double psi = hvn::ExactPsi(small, 2.0 * small);
    HV_CHECK(std::abs(psi - (1.0 - (2.0 * small + 2.0 * small) / 6.0)) < 10 * small * small,
      "small tau D " << small << ": psi " << psi);
  }
  for (double large : { 1e3, 1e5, 1e8 })
  {
    const double psi = hvn::ExactPsi(large, large);
    HV_CHECK(std::abs(psi * large - 1.0) < 2.0 / large + 1e-9, "large tau D " << large << ": psi*tauD " << psi * large);
  }
  HV_CHECK(hvn::ExactPsi(INFINITY, 1.0) == 0.0 && hvn::ExactPsi(0.0, 0.0) == 1.0, "psi at the ends");

  // The table: bilinear lookups against direct integration at random points.
  vtkNew<vtkPartialPreIntegrationTable> table;
  table->SetSize(512);
  // Its entries (one composite rule for all, as a matrix product) against ExactPsi at
  // every 3rd column and 5th row: within a float's rounding.
  {
    const int n = table->GetSize();
    const float* entries = table->GetTable();
    double worstEntry = 0.0;
    for (int j = 0; j < n; j += 5)
    {
      for (int i = 0; i < n; i += 3)
      {
        const double exact =
          hvn::ExactPsi(hvn::PsiTableTauD(double(i) / (n - 1)), hvn::PsiTableTauD(double(j) / (n - 1)));
        const double e = std::abs(double(entries[j * n + i]) - exact);
        worstEntry = std::max(worstEntry, exact > 0.0 ? e / exact : e);
        HV_CHECK(exact > 0.0 || entries[j * n + i] == 0.0f, "table entry (" << i << ", " << j << ") not 0");
      }
    }
    std::cout << "psi table entries against ExactPsi: largest relative difference " << worstEntry << "\n";
    HV_CHECK(worstEntry <= 1.2e-7, "psi table entries off ExactPsi by " << worstEntry << " (relative)");
  }
  double worst = 0.0, worstA = 0, worstB = 0, worstModerate = 0.0;
  for (int i = 0; i < 4000; ++i)
  {
    // Half with gamma = tau D / (1 + tau D) uniform, half with tau D log-uniform in [1e-4, 1e6].
    const double gf = uniform(rng), gb = uniform(rng);
    const double a = i % 2 ? gf / (1.0 - gf) : std::pow(10.0, -4.0 + 10.0 * gf);
    const double b = i % 2 ? gb / (1.0 - gb) : std::pow(10.0, -4.0 + 10.0 * gb);
    const double e = std::abs(table->Psi(a, b) - hvn::ExactPsi(a, b));
    if (a <= 1e3 && b <= 1e3)
    {
      worstModerate = std::max(worstModerate, e);
    }
    if (e > worst)
    {
      worst = e;
      worstA = a;
      worstB = b;
    }
  }
  std::cout << "psi table 512^2: max |lookup - exact| = " << worst << " at (" << worstA << ", " << worstB
            << "); for tau D <= 1e3: " << worstModerate << "\n";
  // Beyond tau D ~ 1e3 the last table cells span up to infinity; psi is below 2e-3 there.
  HV_CHECK(worst < 5e-4, "psi table error " << worst << " at (" << worstA << ", " << worstB << ")");
  HV_CHECK(worstModerate < 2e-5, "psi table error for tau D <= 1e3: " << worstModerate);
  HV_CHECK(std::abs(table->Psi(0.0, 0.0) - 1.0) < 1e-7, "table psi(0,0)");
  HV_CHECK(table->Psi(1e12, 1e12) < 1e-5, "table psi(inf)");
  HV_CHECK(table->GetBuildCount() == 1, "table built once: " << table->GetBuildCount());
  table->Psi(0.3, 0.4);
  HV_CHECK(table->GetBuildCount() == 1, "no rebuild on lookup");

  // The partial pre-integration formula is exact for linear kappa and tau.
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(0.0, 0.9, 0.2, 0.1);
  color->AddRGBPoint(1.0, 0.1, 0.6, 1.0);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0.0, 0.5);
  opacity->AddPoint(1.0, 3.0);
  const hvtest::DirectTransferFunction tf{ color, opacity, 1.0 };
  for (double D : { 0.01, 0.5, 2.0 })
  {
    const double truthLength = D;
    const auto truth = hvtest::BruteForceIntegral([D](double x) { return x / D; }, truthLength, {}, tf, 64);
    const hvn::Vec3<double> kf(0.9, 0.2, 0.1), kb(0.1, 0.6, 1.0);
    const double tauF = 0.5, tauB = 3.0;
    const hvn::PieceResult<double> r =
      hvn::PartialPreIntegration(kf, kb, tauF, tauB, D, hvn::ExactPsi(tauF * D, tauB * D));
    const double e = std::max(std::max(std::abs(r.Color.x - truth[0]), std::abs(r.Color.y - truth[1])),
      std::max(std::abs(r.Color.z - truth[2]), std::abs(1.0 - r.Transmittance - truth[3])));
    HV_CHECK(e < 1e-12, "partial pre-integration, D = " << D << ": error " << e);
  }
  return EXIT_SUCCESS;
}
