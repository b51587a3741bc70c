// IntegrateSegment (what the GPU methods compute per cell) against a brute-force
// integral: quadrature converges with the order, adaptive linear with exact psi is
// exact for a linear field, and float (the GPU's precision) stays close to double.
#include "HexVolumeTestUtilities.h"
#include "vtkHexVolumeNumerics.h"
#include "vtkLinearizedTransferFunction.h"
#include "vtkPartialPreIntegrationTable.h"

#include <cmath>
#include <cstdlib>
#include <limits>

namespace hvn = vtkHexVolumeNumerics;

namespace
{
double MaxError(const hvn::PieceResult<double>& r, const std::array<double, 4>& truth)
{
  return std::max(std::max(std::abs(r.Color.x - truth[0]), std::abs(r.Color.y - truth[1])),
    std::max(std::abs(r.Color.z - truth[2]), std::abs(1.0 - r.Transmittance - truth[3])));
}

template <typename T>
hvn::SegmentIntegrator<T> Quadrature(int n, std::vector<T>& nodes, std::vector<T>& weights)
{
  const hvn::GaussLegendreRule& rule = hvn::GetGaussLegendreRule(n);
  nodes.assign(rule.Nodes.begin(), rule.Nodes.end());
  weights.assign(rule.Weights.begin(), rule.Weights.end());
  hvn::SegmentIntegrator<T> integrator;
  integrator.Method = hvn::IntegrationMethod::Quadrature;
  integrator.QuadratureOrder = n;
  integrator.Nodes = nodes.data();
  integrator.Weights = weights.data();
  return integrator;
}

// QuadratureErrorBound holds: on random monotone pieces of random linear transfer
// functions (depths 1e-4 to 2 per sub-piece), the n-point rule's colour error (n = 2, 4,
// 8) against the 16-point rule on 64 sub-pieces is within the bound; and the bound is
// not vacuous (below 1e-6 of the colour on the thinnest pieces, at n = 4; 1e-13 is the
// reference's own rounding). Returns the
// number of failures.
int CheckQuadratureErrorBound()
{
  const hvn::GaussLegendreRule& rule16 = hvn::GetGaussLegendreRule(16);
  std::srand(19);
  auto uniform = [](double lo, double hi) { return lo + (hi - lo) * (std::rand() / double(RAND_MAX)); };
  int failures = 0;
  for (int n : { 2, 4, 8 })
  {
    const hvn::GaussLegendreRule& rule = hvn::GetGaussLegendreRule(n);
    const double factor = hvn::GaussLegendreErrorFactor(n);
    double tightest = 1.0, worstRatio = 0.0;
    for (int trial = 0; trial < 2000; ++trial)
    {
      // A monotone cubic on [0, 1]: f' = a + b x + c x^2 >= 0 (a, c >= 0, b >= -2 sqrt(a c)).
      const double a1 = uniform(0.0, 1.0), a3 = uniform(0.0, 1.0);
      const double a2 = uniform(-2.0 * std::sqrt(a1 * a3), 1.0);
      const double c[4] = { uniform(0.0, 0.2), a1, a2 / 2.0, a3 / 3.0 };
      const double s1 = hvn::EvaluateCubic(c, 1.0);
      hvn::IntervalLinear<double> tfi;
      tfi.ScalarBase = c[0];
      const double depthScale = std::pow(10.0, uniform(-4.0, std::log10(2.0)));
      tfi.TauBase = uniform(0.0, 1.0) * depthScale;
      tfi.TauSlope = uniform(-tfi.TauBase, depthScale) / std::max(s1 - c[0], 1e-9);
      tfi.KappaBase = hvn::Vec3<double>(uniform(0.0, 1.0), uniform(0.0, 1.0), uniform(0.0, 1.0));
      tfi.KappaSlope = (hvn::Vec3<double>(uniform(0.0, 1.0), uniform(0.0, 1.0), uniform(0.0, 1.0)) - tfi.KappaBase) /
        std::max(s1 - c[0], 1e-9);
      const double L = 1.0;
      const int count = hvn::QuadratureSubPieces(c, 0.0, 1.0, L, tfi, n);
      const double bound = hvn::QuadratureErrorBound(c, 0.0, 1.0, L, tfi, count, n, factor);
      const hvn::PieceResult<double> r =
        hvn::IntegrateSubPiecesQuadrature(c, 0.0, 1.0, L, tfi, count, n, rule.Nodes.data(), rule.Weights.data());
      const hvn::PieceResult<double> r16 =
        hvn::IntegrateSubPiecesQuadrature(c, 0.0, 1.0, L, tfi, 64, 16, rule16.Nodes.data(), rule16.Weights.data());
      const double error = hvn::PieceDifference(r, r16);
      if (!(error <= bound + 1e-13))
      {
        ++failures;
        std::cerr << "QuadratureErrorBound, n = " << n << ", trial " << trial << ": error " << error << " > bound "
                  << bound << "\n";
      }
      const double colour = std::max(std::max(r16.Color.x, r16.Color.y), r16.Color.z);
      tightest = std::min(tightest, colour > 0.0 ? bound / colour : 1.0);
      worstRatio = std::max(worstRatio, error / (bound + 1e-13));
    }
    std::cout << "QuadratureErrorBound, n = " << n << ": 2000 pieces, largest error / (bound + 1e-13) " << worstRatio
              << ", smallest bound / colour " << tightest << "\n";
    if (n == 4 && !(tightest < 1e-6))
    {
      ++failures;
      std::cerr << "QuadratureErrorBound: vacuous at n = 4 (smallest bound / colour " << tightest << ")\n";
    }
  }
  return failures;
}
}

