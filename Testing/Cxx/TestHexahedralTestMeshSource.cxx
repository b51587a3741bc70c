// The built-in mesh: cell count, orientation (right- and left-handed), faces that
// are not planar, a volume that jitter does not change (only interior vertices
// move), non-convexity, reproducibility; and a regression image of its surface
// rendered by VTK (vtkRegressionTestImageThreshold).
#include "HexVolumeTestUtilities.h"
#include "vtkActor.h"
#include "vtkDataSetSurfaceFilter.h"
#include "vtkDoubleArray.h"
#include "vtkHexVolumeNumerics.h"
#include "vtkHexahedralMesh.h"
#include "vtkHexahedralTestMeshSource.h"
#include "vtkPolyDataMapper.h"
#include "vtkRegressionTestImage.h"
#include "vtkRenderWindow.h"
#include "vtkRenderWindowInteractor.h"
#include "vtkRenderer.h"

#include <cmath>
#include <cstdlib>

namespace
{
// Exact volume of the trilinear cells: det J has degree <= 2 in each parametric
// variable, so the 2x2x2 Gauss rule integrates it exactly. (vtkCellSizeFilter splits
// hexahedra into tetrahedra, which is not exact for non-planar faces.)
double TotalVolume(vtkUnstructuredGrid* grid)
{
  namespace hvn = vtkHexVolumeNumerics;
  const double g[2] = { 0.5 - 0.5 / std::sqrt(3.0), 0.5 + 0.5 / std::sqrt(3.0) };
  double volume = 0.0;
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    vtkIdType n;
    const vtkIdType* ids;
    grid->GetCellPoints(c, n, ids);
    hvn::Vec3<double> x[8], a[8];
    for (int k = 0; k < 8; ++k)
    {
      double p[3];
      grid->GetPoint(ids[k], p);
      x[k] = hvn::Vec3<double>(p[0], p[1], p[2]);
    }
    hvn::TrilinearCoefficients(x, a);
    for (int q = 0; q < 8; ++q)
    {
      const hvn::Vec3<double> r(g[q & 1], g[(q >> 1) & 1], g[(q >> 2) & 1]);
      volume += glm::determinant(hvn::TrilinearJacobian(a, r)) / 8.0;
    }
  }
  return std::abs(volume);
}

// Largest distance of a face's fourth corner from the plane of the other three, over all faces.
double MaxNonPlanarity(vtkHexahedralMesh* mesh)
{
  double worst = 0.0;
  const std::vector<double>& p = mesh->GetPoints();
  for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
  {
    for (int f = 0; f < 6; ++f)
    {
      hvtest::V3 q[4];
      for (int k = 0; k < 4; ++k)
      {
        const vtkIdType id = mesh->GetCellPoints()[8 * c + vtkHexVolumeNumerics::kHexFaces[f][k]];
        q[k] = { p[3 * id], p[3 * id + 1], p[3 * id + 2] };
      }
      const hvtest::V3 a = hvtest::Sub(q[1], q[0]), b = hvtest::Sub(q[3], q[0]), d = hvtest::Sub(q[2], q[0]);
      const hvtest::V3 n = { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
      const double len = hvtest::Norm(n);
      if (len > 0)
      {
        worst = std::max(worst, std::abs(n[0] * d[0] + n[1] * d[1] + n[2] * d[2]) / len);
      }
    }
  }
  return worst;
}
}

