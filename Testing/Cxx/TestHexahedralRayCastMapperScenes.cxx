// The GPU mapper against the reference renderer in the situations a scene throws at
// it: rays that leave the non-convex built-in mesh and re-enter it, the camera (and
// the near plane) inside the mesh, opaque geometry inside the volume (rays stop at
// its depth, the volume composites over it), and cell scalars. Quadrature of order 8:
// RMSE <= 1/255 and max <= 4/255 each, no lost rays.
#include "HexVolumeMapperTestUtilities.h"

#include "vtkActor.h"
#include "vtkPolyDataMapper.h"
#include "vtkProperty.h"
#include "vtkSphereSource.h"

#include <cstdlib>

namespace
{
int Check(const char* name, const hvtest::ImageErrors& e, vtkHexahedralRayCastMapper* mapper)
{
  std::cout << name << ": RMSE " << e.RMSE << "/255, max " << e.Maximum << "/255, lost rays "
            << mapper->GetLastNumberOfLostRays() << ", crossings " << mapper->GetLastNumberOfCrossings() << "\n";
  HV_CHECK(e.RMSE <= 1.0 && e.Maximum <= 4.0, name << ": RMSE " << e.RMSE << " max " << e.Maximum);
  HV_CHECK(mapper->GetLastNumberOfLostRays() == 0, name << ": lost rays");
  return EXIT_SUCCESS;
}
}

int TestHexahedralRayCastMapperScenes(int argc, char* argv[])
{
  vtkNew<vtkHexahedralTestMeshSource> source;
  source->Update();
  vtkUnstructuredGrid* mesh = source->GetOutput();
  double bounds[6];
  mesh->GetBounds(bounds);
  const int size = 128;
  hvtest::MapperScene scene(size, size);
  scene.Window->SetMultiSamples(0); // opaque geometry edges: one depth per pixel
  hvtest::CoolToWarm(scene.Property, 0.0, 1.0, 0.12);
  scene.Mapper->SetInputData(mesh);
  scene.Mapper->SetQuadratureOrder(8);
  vtkCamera* camera = scene.Camera();

  // 1. Re-entry: looking across the missing quadrant of the 270-degree sector, rays
  // leave the mesh and enter it again.
  hvtest::AimCamera(camera, bounds, 135.0, 5.0);
  {
    vtkSmartPointer<vtkImageData> gpu = scene.Render();
    const hvtest::ImageErrors e =
      hvtest::Compare8Bit(gpu, hvtest::ReferenceImage(mesh, scene.Property, camera, size, size));
    if (Check("non-convex re-entry", e, scene.Mapper))
    {
      return EXIT_FAILURE;
    }
    // Re-entry happened: more than two boundary crossings per covered pixel on average.
    vtkIdType lit = 0;
    unsigned char* px = static_cast<unsigned char*>(gpu->GetScalarPointer());
    for (int p = 0; p < size * size; ++p)
    {
      lit += (px[3 * p] | px[3 * p + 1] | px[3 * p + 2]) ? 1 : 0;
    }
    const double perPixel = double(scene.Mapper->GetLastNumberOfCrossings()) / std::max<vtkIdType>(lit, 1);
    std::cout << "  " << perPixel << " boundary crossings per lit pixel\n";
    HV_CHECK(perPixel > 2.5, "the view shows no re-entry (" << perPixel << " crossings per pixel)");
  }

  // 2. Camera inside the material of the sector, perspective; then parallel projection
  // with the near plane inside the mesh.
  hvtest::SetCamera(camera, { 0.75 * std::cos(0.3), 0.75 * std::sin(0.3), 0.2 },
    { 0.75 * std::cos(1.4), 0.75 * std::sin(1.4), 0.3 }, { 0, 0, 1 }, 60.0, 0.01, 5.0);
  if (Check("camera inside", hvtest::Compare8Bit(scene.Render(), hvtest::ReferenceImage(mesh, scene.Property, camera, size, size)),
        scene.Mapper))
  {
    return EXIT_FAILURE;
  }
  hvtest::SetCamera(camera, { 0.0, -0.75, 0.25 }, { 0.0, 1.0, 0.25 }, { 0, 0, 1 }, 30.0, 0.05, 5.0);
  camera->ParallelProjectionOn();
  camera->SetParallelScale(0.6);
  if (Check("parallel, near plane inside",
        hvtest::Compare8Bit(scene.Render(), hvtest::ReferenceImage(mesh, scene.Property, camera, size, size)),
        scene.Mapper))
  {
    return EXIT_FAILURE;
  }
  camera->ParallelProjectionOff();

  // 3. An opaque sphere inside the volume: reference = the sphere's own image and depth,
  // the reference volume stopped at that depth and composited over it.
  hvtest::AimCamera(camera, bounds, 30.0, 25.0);
  vtkNew<vtkSphereSource> sphere;
  sphere->SetCenter(0.75 * std::cos(0.4), 0.75 * std::sin(0.4), 0.25);
  sphere->SetRadius(0.2);
  sphere->SetThetaResolution(32);
  sphere->SetPhiResolution(32);
  vtkNew<vtkPolyDataMapper> sphereMapper;
  sphereMapper->SetInputConnection(sphere->GetOutputPort());
  vtkNew<vtkActor> sphereActor;
  sphereActor->SetMapper(sphereMapper);
  sphereActor->GetProperty()->SetColor(0.2, 0.8, 0.3);
  scene.Renderer->AddActor(sphereActor);
  scene.Volume->VisibilityOff();
  vtkSmartPointer<vtkImageData> background = scene.Render();
  vtkSmartPointer<vtkImageData> depth = scene.Depth();
  scene.Volume->VisibilityOn();
  {
    vtkSmartPointer<vtkImageData> reference =
      hvtest::ReferenceImage(mesh, scene.Property, camera, size, size, nullptr, 0, depth, background);
    if (Check("opaque geometry inside", hvtest::Compare8Bit(scene.Render(), reference), scene.Mapper))
    {
      return EXIT_FAILURE;
    }
    // Without the depth test the volume covers the sphere: the comparison must fail.
    scene.Mapper->UseDepthBufferOff();
    const hvtest::ImageErrors ignored = hvtest::Compare8Bit(scene.Render(), reference);
    scene.Mapper->UseDepthBufferOn();
    std::cout << "  (ignoring the depth buffer instead: max " << ignored.Maximum << "/255)\n";
    HV_CHECK(ignored.Maximum > 20.0, "the depth test makes no difference");
  }
  scene.Renderer->RemoveActor(sphereActor);

  // 4. Cell scalars.
  scene.Mapper->SetScalarModeToUseCellFieldData();
  scene.Mapper->SelectScalarArray("CellScalar");
  if (Check("cell scalars",
        hvtest::Compare8Bit(scene.Render(),
          hvtest::ReferenceImage(mesh, scene.Property, camera, size, size, "CellScalar",
            vtkDataObject::FIELD_ASSOCIATION_CELLS)),
        scene.Mapper))
  {
    return EXIT_FAILURE;
  }
  (void)argc;
  (void)argv;
  return EXIT_SUCCESS;
}
