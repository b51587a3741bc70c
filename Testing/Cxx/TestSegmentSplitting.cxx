// Splitting a cell segment: critical points of the cubic (cancellation-free
// quadratic) and transfer-function node crossings, on adversarial cubics, in double
// and in float (the GPU's precision). Checks that pieces are contiguous, ordered,
// monotone, inside one transfer-function interval each, and that no split is missed
// or duplicated.
#include "HexVolumeTestUtilities.h"
#include "vtkHexVolumeNumerics.h"

#include <cmath>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

namespace hvn = vtkHexVolumeNumerics;

namespace
{
struct Piece
{
  double A, B;
  int K;
};

template <typename T>
std::vector<Piece> Pieces(const double cd[4], const std::vector<double>& nodes)
{
  const T c[4] = { T(cd[0]), T(cd[1]), T(cd[2]), T(cd[3]) };
  std::vector<T> s(nodes.begin(), nodes.end());
  std::vector<T> zeros(3 * nodes.size() + 3, T(0));
  hvn::TransferFunctionView<T> tf;
  tf.NumberOfNodes = static_cast<int>(s.size());
  tf.Scalars = s.data();
  tf.Colors = zeros.data();
  tf.Extinctions = zeros.data();
  std::vector<Piece> pieces;
  hvn::ForEachPiece(c, tf, [&](T a, T b, int k) { pieces.push_back(Piece{ double(a), double(b), k }); });
  return pieces;
}

// Exact count of pieces from a dense scan in double: monotone parts between
// critical points, plus one piece per distinct node strictly inside each part's range.
// (In the arithmetic of T, so that borderline cases are judged as the code sees them.)
template <typename T>
int ExpectedPieces(const double cd[4], const std::vector<double>& nodes)
{
  const T c[4] = { T(cd[0]), T(cd[1]), T(cd[2]), T(cd[3]) };
  T crit[2];
  const int nc = hvn::CubicCriticalPoints(c, crit);
  std::vector<T> ends{ T(0) };
  ends.insert(ends.end(), crit, crit + nc);
  ends.push_back(T(1));
  int count = 0;
  for (size_t i = 0; i + 1 < ends.size(); ++i)
  {
    const T fa = hvn::EvaluateCubic(c, ends[i]), fb = hvn::EvaluateCubic(c, ends[i + 1]);
    const T lo = std::min(fa, fb), hi = std::max(fa, fb);
    count += 1;
    for (double s : nodes)
    {
      count += (T(s) > lo && T(s) < hi) ? 1 : 0; // coincident nodes each count (zero-length pieces)
    }
  }
  return count;
}

template <typename T>
int CheckPieces(const std::string& name, const double c[4], const std::vector<double>& nodes, double tolerance)
{
  const std::vector<Piece> pieces = Pieces<T>(c, nodes);
  const int expected = ExpectedPieces<T>(c, nodes);
  HV_CHECK(static_cast<int>(pieces.size()) == expected,
    name << ": " << pieces.size() << " pieces, expected " << expected);
  HV_CHECK(pieces.front().A == 0.0 && pieces.back().B == 1.0, name << ": pieces do not cover [0,1]");
  for (size_t i = 0; i < pieces.size(); ++i)
  {
    const Piece& p = pieces[i];
    HV_CHECK(p.B >= p.A, name << ": piece " << i << " reversed [" << p.A << ", " << p.B << "]");
    HV_CHECK(i == 0 || p.A == pieces[i - 1].B, name << ": gap or overlap before piece " << i);
    if (p.B - p.A <= 0.0)
    {
      continue;
    }
    // The values on the piece lie in interval K (with roundoff), probed inside.
    const double lo = p.K >= 0 ? nodes[p.K] : -1e300;
    const double hi = p.K + 1 < static_cast<int>(nodes.size()) ? nodes[p.K + 1] : 1e300;
    for (int q = 0; q <= 8; ++q)
    {
      const double x = p.A + (p.B - p.A) * q / 8.0;
      const double f = hvn::EvaluateCubic(c, x);
      HV_CHECK(f >= lo - tolerance && f <= hi + tolerance,
        name << ": piece " << i << " (interval " << p.K << " = [" << lo << ", " << hi << "]) has f(" << x
             << ") = " << f);
    }
  }
  return EXIT_SUCCESS;
}

template <typename T>
int RunCase(const std::string& name, const double c[4], const std::vector<double>& nodes, double tolerance)
{
  return CheckPieces<T>(name + (sizeof(T) == 4 ? " [float]" : " [double]"), c, nodes, tolerance);
}
}