int TestSegmentIntegration(int, char*[])
{
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(0.0, 0.2, 0.3, 1.0);
  color->AddRGBPoint(0.5, 1.0, 0.9, 0.1);
  color->AddRGBPoint(1.0, 0.9, 0.1, 0.2);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0.0, 0.1);
  opacity->AddPoint(0.35, 2.5);
  opacity->AddPoint(0.4, 0.3);
  opacity->AddPoint(1.0, 1.2);
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(0.5);
  vtkNew<vtkLinearizedTransferFunction> tf;
  tf->Build(property);
  const hvtest::DirectTransferFunction direct{ color, opacity, 0.5 };

  // A cubic with two turns, crossing several nodes.
  const double c[4] = { 0.2, 2.2, -4.2, 2.3 };
  const double L = 1.3;
  auto s = [&](double x) { return hvn::EvaluateCubic(c, x / L); };
  std::vector<double> splits;
  for (double node : { 0.0, 0.35, 0.4, 0.5, 1.0 })
  {
    hvtest::AppendCrossings(s, L, node, splits);
  }
  const auto truth = hvtest::BruteForceIntegral(s, L, splits, direct, 64);

  std::vector<double> nodes, weights;
  double previous = 1.0;
  for (int n : { 1, 2, 4, 8, 16 })
  {
    const hvn::PieceResult<double> r = hvn::IntegrateSegment(c, L, tf->GetView(), Quadrature<double>(n, nodes, weights));
    const double e = MaxError(r, truth);
    std::cout << "quadrature n = " << n << ": error " << e << "\n";
    HV_CHECK(e <= previous * 1.0001 || e < 1e-12, "no convergence at n = " << n << ": " << e << " after " << previous);
    previous = e;
    // Alpha uses the exact quartic optical depth whatever n is.
    HV_CHECK(std::abs(1.0 - r.Transmittance - truth[3]) < 1e-12, "optical depth not exact at n = " << n);
  }
  HV_CHECK(previous < 1e-10, "order 16 error " << previous);

  // Float, as on the GPU.
  {
    std::vector<float> fn, fw;
    const float cf[4] = { 0.2f, 2.2f, -4.2f, 2.3f };
    const hvn::PieceResult<float> rf = hvn::IntegrateSegment(cf, 1.3f, tf->GetFloatView(), Quadrature<float>(8, fn, fw));
    const hvn::PieceResult<double> rd = hvn::IntegrateSegment(c, L, tf->GetView(), Quadrature<double>(8, nodes, weights));
    const double e = std::max(std::abs(double(rf.Color.x) - rd.Color.x), std::abs(double(rf.Transmittance) - rd.Transmittance));
    std::cout << "float vs double, n = 8: " << e << "\n";
    HV_CHECK(e < 1e-5, "float and double differ by " << e);
  }

  // Adaptive linear: exact for a linear field with exact psi; close with the table.
  {
    const double lin[4] = { 0.05, 0.9, 0.0, 0.0 };
    auto sl = [&](double x) { return hvn::EvaluateCubic(lin, x / L); };
    std::vector<double> linSplits;
    for (double node : { 0.35, 0.4, 0.5 })
    {
      hvtest::AppendCrossings(sl, L, node, linSplits);
    }
    const auto linTruth = hvtest::BruteForceIntegral(sl, L, linSplits, direct, 64);
    hvn::SegmentIntegrator<double> adaptive;
    adaptive.Method = hvn::IntegrationMethod::AdaptiveLinear;
    const double exactError = MaxError(hvn::IntegrateSegment(lin, L, tf->GetView(), adaptive), linTruth);
    vtkNew<vtkPartialPreIntegrationTable> psi;
    adaptive.PsiTable = psi->GetTable();
    adaptive.PsiTableSize = psi->GetSize();
    const double tableError = MaxError(hvn::IntegrateSegment(lin, L, tf->GetView(), adaptive), linTruth);
    std::cout << "adaptive linear, linear field: exact psi " << exactError << ", psi table " << tableError << "\n";
    HV_CHECK(exactError < 1e-12, "adaptive linear with exact psi: " << exactError);
    HV_CHECK(tableError < 1e-3, "adaptive linear with the psi table: " << tableError);
    // On the cubic it is an approximation, better than order-1 quadrature here.
    const double cubicError = MaxError(hvn::IntegrateSegment(c, L, tf->GetView(), adaptive), truth);
    std::cout << "adaptive linear, cubic field: " << cubicError << "\n";
    HV_CHECK(cubicError < 0.05, "adaptive linear on the cubic: " << cubicError);
  }

  // Error control (docs/error-control.md): with a budget of `tolerance` over the
  // segment's length, both methods are within it on the cubic (adaptive with exact psi:
  // the chords are the only approximation; with the table, its own error adds).
  for (double tolerance : { 1.0 / 16.0, 1.0 / 64.0, 1.0 / 255.0, 1.0 / 1024.0, 1.0 / 8192.0 })
  {
    hvn::SegmentIntegrator<double> adaptive;
    adaptive.Method = hvn::IntegrationMethod::AdaptiveLinear;
    adaptive.ErrorPerLength = 0.5 * tolerance / L;
    adaptive.ErrorPerOpacity = 0.5 * tolerance;
    const double exactError = MaxError(hvn::IntegrateSegment(c, L, tf->GetView(), adaptive), truth);
    vtkNew<vtkPartialPreIntegrationTable> psi;
    adaptive.PsiTable = psi->GetTable();
    adaptive.PsiTableSize = psi->GetSize();
    const double tableError = MaxError(hvn::IntegrateSegment(c, L, tf->GetView(), adaptive), truth);
    hvn::SegmentIntegrator<double> quadrature = Quadrature<double>(4, nodes, weights);
    const hvn::GaussLegendreRule& estimate = hvn::GetGaussLegendreRule(2);
    quadrature.EstimateOrder = 2;
    quadrature.EstimateNodes = estimate.Nodes.data();
    quadrature.EstimateWeights = estimate.Weights.data();
    quadrature.ErrorPerLength = 0.5 * tolerance / L;
    quadrature.ErrorPerOpacity = 0.5 * tolerance;
    const double quadratureError = MaxError(hvn::IntegrateSegment(c, L, tf->GetView(), quadrature), truth);
    // Behind a transmittance of 0.1 the length share is ten times larger, and so may be the error.
    quadrature.FrontTransmittance = 0.1;
    const double behindError = MaxError(hvn::IntegrateSegment(c, L, tf->GetView(), quadrature), truth);
    std::cout << "error control, tolerance " << tolerance << ": adaptive exact psi " << exactError << ", psi table "
              << tableError << ", quadrature-4 " << quadratureError << ", behind T = 0.1 " << behindError << "\n";
    HV_CHECK(exactError <= tolerance, "controlled adaptive, exact psi: " << exactError << " > " << tolerance);
    HV_CHECK(tableError <= tolerance + 1e-3, "controlled adaptive, psi table: " << tableError);
    HV_CHECK(quadratureError <= tolerance, "controlled quadrature: " << quadratureError << " > " << tolerance);
    HV_CHECK(behindError <= 10.0 * tolerance, "controlled quadrature behind T = 0.1: " << behindError);
  }

  HV_CHECK(CheckQuadratureErrorBound() == 0, "QuadratureErrorBound does not hold (above)");

  // Optically thick: extinction 1e4 per unit length, constant colour, along the
  // cubic (so pieces split at the nodes too). The colour is kappa (1 - T) exactly; one
  // Gauss-Legendre rule over a piece of depth ~1e4 misses it by far, sub-pieces of
  // depth <= n / 2 do not.
  {
    vtkNew<vtkColorTransferFunction> flat;
    flat->AddRGBPoint(0.0, 0.6, 0.5, 0.4);
    flat->AddRGBPoint(1.0, 0.6, 0.5, 0.4);
    vtkNew<vtkPiecewiseFunction> dense;
    dense->AddPoint(0.0, 0.2);
    dense->AddPoint(1.0, 1.0);
    vtkNew<vtkVolumeProperty> thick;
    thick->SetColor(flat);
    thick->SetScalarOpacity(dense);
    thick->SetScalarOpacityUnitDistance(1e-4);
    vtkNew<vtkLinearizedTransferFunction> thickTF;
    thickTF->Build(thick);
    for (int n : { 2, 4, 8 })
    {
      const hvn::PieceResult<double> r =
        hvn::IntegrateSegment(c, L, thickTF->GetView(), Quadrature<double>(n, nodes, weights));
      const double e = std::abs(r.Color.x - 0.6 * (1.0 - r.Transmittance));
      std::cout << "extinction 1e4, n = " << n << ": colour error " << e << ", transmittance " << r.Transmittance << "\n";
      HV_CHECK(e < 1e-4 && r.Transmittance < 1e-6, "thick medium, n = " << n << ": colour error " << e);
    }
  }

  // Zero extinction: nothing emitted, nothing absorbed.
  {
    vtkNew<vtkPiecewiseFunction> zero;
    zero->AddPoint(0.0, 0.0);
    zero->AddPoint(1.0, 0.0);
    property->SetScalarOpacity(zero);
    tf->Build(property);
    const hvn::PieceResult<double> r = hvn::IntegrateSegment(c, L, tf->GetView(), Quadrature<double>(4, nodes, weights));
    HV_CHECK(r.Transmittance == 1.0 && r.Color.x == 0.0, "zero extinction gives " << r.Transmittance);
  }
  return EXIT_SUCCESS;
}
