// ErrorTolerance on the GPU against the reference renderer (64x64, 8-bit framebuffer,
// so 1/255 of rounding on top of the tolerance): for tolerances 1/16 to 1/1024, both
// methods' worst pixel is within the tolerance + 1/255 on analytic fields (linear and
// trilinear on one cell, trilinear on 3x3x3 cells, the same jittered), on strongly
// non-affine cells (an annulus sector of 3 cells over 120 degrees with inner radius
// 0.15, plain and twisted) and on the Blunt Fin and disk_out_ref. At the default
// tolerance (1/512) the annulus sectors and the adaptive method on the 3x3x3 trilinear
// field are within 2/255, and the image with rays deferred to the full variant
// (SetDeferRefinement, the default) is the full variant's alone, pixel for pixel, with
// some rays deferred over the cases (and where rays were, at image sample distance 2
// too, and in bands of 10 rows: MaximumRayStateBufferSize). Tolerance 0 (the fixed rule)
// is printed for comparison.
#include "HexVolumeMapperTestUtilities.h"

#include "vtkCellArray.h"
#include "vtkDoubleArray.h"
#include "vtkPointData.h"
#include "vtkPoints.h"

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

namespace
{
/// Three hexahedra over 120 degrees of an annulus (inner radius 0.15 of the outer,
/// straight edges, height 0.5); `twist` turns the top layer by that many degrees.
/// Point scalars "Scalar": a smooth field of the point.
vtkSmartPointer<vtkUnstructuredGrid> AnnulusSector(double twist)
{
  const double pi = std::acos(-1.0);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkDoubleArray> scalars;
  scalars->SetName("Scalar");
  const double radii[2] = { 0.15, 1.0 };
  for (int k = 0; k < 2; ++k)
  {
    for (int i = 0; i <= 3; ++i)
    {
      for (int j = 0; j < 2; ++j)
      {
        const double angle = (40.0 * i + (k ? twist : 0.0)) * pi / 180.0;
        const double x = radii[j] * std::cos(angle), y = radii[j] * std::sin(angle), z = 0.5 * k;
        points->InsertNextPoint(x, y, z);
        scalars->InsertNextValue(0.5 + 0.3 * std::sin(2.5 * x + 0.5) * std::cos(2.0 * y) + 0.2 * z);
      }
    }
  }
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->SetPoints(points);
  grid->GetPointData()->SetScalars(scalars);
  auto id = [](int i, int j, int k) { return vtkIdType(j + 2 * (i + 4 * k)); };
  for (int i = 0; i < 3; ++i)
  {
    const vtkIdType ids[8] = { id(i, 0, 0), id(i, 1, 0), id(i + 1, 1, 0), id(i + 1, 0, 0), id(i, 0, 1),
      id(i, 1, 1), id(i + 1, 1, 1), id(i + 1, 0, 1) };
    grid->InsertNextCell(VTK_HEXAHEDRON, 8, ids);
  }
  return grid;
}

struct Case
{
  std::string Name;
  vtkSmartPointer<vtkUnstructuredGrid> Mesh;
  const char* Array;
  double UnitDistanceFraction; // of the largest extent
  bool CurvedCase;            // the annulus sectors (the default-tolerance bound)
  bool TrilinearBox;          // the 3x3x3 trilinear field (the adaptive default bound)
};
}

