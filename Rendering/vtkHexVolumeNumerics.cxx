#include "vtkHexVolumeNumerics.h"

#include <array>
#include <memory>
#include <mutex>
#include <stdexcept>

namespace vtkHexVolumeNumerics
{
const int kCornerParametric[8][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 },
  { 0, 0, 1 }, { 1, 0, 1 }, { 1, 1, 1 }, { 0, 1, 1 } };

// vtkHexahedron's faces: r=0, r=1, s=0, s=1, t=0, t=1.
const int kHexFaces[6][4] = { { 0, 4, 7, 3 }, { 1, 2, 6, 5 }, { 0, 1, 5, 4 }, { 3, 7, 6, 2 },
  { 0, 3, 2, 1 }, { 4, 5, 6, 7 } };

namespace
{
// Legendre polynomial P_n(x) and its derivative by the three-term recurrence.
void Legendre(int n, double x, double& p, double& dp)
{
  double p0 = 1.0;
  double p1 = x;
  if (n == 0)
  {
    p = 1.0;
    dp = 0.0;
    return;
  }
  for (int k = 2; k <= n; ++k)
  {
    const double pk = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
    p0 = p1;
    p1 = pk;
  }
  p = p1;
  dp = n * (x * p1 - p0) / (x * x - 1.0);
}
}

GaussLegendreRule::GaussLegendreRule(int n)
  : Nodes(static_cast<size_t>(n))
  , Weights(static_cast<size_t>(n))
{
  if (n < 1)
  {
    throw std::invalid_argument("GaussLegendreRule: n must be >= 1");
  }
  // Roots of P_n by Newton from the Tricomi-style initial guess; symmetric pairs.
  for (int i = 0; i < (n + 1) / 2; ++i)
  {
    double x = std::cos(M_PI * (i + 0.75) / (n + 0.5));
    double p = 0.0, dp = 1.0;
    for (int it = 0; it < 100; ++it)
    {
      Legendre(n, x, p, dp);
      const double dx = p / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16)
      {
        break;
      }
    }
    Legendre(n, x, p, dp);
    const double w = 2.0 / ((1.0 - x * x) * dp * dp);
    // Ascending order: node i is -x, node n-1-i is +x.
    this->Nodes[i] = -x;
    this->Nodes[n - 1 - i] = x;
    this->Weights[i] = w;
    this->Weights[n - 1 - i] = w;
  }
  if (n % 2 == 1)
  {
    this->Nodes[n / 2] = 0.0; // exact centre node
  }
}

double GaussLegendreErrorFactor(int n)
{
  const double m = double(std::max(n, 1));
  return std::exp(4.0 * std::lgamma(m + 1.0) - std::log(2.0 * m + 1.0) - 2.0 * std::lgamma(2.0 * m + 1.0));
}

const GaussLegendreRule& GetGaussLegendreRule(int n)
{
  static std::array<std::unique_ptr<GaussLegendreRule>, 65> rules;
  static std::mutex mutex;
  if (n < 1 || n > 64)
  {
    throw std::invalid_argument("GetGaussLegendreRule: n must be in [1, 64]");
  }
  std::lock_guard<std::mutex> lock(mutex);
  if (!rules[n])
  {
    rules[n].reset(new GaussLegendreRule(n));
  }
  return *rules[n];
}

namespace
{
struct PsiIntegrand
{
  double A;
  double B;
  double operator()(double x) const { return std::exp(-this->A * x - (this->B - this->A) * 0.5 * x * x); }
};

double GaussOnInterval(const PsiIntegrand& f, double x0, double x1, const GaussLegendreRule& rule)
{
  const double h = 0.5 * (x1 - x0);
  double sum = 0.0;
  for (size_t i = 0; i < rule.Nodes.size(); ++i)
  {
    sum += rule.Weights[i] * f(x0 + h * (rule.Nodes[i] + 1.0));
  }
  return h * sum;
}

// The integrand decreases monotonically (its exponent has derivative
// (1-x) a + x b >= 0), so an interval whose left value is negligible is dropped.
double AdaptivePsi(const PsiIntegrand& f, double x0, double x1, double whole, int depth,
  const GaussLegendreRule& rule)
{
  const double xm = 0.5 * (x0 + x1);
  const double left = f(x0) * (xm - x0) < 1e-17 ? 0.0 : GaussOnInterval(f, x0, xm, rule);
  const double right = f(xm) * (x1 - xm) < 1e-17 ? 0.0 : GaussOnInterval(f, xm, x1, rule);
  if (depth >= 60 || std::abs(left + right - whole) <= 1e-15)
  {
    return left + right;
  }
  return AdaptivePsi(f, x0, xm, left, depth + 1, rule) + AdaptivePsi(f, xm, x1, right, depth + 1, rule);
}
}

double ExactPsi(double tauFrontTimesD, double tauBackTimesD)
{
  const double a = std::max(tauFrontTimesD, 0.0);
  const double b = std::max(tauBackTimesD, 0.0);
  if (std::isinf(a) || std::isinf(b))
  {
    return 0.0;
  }
  if (std::isnan(a) || std::isnan(b))
  {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const GaussLegendreRule& rule = GetGaussLegendreRule(8);
  const PsiIntegrand f{ a, b };
  // The integrand decays on a scale of at least 1 / (1 + max(a, b)); panels that
  // double from that scale keep the adaptive rule from missing a narrow peak at 0.
  double sum = 0.0;
  double x0 = 0.0;
  double h = 1.0 / (1.0 + std::max(a, b));
  while (x0 < 1.0)
  {
    const double x1 = std::min(1.0, x0 + h);
    if (f(x0) * (x1 - x0) >= 1e-17)
    {
      sum += AdaptivePsi(f, x0, x1, GaussOnInterval(f, x0, x1, rule), 0, rule);
    }
    x0 = x1;
    h = x0;
  }
  return sum;
}
}
