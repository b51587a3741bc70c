// The linearised transfer function against VTK's own evaluation: colour spaces,
// midpoint and sharpness, zero, one and coincident nodes, clamping, ParaView's
// discretized maps (read as the continuous function, as VTK's volume mappers do), and
// the rule that it is marked modified only when its table changes.
#include "HexVolumeTestUtilities.h"
#include "vtkDiscretizableColorTransferFunction.h"
#include "vtkLinearizedTransferFunction.h"

#include <cmath>
#include <cstdlib>
#include <string>

namespace
{
// Largest deviation from VTK at `samples` scalars over [lo, hi], skipping points
// within `skip` of a discontinuity of VTK's functions.
double Deviation(vtkLinearizedTransferFunction* tf, vtkVolumeProperty* p, double lo, double hi, int samples,
  const std::vector<double>& steps = {}, double skip = 1e-9)
{
  double worst = 0.0;
  for (int i = 0; i <= samples; ++i)
  {
    const double s = lo + (hi - lo) * i / samples;
    bool nearStep = false;
    for (double x : steps)
    {
      nearStep = nearStep || std::abs(s - x) < skip;
    }
    if (nearStep)
    {
      continue;
    }
    double rgb[3], tau, vtkRgb[3];
    tf->Evaluate(s, rgb, &tau);
    // The continuous function (a discretized map's GetColor is its surface lookup table).
    p->GetRGBTransferFunction()->vtkColorTransferFunction::GetColor(s, vtkRgb);
    const double alpha = p->GetScalarOpacity()->GetValue(s);
    for (int c = 0; c < 3; ++c)
    {
      worst = std::max(worst, std::abs(rgb[c] - vtkRgb[c]));
    }
    worst = std::max(worst, std::abs(tau * p->GetScalarOpacityUnitDistance() - alpha));
  }
  return worst;
}
}