int TestHexahedralTestMeshSource(int argc, char* argv[])
{
  vtkNew<vtkHexahedralTestMeshSource> source;
  source->Update();
  vtkUnstructuredGrid* grid = source->GetOutput();
  HV_CHECK(grid->GetNumberOfCells() == 6 * 24 * 6, "cells: " << grid->GetNumberOfCells());
  HV_CHECK(grid->GetNumberOfPoints() == 7 * 25 * 7, "points: " << grid->GetNumberOfPoints());
  vtkNew<vtkHexahedralMesh> mesh;
  HV_CHECK(mesh->Build(grid), "mesh build");
  HV_CHECK(mesh->GetNumberOfInvertedCells() == 0 && mesh->GetNumberOfDegenerateCells() == 0,
    "inverted " << mesh->GetNumberOfInvertedCells() << ", degenerate " << mesh->GetNumberOfDegenerateCells());
  const double nonPlanar = MaxNonPlanarity(mesh);
  HV_CHECK(nonPlanar > 0.01, "faces are (nearly) planar: " << nonPlanar);
  // Boundary faces of the structured block: 2 (6*24 + 24*6 + 6*6).
  HV_CHECK(mesh->GetNumberOfBoundaryFaces() == 2 * (6 * 24 + 24 * 6 + 6 * 6),
    "boundary faces " << mesh->GetNumberOfBoundaryFaces());
  // Genuinely unstructured: the first cells are not neighbours in id order.
  const vtkIdType* first = &mesh->GetCellPoints()[0];
  HV_CHECK(first[1] != first[0] + 1 || first[2] != first[1] + 1, "corner ids look structured");

  // Jitter moves interior vertices only: the volume is that of the unjittered mesh.
  vtkNew<vtkHexahedralTestMeshSource> straight;
  straight->SetJitter(0.0);
  straight->Update();
  const double v1 = TotalVolume(grid), v0 = TotalVolume(straight->GetOutput());
  HV_CHECK(std::abs(v1 - v0) < 1e-9 * v0, "volume " << v1 << " vs unjittered " << v0);
  // ... and close to the analytic sector volume (bilinear faces cut the curved walls).
  const double sector = 1.5 * vtkMath::Pi() / 2.0 * (1.0 - 0.25) * 0.5;
  HV_CHECK(std::abs(v0 - sector) < 0.02 * sector, "volume " << v0 << " vs sector " << sector);

  // Left-handed variant: every cell inverted, same geometry.
  vtkNew<vtkHexahedralTestMeshSource> inverted;
  inverted->InvertOrderingOn();
  inverted->Update();
  vtkNew<vtkHexahedralMesh> invertedMesh;
  invertedMesh->Build(inverted->GetOutput());
  HV_CHECK(invertedMesh->GetNumberOfInvertedCells() == grid->GetNumberOfCells(),
    "inverted cells " << invertedMesh->GetNumberOfInvertedCells());

  // Same seed, same mesh.
  vtkNew<vtkHexahedralTestMeshSource> again;
  again->Update();
  double pa[3], pb[3];
  grid->GetPoint(100, pa);
  again->GetOutput()->GetPoint(100, pb);
  HV_CHECK(pa[0] == pb[0] && pa[1] == pb[1] && pa[2] == pb[2], "not reproducible");

  // Regression image of the surface, coloured by the point scalar.
  vtkNew<vtkDataSetSurfaceFilter> surface;
  surface->SetInputConnection(source->GetOutputPort());
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(surface->GetOutputPort());
  mapper->SetScalarRange(0.0, 1.0);
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  vtkNew<vtkRenderer> renderer;
  renderer->AddActor(actor);
  renderer->SetBackground(0.2, 0.2, 0.25);
  vtkNew<vtkRenderWindow> window;
  window->SetSize(200, 200);
  window->AddRenderer(renderer);
  vtkNew<vtkRenderWindowInteractor> interactor;
  interactor->SetRenderWindow(window);
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetPosition(1.8, -3.2, 2.4);
  camera->SetFocalPoint(0.0, 0.0, 0.25);
  camera->SetViewUp(0, 0, 1);
  renderer->ResetCameraClippingRange();
  window->Render();
  const int result = vtkRegressionTestImageThreshold(window, 0.05);
  if (result == vtkRegressionTester::DO_INTERACTOR)
  {
    interactor->Start();
  }
  return result == vtkRegressionTester::FAILED ? EXIT_FAILURE : EXIT_SUCCESS;
}