int TestSegmentSplitting(int, char*[])
{
  // Cancellation-free quadratic: tiny leading coefficient keeps the small root accurate.
  {
    double roots[2];
    const int n = hvn::SolveQuadratic(1e-12, 1.0, -0.5, roots);
    // The small root, 0.5 - 2.5e-13, keeps a residual at roundoff level.
    HV_CHECK(n == 2 && std::abs(1e-12 * roots[1] * roots[1] + roots[1] - 0.5) < 1e-16 && roots[0] < -1e11,
      "roots " << roots[0] << " " << roots[1]);
    HV_CHECK(hvn::SolveQuadratic(0.0, 2.0, -1.0, roots) == 1 && roots[0] == 0.5, "linear case");
    HV_CHECK(hvn::SolveQuadratic(1.0, -2.0, 1.0, roots) == 1 && roots[0] == 1.0, "double root");
    HV_CHECK(hvn::SolveQuadratic(1.0, 0.0, 1.0, roots) == 0, "no real root");
    float rf[2];
    HV_CHECK(hvn::SolveQuadratic(1e-7f, 1.0f, -0.25f, rf) == 2 && std::abs(1e-7f * rf[1] * rf[1] + rf[1] - 0.25f) < 3e-8f,
      "float small root " << rf[1]);
  }

  const std::vector<double> nodes{ 0.1, 0.25, 0.25, 0.4, 0.5, 0.7, 0.9 };
  struct Case
  {
    const char* Name;
    double C[4];
  };
  // f(l) = c0 + c1 l + c2 l^2 + c3 l^3 over [0, 1].
  const Case cases[] = {
    { "linear increasing", { 0.0, 1.0, 0.0, 0.0 } },
    { "linear decreasing", { 1.0, -1.0, 0.0, 0.0 } },
    { "constant", { 0.45, 0.0, 0.0, 0.0 } },
    { "constant at a node", { 0.25, 0.0, 0.0, 0.0 } },
    { "starts at a node", { 0.25, 0.6, 0.0, 0.0 } },
    { "ends at a node", { 0.0, 0.4, 0.0, 0.0 } },
    { "ends at coincident nodes", { 0.0, 0.25, 0.0, 0.0 } },
    // (l - 0.5)^2 scaled: a minimum inside, touching 0.1 exactly at the critical value.
    { "node at the critical value", { 0.1 + 0.25 * 0.8, -0.8, 0.8, 0.0 } },
    // Double root of f' at l = 0.5: f = 0.5 + (l - 0.5)^3 (inflection, no turn).
    { "double critical point", { 0.5 - 0.125, 0.75, -1.5, 1.0 } },
    // Two critical points inside: up, down, up.
    { "two turns", { 0.05, 5.0, -13.5, 9.0 } },
    // Leading coefficient near zero: nearly quadratic, one turn.
    { "tiny cubic term", { 0.0, 2.4, -2.4, 1e-9 } },
    // Critical points at the interval ends: f' = 3 l (l - 1) * k.
    { "critical points at the ends", { 0.2, 0.0, -1.5 * -0.8, -0.8 } },
    // Steep: many crossings in a short range.
    { "steep", { -1.0, 3.0, 0.0, 0.0 } },
  };
  for (const Case& c : cases)
  {
    if (RunCase<double>(c.Name, c.C, nodes, 1e-12) || RunCase<float>(c.Name, c.C, nodes, 2e-6))
    {
      return EXIT_FAILURE;
    }
  }
  // Random cubics.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 2000; ++i)
  {
    const double c[4] = { 0.5 + 0.5 * u(rng), 2 * u(rng), 3 * u(rng), 3 * u(rng) };
    const std::string name = "random cubic " + std::to_string(i);
    if (RunCase<double>(name, c, nodes, 1e-12) || RunCase<float>(name, c, nodes, 1e-5))
    {
      return EXIT_FAILURE;
    }
  }

  // Crossings are found to the precision of the type with the fixed iteration bound.
  {
    const double c[4] = { 0.0, 0.3, 0.0, 0.7 };
    const double x = hvn::FindCubicCrossing(c, 0.0, 1.0, 0.0, 1.0, 0.5);
    HV_CHECK(std::abs(hvn::EvaluateCubic(c, x) - 0.5) < 1e-15, "double crossing residual");
    const float cf[4] = { 0.0f, 0.3f, 0.0f, 0.7f };
    const float xf = hvn::FindCubicCrossing(cf, 0.0f, 1.0f, 0.0f, 1.0f, 0.5f);
    HV_CHECK(std::abs(xf - float(x)) < 4e-7f, "float crossing " << xf << " vs " << x);
  }
  return EXIT_SUCCESS;
}
