// Watertightness: a constant field through a jittered unstructured mesh of a box
// (non-planar interior faces, cells shuffled, ids permuted) must give exactly
// alpha = 1 - exp(-tau L), colour = kappa alpha, at every pixel, whatever the view:
// a ray that slipped through a crack between cells, or crossed a face twice, would
// show. 60 random views (perspective and parallel, some from inside the box),
// within 1/255 at every pixel, and no lost rays.
#include "HexVolumeMapperTestUtilities.h"

#include <cstdlib>
#include <random>

int TestHexahedralRayCastMapperWatertight(int argc, char* argv[])
{
  const double bounds[6] = { -0.6, 0.6, -0.5, 0.5, -0.4, 0.4 };
  const double constant[8] = { 0.5, 0, 0, 0, 0, 0, 0, 0 };
  vtkSmartPointer<vtkUnstructuredGrid> mesh = hvtest::BoxMesh(6, 0.4, constant, bounds);
  const int size = 64;
  hvtest::MapperScene scene(size, size);
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(0.0, 0.9, 0.7, 0.3);
  color->AddRGBPoint(1.0, 0.9, 0.7, 0.3);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0.0, 0.6);
  opacity->AddPoint(1.0, 0.6);
  scene.Property->SetColor(color);
  scene.Property->SetScalarOpacity(opacity);
  scene.Property->SetScalarOpacityUnitDistance(0.5);
  const double tau = 0.6 / 0.5;
  scene.Mapper->SetInputData(mesh);

  std::mt19937 rng(21);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  double worst = 0.0;
  for (int view = 0; view < 60; ++view)
  {
    vtkCamera* camera = scene.Camera();
    const bool inside = view % 6 == 5;
    const bool parallel = view % 4 == 1;
    hvtest::V3 position = inside ? hvtest::V3{ 0.3 * uniform(rng), 0.3 * uniform(rng), 0.2 * uniform(rng) }
                                 : hvtest::V3{ 2.5 * uniform(rng), 2.5 * uniform(rng), 2.5 * uniform(rng) };
    if (!inside && hvtest::Norm(position) < 1.5)
    {
      position = hvtest::Scale(position, 1.5 / std::max(hvtest::Norm(position), 1e-3));
    }
    const hvtest::V3 focal{ 0.2 * uniform(rng), 0.2 * uniform(rng), 0.2 * uniform(rng) };
    hvtest::SetCamera(camera, position, inside ? hvtest::V3{ 0.5 * uniform(rng), 0.5 * uniform(rng), 1.0 } : focal,
      { 0.1 * uniform(rng), 0.2, 1.0 }, 40.0, inside ? 0.01 : 0.2, 8.0);
    camera->OrthogonalizeViewUp();
    camera->SetParallelProjection(parallel && !inside);
    camera->SetParallelScale(0.9);
    vtkSmartPointer<vtkImageData> image = scene.Render();

    HV_CHECK(scene.Mapper->GetLastNumberOfLostRays() == 0,
      "view " << view << ": " << scene.Mapper->GetLastNumberOfLostRays() << " lost rays");
    // Closed form per pixel: the ray's length inside the box.
    unsigned char* px = static_cast<unsigned char*>(image->GetScalarPointer());
    double viewWorst = 0.0;
    int worstPixel[2] = { -1, -1 };
    double worstExpected = 0.0, worstGot = 0.0;
    for (int j = 0; j < size; ++j)
    {
      for (int i = 0; i < size; ++i)
      {
        const hvtest::Ray ray = hvtest::PixelRay(camera, size, size, i, j);
        double t0, t1, alpha = 0.0;
        if (hvtest::BoxInterval(bounds, ray, t0, t1))
        {
          alpha = 1.0 - std::exp(-tau * (t1 - t0) * hvtest::Norm(ray.Direction));
        }
        const double expected[3] = { 0.9 * alpha, 0.7 * alpha, 0.3 * alpha };
        for (int c = 0; c < 3; ++c)
        {
          const double e = std::abs(px[3 * (j * size + i) + c] - 255.0 * expected[c]);
          if (e > viewWorst)
          {
            viewWorst = e;
            worstPixel[0] = i;
            worstPixel[1] = j;
            worstExpected = 255.0 * expected[c];
            worstGot = px[3 * (j * size + i) + c];
          }
        }
      }
    }
    worst = std::max(worst, viewWorst);
    if (viewWorst > 1.5)
    {
      hvtest::WritePNG(image, hvtest::TemporaryPath(argc, argv, "WatertightFailure.png"));
    }
    HV_CHECK(viewWorst <= 1.0 + 0.5,
      "view " << view << (inside ? " (inside)" : "") << (parallel ? " (parallel)" : "") << ": max error "
              << viewWorst << "/255 at pixel " << worstPixel[0] << "," << worstPixel[1] << " (" << worstGot
              << " instead of " << worstExpected << ")");
  }
  std::cout << "60 views: max error " << worst << "/255 against 1 - exp(-tau L), no lost rays\n";
  return EXIT_SUCCESS;
}