int TestLinearizedTransferFunction(int, char*[])
{
  vtkNew<vtkLinearizedTransferFunction> tf;
  tf->SetTolerance(1e-3);

  // 1. RGB space, plain linear opacity: reproduced with exactly the given nodes.
  {
    vtkNew<vtkVolumeProperty> p;
    vtkNew<vtkColorTransferFunction> c;
    c->AddRGBPoint(0.0, 1, 0, 0);
    c->AddRGBPoint(0.5, 0, 1, 0);
    c->AddRGBPoint(1.0, 0, 0, 1);
    vtkNew<vtkPiecewiseFunction> o;
    o->AddPoint(0.0, 0.0);
    o->AddPoint(0.3, 0.8);
    o->AddPoint(1.0, 0.2);
    p->SetColor(c);
    p->SetScalarOpacity(o);
    p->SetScalarOpacityUnitDistance(0.25);
    HV_CHECK(tf->Build(p), "build");
    HV_CHECK(tf->GetNumberOfNodes() == 4, "linear case has " << tf->GetNumberOfNodes() << " nodes, expected 4");
    const double d = Deviation(tf, p, -0.5, 1.5, 20000);
    HV_CHECK(d < 1e-12, "linear case deviation " << d);
    HV_CHECK(tf->GetNodeScalar(1) == 0.3 && std::abs(tf->GetNodeExtinction(1) - 0.8 / 0.25) < 1e-15,
      "tau = alpha / u: " << tf->GetNodeExtinction(1));
    // Unchanged property: no modification, so tables built from it stay valid.
    const vtkMTimeType t = tf->GetMTime();
    tf->Build(p);
    HV_CHECK(tf->GetMTime() == t, "rebuild of an unchanged function marked it modified");
    o->AddPoint(0.6, 0.5);
    tf->Build(p);
    HV_CHECK(tf->GetMTime() > t, "an edit did not mark it modified");
  }

  // 2. ParaView's default map (diverging colour space) and midpoint/sharpness opacity.
  {
    vtkNew<vtkVolumeProperty> p;
    vtkNew<vtkColorTransferFunction> c;
    c->SetColorSpaceToDiverging();
    c->AddRGBPoint(-2.0, 0.231, 0.299, 0.754);
    c->AddRGBPoint(3.0, 0.706, 0.016, 0.150);
    vtkNew<vtkPiecewiseFunction> o;
    o->AddPoint(-2.0, 0.0, 0.3, 0.0);
    o->AddPoint(0.5, 0.9, 0.5, 0.7);
    o->AddPoint(3.0, 0.1);
    p->SetColor(c);
    p->SetScalarOpacity(o);
    for (double tol : { 1e-2, 1e-3, 1e-4 })
    {
      tf->SetTolerance(tol);
      HV_CHECK(tf->Build(p), "build");
      const double d = Deviation(tf, p, -2.5, 3.5, 50000);
      std::cout << "diverging + sharpness, tolerance " << tol << ": " << tf->GetNumberOfNodes()
                << " nodes, deviation " << d << "\n";
      HV_CHECK(d <= 1.05 * tol, "deviation " << d << " above tolerance " << tol);
      HV_CHECK(tf->GetNumberOfNodes() > 3, "no nodes inserted");
    }
    // Lab and HSV as well.
    c->SetColorSpaceToLab();
    tf->SetTolerance(1e-3);
    tf->Build(p);
    HV_CHECK(Deviation(tf, p, -2.5, 3.5, 20000) <= 1.05e-3, "Lab deviation");
    c->SetColorSpaceToHSV();
    tf->Build(p);
    HV_CHECK(Deviation(tf, p, -2.5, 3.5, 20000) <= 1.05e-3, "HSV deviation");
  }

  // 3. Zero nodes: an empty, transparent table. One node: a constant.
  {
    vtkNew<vtkVolumeProperty> p;
    vtkNew<vtkColorTransferFunction> c;
    vtkNew<vtkPiecewiseFunction> o;
    p->SetColor(c);
    p->SetScalarOpacity(o);
    tf->Build(p);
    HV_CHECK(tf->GetNumberOfNodes() == 0 && tf->IsTransparent(), "empty function: " << tf->GetNumberOfNodes() << " nodes");
    double rgb[3], tau = -1;
    tf->Evaluate(0.3, rgb, &tau);
    HV_CHECK(tau == 0.0, "empty function extinction " << tau);
    o->AddPoint(0.5, 0.4);
    c->AddRGBPoint(0.5, 0.2, 0.3, 0.4);
    tf->Build(p);
    HV_CHECK(tf->GetNumberOfNodes() == 1 && !tf->IsTransparent(), "single node: " << tf->GetNumberOfNodes());
    const double d = Deviation(tf, p, -10, 10, 1000);
    HV_CHECK(d < 1e-12, "single node deviation " << d);
  }

  // 4. Coincident nodes (a step) and clamping off (steps to zero at the ends).
  {
    vtkNew<vtkVolumeProperty> p;
    vtkNew<vtkColorTransferFunction> c;
    c->AddRGBPoint(0.0, 0.1, 0.2, 0.3);
    c->AddRGBPoint(1.0, 0.9, 0.8, 0.7);
    vtkNew<vtkPiecewiseFunction> o;
    o->AllowDuplicateScalarsOn();
    o->AddPoint(0.0, 0.1);
    o->AddPoint(0.4, 0.1);
    o->AddPoint(0.4, 0.9);
    o->AddPoint(1.0, 0.9);
    o->ClampingOff();
    p->SetColor(c);
    p->SetScalarOpacity(o);
    tf->Build(p);
    int atStep = 0;
    for (int i = 0; i < tf->GetNumberOfNodes(); ++i)
    {
      atStep += tf->GetNodeScalar(i) == 0.4 ? 1 : 0;
    }
    HV_CHECK(atStep == 2, "step at 0.4 gives " << atStep << " nodes");
    double rgb[3], below, above, outside;
    tf->Evaluate(0.4 - 1e-12, rgb, &below);
    tf->Evaluate(0.4, rgb, &above);
    tf->Evaluate(1.5, rgb, &outside);
    HV_CHECK(std::abs(below - 0.1) < 1e-9 && std::abs(above - 0.9) < 1e-9, "step values " << below << " " << above);
    HV_CHECK(outside == 0.0, "clamping off: " << outside << " beyond the range");
    const double d = Deviation(tf, p, -0.5, 1.5, 20000, { 0.0, 0.4, 1.0 });
    HV_CHECK(d < 1e-9, "step deviation " << d);
  }

  // ParaView's default map: a vtkDiscretizableColorTransferFunction with Discretize on
  // (256 steps for surfaces). Volume mappers read the continuous function: so do we,
  // with the given nodes only.
  {
    vtkNew<vtkVolumeProperty> p;
    vtkNew<vtkDiscretizableColorTransferFunction> c;
    c->AddRGBPoint(0.0, 1, 0, 0);
    c->AddRGBPoint(1.0, 0, 0, 1);
    c->DiscretizeOn();
    c->SetNumberOfValues(4);
    c->Build();
    vtkNew<vtkPiecewiseFunction> o;
    o->AddPoint(0.0, 0.0);
    o->AddPoint(1.0, 1.0);
    p->SetColor(c);
    p->SetScalarOpacity(o);
    HV_CHECK(tf->Build(p), "build of a discretized map");
    const double d = Deviation(tf, p, 0.0, 1.0, 2000);
    HV_CHECK(d < 1e-9, "discretized map: deviation " << d << " from the continuous function");
    HV_CHECK(tf->GetNumberOfNodes() == 2, "discretized map gives " << tf->GetNumberOfNodes() << " nodes, expected 2");
  }
  return EXIT_SUCCESS;
}