int TestHexahedralRayCastMapperErrorTolerance(int argc, char* argv[])
{
  const double linear[8] = { 0.2, 0.5, 0.3, 0.4, 0, 0, 0, 0 };
  const double trilinear[8] = { 0.1, 0.9, -0.6, 0.7, 1.2, -1.1, 0.8, 2.5 };
  std::vector<Case> cases = {
    { "linear, one cell", hvtest::BoxMesh(1, 0.0, linear), "Scalar", 0.25, false, false },
    { "trilinear, one cell", hvtest::BoxMesh(1, 0.0, trilinear), "Scalar", 0.25, false, false },
    { "trilinear, 3x3x3", hvtest::BoxMesh(3, 0.0, trilinear), "Scalar", 0.25, false, true },
    { "trilinear, 3x3x3 jittered", hvtest::BoxMesh(3, 0.25, trilinear), "Scalar", 0.25, false, false },
    { "annulus sector", AnnulusSector(0.0), "Scalar", 0.25, true, false },
    { "annulus sector, twisted", AnnulusSector(25.0), "Scalar", 0.25, true, false },
    { "bluntfin", hvtest::ReadMesh(hvtest::DataPath(argc, argv, "bluntfin/bluntfin.vts")), "Density", 1.0 / 15.0,
      false, false },
    { "disk_out_ref", hvtest::ReadMesh(hvtest::DataPath(argc, argv, "disk_out_ref/disk_out_ref.ex2")), "Temp",
      1.0 / 15.0, false, false },
  };
  const double tolerances[] = { 1.0 / 16.0, 1.0 / 64.0, 1.0 / 255.0, 1.0 / 1024.0 };
  const double views[2][2] = { { 30.0, 25.0 }, { 150.0, -20.0 } };
  const int size = 64;
  hvtest::MapperScene scene(size, size);
  scene.Window->SetMultiSamples(0);
  double worstExcess = -1e30; // max error - (tolerance + 1/255), in 1/255 units
  vtkIdType deferredRays = 0;  // over the default-tolerance frames
  vtkIdType coarseDeferredRays = 0; // the same at image sample distance 2
  int bandedRuns = 0;                // frames with deferred rays rendered in bands too
  const vtkIdType kRayStateBytes = 80; // vtkMeshRayCastMapper::MaximumRayStateBufferSize
  for (const Case& c : cases)
  {
    HV_CHECK(c.Mesh && c.Mesh->GetNumberOfCells() > 0, c.Name << ": not read");
    double range[2];
    c.Mesh->GetPointData()->GetArray(c.Array)->GetRange(range);
    double bounds[6];
    c.Mesh->GetBounds(bounds);
    const double extent = std::max(bounds[1] - bounds[0], std::max(bounds[3] - bounds[2], bounds[5] - bounds[4]));
    hvtest::CoolToWarm(scene.Property, range[0], range[1], extent * c.UnitDistanceFraction);
    scene.Mapper->SetInputData(c.Mesh);
    scene.Mapper->SetScalarModeToUsePointFieldData();
    scene.Mapper->SelectScalarArray(c.Array);
    for (const auto& view : views)
    {
      hvtest::AimCamera(scene.Camera(), bounds, view[0], view[1]);
      vtkSmartPointer<vtkImageData> reference =
        hvtest::ReferenceImage(c.Mesh, scene.Property, scene.Camera(), size, size, c.Array);
      for (int method = 0; method < 2; ++method)
      {
        const char* methodName = method == 0 ? "quadrature-4" : "adaptive";
        scene.Mapper->SetIntegrationMethod(
          method == 0 ? vtkHexahedralRayCastMapper::QUADRATURE : vtkHexahedralRayCastMapper::ADAPTIVE_LINEAR);
        scene.Mapper->SetQuadratureOrder(4);
        std::cout << c.Name << ", view " << view[0] << "/" << view[1] << ", " << methodName << ":";
        for (double tolerance : { 0.0, 1.0 / 512.0, tolerances[0], tolerances[1], tolerances[2], tolerances[3] })
        {
          scene.Mapper->SetErrorTolerance(tolerance);
          vtkSmartPointer<vtkImageData> gpu = scene.Render();
          const hvtest::ImageErrors e = hvtest::Compare8Bit(gpu, reference);
          const vtkIdType lost = scene.Mapper->GetLastNumberOfLostRays();
          std::cout << " tol " << tolerance * 255.0 << ": max " << e.Maximum << " RMSE " << e.RMSE << " ("
                    << scene.Mapper->GetNumberOfCurvedCells() << " curved);";
          HV_CHECK(e.NonFinite == 0 && lost == 0, c.Name << ": non-finite pixels or lost rays " << lost);
          // The swept tolerances (not 0, nor the default, which has its own bound below).
          const bool controlled = tolerance != 0.0 && tolerance != 1.0 / 512.0;
          if (controlled)
          {
            const double bound = 255.0 * tolerance + 1.0;
            worstExcess = std::max(worstExcess, e.Maximum - bound);
            if (e.Maximum > bound)
            {
              hvtest::WritePNG(gpu, hvtest::TemporaryPath(argc, argv, "ErrorToleranceFailure.png"));
              hvtest::WritePNG(reference, hvtest::TemporaryPath(argc, argv, "ErrorToleranceReference.png"));
            }
            HV_CHECK(e.Maximum <= bound, "\n" << c.Name << ", " << methodName << ", tolerance " << tolerance * 255.0
                                               << "/255: max " << e.Maximum << "/255 (bound " << bound << ")");
          }
          if (tolerance == 1.0 / 512.0 && (c.CurvedCase || (c.TrilinearBox && method == 1)))
          {
            HV_CHECK(e.Maximum <= 2.0, "\n" << c.Name << ", " << methodName << ", default tolerance: max "
                                             << e.Maximum << "/255 (bound 2)");
          }
          if (tolerance == 1.0 / 512.0)
          {
            // The rays handed from the variant without the true path (and quadrature's
            // refinement) to the full one (DeferRefinement) give the image the full
            // variant alone gives.
            const vtkIdType deferred = scene.Mapper->GetLastNumberOfDeferredRays();
            deferredRays += deferred;
            scene.Mapper->DeferRefinementOff();
            vtkSmartPointer<vtkImageData> full = scene.Render();
            scene.Mapper->DeferRefinementOn();
            const hvtest::ImageErrors d = hvtest::Compare8Bit(gpu, full);
            std::cout << " (deferred " << deferred << " rays: max "
                      << d.Maximum << " from the full variant);";
            HV_CHECK(d.Maximum == 0.0 && d.NonFinite == 0,
              "\n" << c.Name << ", " << methodName << ": deferring the refinement changed the image by " << d.Maximum
                   << "/255");
            if (deferred > 0)
            {
              // The same in bands of 10 rows (ray states capped), each band's deferred
              // rays resumed before the next band starts.
              scene.Mapper->SetMaximumRayStateBufferSize(kRayStateBytes * size * 10);
              vtkSmartPointer<vtkImageData> banded = scene.Render();
              const int bands = scene.Mapper->GetLastNumberOfBands();
              const vtkIdType bandedDeferred = scene.Mapper->GetLastNumberOfDeferredRays();
              scene.Mapper->SetMaximumRayStateBufferSize(0);
              const hvtest::ImageErrors bd = hvtest::Compare8Bit(banded, full);
              std::cout << " (" << bands << " bands: deferred " << bandedDeferred << ", max " << bd.Maximum << ");";
              bandedRuns += bands > 1 ? 1 : 0;
              HV_CHECK(bands == (size + 9) / 10 && bandedDeferred == deferred && bd.Maximum == 0.0 &&
                  bd.NonFinite == 0,
                "\n" << c.Name << ", " << methodName << ", in " << bands << " bands: " << bandedDeferred
                     << " rays deferred (" << deferred << " in one band), the image off by " << bd.Maximum << "/255");
              // The same with every other ray cast (a coarse grid of rays, the
              // interactive path): the deferred rays come back to their samples.
              scene.Mapper->AutoAdjustSampleDistancesOff();
              scene.Mapper->SetImageSampleDistance(2);
              vtkSmartPointer<vtkImageData> coarse = scene.Render();
              const vtkIdType coarseDeferred = scene.Mapper->GetLastNumberOfDeferredRays();
              scene.Mapper->DeferRefinementOff();
              vtkSmartPointer<vtkImageData> coarseFull = scene.Render();
              scene.Mapper->DeferRefinementOn();
              scene.Mapper->SetImageSampleDistance(1);
              scene.Mapper->AutoAdjustSampleDistancesOn();
              const hvtest::ImageErrors cd = hvtest::Compare8Bit(coarse, coarseFull);
              std::cout << " (sample distance 2: deferred " << coarseDeferred << ", max " << cd.Maximum << ");";
              coarseDeferredRays += coarseDeferred;
              HV_CHECK(cd.Maximum == 0.0 && cd.NonFinite == 0,
                "\n" << c.Name << ", " << methodName << ", sample distance 2: deferring the refinement changed the "
                     << "image by " << cd.Maximum << "/255");
            }
          }
        }
        std::cout << "\n";
      }
    }
  }
  std::cout << "worst max error minus (tolerance + 1/255): " << worstExcess << "/255\n";
  // Blunt Fin and disk_out_ref have curved cells few rays meet: some rays were deferred.
  std::cout << "rays deferred to the full variant: " << deferredRays << "\n";
  std::cout << "at image sample distance 2: " << coarseDeferredRays << "\n";
  HV_CHECK(deferredRays > 0 && coarseDeferredRays > 0, "no ray was deferred to the full variant");
  HV_CHECK(bandedRuns > 0, "no frame with deferred rays was rendered in bands");
  return EXIT_SUCCESS;
}
