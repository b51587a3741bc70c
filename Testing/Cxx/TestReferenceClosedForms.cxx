// The reference renderer against independent ground truth:
// - a constant field in a box mesh: alpha = 1 - exp(-tau L), colour = kappa alpha;
// - a linear field in a jittered (non-planar) unstructured mesh of a box, which
//   trilinear cells reproduce exactly;
// - a globally trilinear field on an axis-aligned grid;
// each seen from outside (perspective and parallel) and from inside the box.
// The truth is computed per pixel from the analytic field along the ray (box
// entry/exit by slab test, node crossings located on the analytic field, brute-force
// quadrature); max error per pixel <= 1e-5.
#include "HexVolumeTestUtilities.h"
#include "vtkHexahedralReferenceRenderer.h"

#include <cmath>
#include <cstdlib>
#include <string>

namespace
{
struct Field
{
  const char* Name;
  double Coefficients[8];
  double Jitter;
};

double Evaluate(const double c[8], const hvtest::V3& x)
{
  return c[0] + c[1] * x[0] + c[2] * x[1] + c[3] * x[2] + c[4] * x[0] * x[1] + c[5] * x[0] * x[2] +
    c[6] * x[1] * x[2] + c[7] * x[0] * x[1] * x[2];
}
}

int TestReferenceClosedForms(int, char*[])
{
  const double bounds[6] = { -0.5, 0.7, -0.4, 0.6, -0.3, 0.5 };
  const Field fields[] = {
    { "constant field, jittered mesh", { 0.55, 0, 0, 0, 0, 0, 0, 0 }, 0.35 },
    { "linear field, jittered mesh", { 0.5, 0.45, -0.3, 0.35, 0, 0, 0, 0 }, 0.35 },
    { "trilinear field, axis-aligned grid", { 0.5, 0.2, -0.15, 0.1, 0.6, -0.5, 0.7, 1.8 }, 0.0 },
  };

  // Transfer function: several nodes with different slopes, RGB space (linear in s,
  // so VTK's evaluation is exactly the piecewise-linear function integrated).
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(0.0, 0.2, 0.3, 1.0);
  color->AddRGBPoint(0.4, 0.1, 0.9, 0.4);
  color->AddRGBPoint(0.6, 1.0, 0.8, 0.1);
  color->AddRGBPoint(1.0, 0.9, 0.1, 0.2);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0.0, 0.2);
  opacity->AddPoint(0.3, 1.6);
  opacity->AddPoint(0.45, 0.1);
  opacity->AddPoint(0.55, 2.4);
  opacity->AddPoint(1.0, 0.5);
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(0.6);
  const hvtest::DirectTransferFunction direct{ color, opacity, 0.6 };
  const double nodes[] = { 0.0, 0.3, 0.4, 0.45, 0.55, 0.6, 1.0 };

  struct View
  {
    const char* Name;
    hvtest::V3 Position, Focal;
    bool Parallel;
  };
  const View views[] = {
    { "perspective, outside", { 2.2, -1.6, 1.4 }, { 0.1, 0.1, 0.1 }, false },
    { "parallel, outside", { -1.5, 2.0, -1.2 }, { 0.1, 0.1, 0.1 }, true },
    { "perspective, camera inside", { 0.05, -0.1, 0.02 }, { 0.6, 0.5, 0.4 }, false },
  };
  const int size = 40;
  for (const Field& field : fields)
  {
    const int n = field.Jitter > 0 ? 5 : 4;
    vtkSmartPointer<vtkUnstructuredGrid> mesh = hvtest::BoxMesh(n, field.Jitter, field.Coefficients, bounds);
    for (const View& view : views)
    {
      vtkNew<vtkCamera> camera;
      hvtest::SetCamera(camera, view.Position, view.Focal, { 0, 0, 1 }, 40.0, 0.01, 10.0);
      camera->SetParallelProjection(view.Parallel);
      camera->SetParallelScale(0.9);
      vtkNew<vtkHexahedralReferenceRenderer> renderer;
      renderer->SetInputData(mesh);
      renderer->SetVolumeProperty(property);
      renderer->SetCamera(camera);
      renderer->SetImageSize(size, size);
      renderer->Update();

      std::vector<std::array<double, 4>> truth(size * size);
      int empty = 0;
      for (int j = 0; j < size; ++j)
      {
        for (int i = 0; i < size; ++i)
        {
          const hvtest::Ray ray = hvtest::PixelRay(camera, size, size, i, j);
          double t0, t1;
          std::array<double, 4>& px = truth[j * size + i];
          px = { 0, 0, 0, 0 };
          if (!hvtest::BoxInterval(bounds, ray, t0, t1))
          {
            ++empty;
            continue;
          }
          const double rayLength = hvtest::Norm(ray.Direction);
          const hvtest::V3 start = hvtest::Add(ray.Origin, hvtest::Scale(ray.Direction, t0));
          const hvtest::V3 unit = hvtest::Scale(ray.Direction, 1.0 / rayLength);
          const double length = (t1 - t0) * rayLength;
          auto s = [&](double x) { return Evaluate(field.Coefficients, hvtest::Add(start, hvtest::Scale(unit, x))); };
          std::vector<double> splits;
          for (double node : nodes)
          {
            hvtest::AppendCrossings(s, length, node, splits);
          }
          px = hvtest::BruteForceIntegral(s, length, splits, direct, 24);
        }
      }
      int where = -1;
      const double error = hvtest::MaxDifference(renderer->GetOutput(), truth, &where);
      std::cout << field.Name << ", " << view.Name << ": max error " << error << " (pixel " << where % size << ","
                << where / size << "), " << renderer->GetNumberOfFieldEvaluations() << " field evaluations, "
                << renderer->GetNumberOfUnclosedCrossings() << " unclosed crossings\n";
      HV_CHECK(error <= 1e-5, field.Name << ", " << view.Name << ": max error " << error);
      HV_CHECK(empty < size * size, "the view misses the mesh");
      HV_CHECK(renderer->GetNumberOfUnclosedCrossings() == 0, "unclosed crossings");
    }
  }
  return EXIT_SUCCESS;
}
