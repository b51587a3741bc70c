// Gauss-Legendre rules: known nodes and weights, exactness for degree 2n-1, and
// the expected failure at degree 2n (so the exactness check can fail).
#include "HexVolumeTestUtilities.h"
#include "vtkHexVolumeNumerics.h"

#include <cmath>
#include <cstdlib>

namespace hvn = vtkHexVolumeNumerics;

int TestGaussLegendre(int, char*[])
{
  // Known values.
  const hvn::GaussLegendreRule& r1 = hvn::GetGaussLegendreRule(1);
  HV_CHECK(std::abs(r1.Nodes[0]) < 1e-15 && std::abs(r1.Weights[0] - 2.0) < 1e-15, "n=1");
  const hvn::GaussLegendreRule& r2 = hvn::GetGaussLegendreRule(2);
  HV_CHECK(std::abs(r2.Nodes[1] - 1.0 / std::sqrt(3.0)) < 1e-15 && std::abs(r2.Weights[0] - 1.0) < 1e-15,
    "n=2 node " << r2.Nodes[1]);
  const hvn::GaussLegendreRule& r3 = hvn::GetGaussLegendreRule(3);
  HV_CHECK(std::abs(r3.Nodes[2] - std::sqrt(0.6)) < 1e-15 && std::abs(r3.Nodes[1]) < 1e-16 &&
      std::abs(r3.Weights[1] - 8.0 / 9.0) < 1e-15 && std::abs(r3.Weights[0] - 5.0 / 9.0) < 1e-15,
    "n=3");
  // Published 5-point values (Abramowitz & Stegun, table 25.4).
  const hvn::GaussLegendreRule& r5 = hvn::GetGaussLegendreRule(5);
  HV_CHECK(std::abs(r5.Nodes[4] - 0.906179845938664) < 1e-14 &&
      std::abs(r5.Weights[4] - 0.236926885056189) < 1e-14 &&
      std::abs(r5.Nodes[3] - 0.538469310105683) < 1e-14 &&
      std::abs(r5.Weights[2] - 0.568888888888889) < 1e-14,
    "n=5");

  for (int n = 1; n <= hvn::kMaxQuadratureOrder; ++n)
  {
    const hvn::GaussLegendreRule& rule = hvn::GetGaussLegendreRule(n);
    double weights = 0.0;
    for (int i = 0; i < n; ++i)
    {
      weights += rule.Weights[i];
      HV_CHECK(i == 0 || rule.Nodes[i] > rule.Nodes[i - 1], "nodes ascending, n=" << n);
      HV_CHECK(std::abs(rule.Nodes[i] + rule.Nodes[n - 1 - i]) < 1e-15, "symmetric, n=" << n);
    }
    HV_CHECK(std::abs(weights - 2.0) < 1e-14, "weights sum to 2 for n=" << n << ": " << weights);
    // Exact for x^k, k <= 2n - 1: int_{-1}^{1} x^k = 2/(k+1) for even k, 0 for odd.
    for (int k = 0; k <= 2 * n; ++k)
    {
      double sum = 0.0;
      for (int i = 0; i < n; ++i)
      {
        sum += rule.Weights[i] * std::pow(rule.Nodes[i], k);
      }
      const double exact = k % 2 ? 0.0 : 2.0 / (k + 1);
      const double error = std::abs(sum - exact);
      if (k <= 2 * n - 1)
      {
        HV_CHECK(error < 1e-13, "n=" << n << " degree " << k << " error " << error);
      }
      else
      {
        // Degree 2n is not integrated exactly: error = 2^(2n+1) (n!)^4 / ((2n+1) ((2n)!)^3) * (2n)!.
        HV_CHECK(error > 1e-12, "n=" << n << " degree " << k << " unexpectedly exact: " << error);
      }
    }
  }
  return EXIT_SUCCESS;
}
