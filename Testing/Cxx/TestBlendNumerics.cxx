// The blend modes' segment numerics (vtkHexVolumeNumerics.h, the twin of the shader's),
// run in float as on the GPU, against brute force in double on a cubic with two
// turns that crosses several transfer-function nodes (docs/blend-modes.md):
// - CubicRange: the extrema of the cubic over [0, 1];
// - SegmentMoments: the integral of tau(s) s and the length, without and with a scalar
//   range (average intensity), against a fine midpoint sum;
// - CrossIsoValuesAlong: the surfaces the cubic passes, counted and composited, against
//   sign changes on a fine grid, an iso-value just below an interior maximum included
//   (between two of 12 uniform samples, missed by them).
#include "HexVolumeTestUtilities.h"
#include "vtkHexVolumeNumerics.h"
#include "vtkLinearizedTransferFunction.h"

#include <cmath>
#include <cstdlib>

namespace hvn = vtkHexVolumeNumerics;

int TestBlendNumerics(int, char*[])
{
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(0.0, 0.2, 0.3, 1.0);
  color->AddRGBPoint(0.5, 1.0, 0.9, 0.1);
  color->AddRGBPoint(1.0, 0.9, 0.1, 0.2);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0.0, 0.1);
  opacity->AddPoint(0.35, 0.9);
  opacity->AddPoint(0.4, 0.3);
  opacity->AddPoint(1.0, 0.6);
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(0.5);
  vtkNew<vtkLinearizedTransferFunction> tf;
  tf->Build(property);
  const hvn::TransferFunctionView<float> view = tf->GetFloatView();
  const hvn::TransferFunctionView<double> exact = tf->GetView();

  // A cubic with two turns: from 0.2 up to a maximum of 0.55573 at lambda 0.381, down
  // to a minimum of 0.4477 at 0.836, up again to 0.5.
  const double c[4] = { 0.2, 2.2, -4.2, 2.3 };
  const float cf[4] = { 0.2f, 2.2f, -4.2f, 2.3f };
  const double L = 1.3;
  const int fine = 200000;
  auto s = [&](double lambda) { return hvn::EvaluateCubic(c, lambda); };

  // Extrema.
  double bruteLo = 1e300, bruteHi = -1e300;
  for (int i = 0; i <= fine; ++i)
  {
    bruteLo = std::min(bruteLo, s(double(i) / fine));
    bruteHi = std::max(bruteHi, s(double(i) / fine));
  }
  float lo, hi;
  hvn::CubicRange(cf, lo, hi);
  std::cout << "CubicRange (float): [" << lo << ", " << hi << "], brute force [" << bruteLo << ", " << bruteHi
            << "]\n";
  HV_CHECK(std::abs(lo - bruteLo) < 1e-5 && std::abs(hi - bruteHi) < 1e-5,
    "extrema [" << lo << ", " << hi << "] against [" << bruteLo << ", " << bruteHi << "]");

  // Moments, whole and within [0.45, 0.7] (the range crossed four times).
  for (int clipped = 0; clipped < 2; ++clipped)
  {
    const double range[2] = { 0.45, 0.7 };
    const float rangef[2] = { 0.45f, 0.7f };
    double integral = 0.0, length = 0.0;
    for (int i = 0; i < fine; ++i)
    {
      const double v = s((i + 0.5) / fine);
      if (clipped && !(v >= range[0] && v <= range[1]))
      {
        continue;
      }
      hvn::Vec3<double> kappa;
      double tau;
      hvn::EvaluateTransferFunction(exact, v, kappa, tau);
      integral += tau * v * L / fine;
      length += L / fine;
    }
    float moments[2] = { 0.0f, 0.0f };
    hvn::SegmentMoments(cf, float(L), view, clipped ? rangef : nullptr, moments);
    std::cout << "SegmentMoments (float" << (clipped ? ", scalar range [0.45, 0.7]" : "") << "): " << moments[0]
              << ", " << moments[1] << "; brute force " << integral << ", " << length << "\n";
    HV_CHECK(std::abs(moments[0] - integral) < 2e-5 * (1.0 + integral) && std::abs(moments[1] - length) < 2e-5,
      "moments " << moments[0] << ", " << moments[1] << " against " << integral << ", " << length);
  }

  // Iso-values: 0.3 (crossed once, going up), 0.47 (up, down, up), 0.5548 (just below
  // the maximum, above every one of 12 uniform samples: up and down within 0.05 of
  // lambda), 0.9 (never).
  const double values[4] = { 0.3, 0.47, 0.5548, 0.9 };
  const float valuesf[4] = { 0.3f, 0.47f, 0.5548f, 0.9f };
  const double unit = property->GetScalarOpacityUnitDistance();
  hvn::PieceResult<double> truth;
  int crossings = 0;
  for (int i = 1; i <= fine; ++i)
  {
    const double a = s(double(i - 1) / fine), b = s(double(i) / fine);
    for (double v : values)
    {
      if ((a < v) != (b < v))
      {
        hvn::Vec3<double> kappa;
        double tau;
        hvn::EvaluateTransferFunction(exact, v, kappa, tau);
        const double alpha = std::min(std::max(unit * tau, 0.0), 1.0);
        truth.Color += truth.Transmittance * alpha * kappa;
        truth.Transmittance *= 1.0 - alpha;
        ++crossings;
      }
    }
  }
  int sampled = 0;
  for (int i = 1; i <= 12; ++i)
  {
    const double a = s((i - 1) / 12.0), b = s(i / 12.0);
    for (double v : values)
    {
      sampled += ((a < v) != (b < v)) ? 1 : 0;
    }
  }
  const hvn::IsoValuesView<float> iso{ 4, valuesf };
  int index = hvn::IsoIndex(iso, cf[0]);
  hvn::PieceResult<float> acc;
  hvn::CrossIsoValuesAlong(cf, iso, view, float(unit), index, acc);
  const double e = std::max(std::max(std::abs(acc.Color.x - truth.Color.x), std::abs(acc.Color.y - truth.Color.y)),
    std::max(std::abs(acc.Color.z - truth.Color.z), std::abs(acc.Transmittance - truth.Transmittance)));
  std::cout << "CrossIsoValuesAlong (float): " << crossings << " crossings by brute force (12 samples find "
            << sampled << "), ends in interval " << index << ", colour error " << e << "\n";
  HV_CHECK(crossings == 6 && sampled == 4, "the test's cubic crosses " << crossings << " times, sampled " << sampled);
  HV_CHECK(index == hvn::IsoIndex(iso, float(s(1.0))), "ends in interval " << index);
  HV_CHECK(e < 1e-5, "iso surfaces composited " << e << " from brute force");

  // A jump: a segment starting in another interval than the ray's crosses the values
  // between at its start (cell scalars, or a jump between cells).
  {
    int from = 0;
    hvn::PieceResult<float> jump;
    const float constant[4] = { 0.5f, 0.0f, 0.0f, 0.0f };
    hvn::CrossIsoValuesAlong(constant, iso, view, float(unit), from, jump);
    const double alpha03 = hvn::ValueColor(exact, 0.3, unit).Alpha, alpha047 = hvn::ValueColor(exact, 0.47, unit).Alpha;
    HV_CHECK(from == 2 && std::abs(jump.Transmittance - (1.0 - alpha03) * (1.0 - alpha047)) < 1e-6,
      "a jump from below 0.3 to 0.5 ends in interval " << from << " with transmittance " << jump.Transmittance);
  }
  return EXIT_SUCCESS;
}
