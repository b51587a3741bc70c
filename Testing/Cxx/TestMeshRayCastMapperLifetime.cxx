// vtkMeshRayCastMapper's GL lifetime and shader variants, for both mesh mappers:
// - one linked program per variant: a new quadrature order or integration method
//   links one more, going back to a variant seen before links none;
// - IsRenderSupported says yes on this window, no (with a reason) without one;
// - the mapper released (ReleaseGraphicsResources, through its resource callback with
//   the context pushed) holds no program; the next render uploads everything again and
//   draws the same image;
// - a window that releases its graphics resources while the mappers still hold GL
//   objects (what Finalize and a remap do first) releases theirs through the callback;
//   the window deleted before its mappers leaves them safe to delete;
// - a window finalised while the mapper lives, its renderer moved to a new window
//   object: the next frame raises no GL error, uploads everything into the new context
//   and draws the first window's image.
// The checks above share one window, never reconnected: several X connections in one
// process are fragile under Xvfb ("bad X server connection"), and VTK 9.2's window
// does not draw again after its own ReleaseGraphicsResources without a new connection.
// So the finalised window is never drawn again: the second frame gets a new window
// object (what an application that closes a view and opens another does).
#include "HexVolumeMapperTestUtilities.h"

#include "vtkHexahedraToTetrahedra.h"
#include "vtkTetrahedralRayCastMapper.h"

#include <cstdlib>

namespace
{
// Render, then check the variant count.
bool RenderAndCount(vtkRenderWindow* window, vtkMeshRayCastMapper* mapper, int expected, const char* what)
{
  window->Render();
  hvtest::ExitOnGLError(window, what);
  const int variants = mapper->GetNumberOfShaderVariants();
  std::cout << mapper->GetClassName() << ", " << what << ": " << variants << " shader variants\n";
  return variants == expected;
}

int CheckLifetime(
  vtkRenderWindow* window, vtkUnstructuredGrid* mesh, vtkMeshRayCastMapper* mapper, vtkHexahedralRayCastMapper* hex)
{
  double bounds[6], range[2];
  mesh->GetBounds(bounds);
  mesh->GetPointData()->GetScalars()->GetRange(range);
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  vtkNew<vtkVolumeProperty> property;
  hvtest::CoolToWarm(property, range[0], range[1], 0.1);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);
  renderer->AddVolume(volume);
  hvtest::AimCamera(renderer->GetActiveCamera(), bounds, 30.0, 25.0);
  mapper->SetInputData(mesh);

  HV_CHECK(RenderAndCount(window, mapper, 1, "first frame"), "one program after the first frame");
  HV_CHECK(mapper->IsRenderSupported(window, property) == 1, "not supported here: " << mapper->GetSupportMessage());
  HV_CHECK(mapper->IsRenderSupported(nullptr, property) == 0 && *mapper->GetSupportMessage(),
    "no window, and supported anyway (or without a reason)");
  if (hex)
  {
    hex->SetQuadratureOrder(8);
    HV_CHECK(RenderAndCount(window, mapper, 2, "order 8"), "a new order links a new variant");
    hex->SetIntegrationMethodToAdaptiveLinear();
    HV_CHECK(RenderAndCount(window, mapper, 3, "adaptive"), "a new method links a new variant");
    hex->SetIntegrationMethodToQuadrature();
    hex->SetQuadratureOrder(4);
    HV_CHECK(RenderAndCount(window, mapper, 3, "order 4 again"), "a variant seen before was linked again");
  }
  renderer->GetActiveCamera()->Azimuth(15.0);
  HV_CHECK(RenderAndCount(window, mapper, hex ? 3 : 1, "camera move"), "a camera move linked a program");
  vtkSmartPointer<vtkImageData> before = hvtest::GrabRGB(window);
  const int geometryUploads = mapper->GetGeometryUploadCount();

  // The mapper lets go of everything, through its resource callback.
  mapper->ReleaseGraphicsResources(window);
  std::cout << "after the mapper's release: " << mapper->GetNumberOfShaderVariants() << " shader variants\n";
  HV_CHECK(mapper->GetNumberOfShaderVariants() == 0, "the release left the mapper its programs");
  HV_CHECK(RenderAndCount(window, mapper, 1, "first frame after the release"), "one program after the next frame");
  HV_CHECK(mapper->GetGeometryUploadCount() == geometryUploads + 1, "the mesh was not uploaded again");
  vtkSmartPointer<vtkImageData> after = hvtest::GrabRGB(window);
  const hvtest::ImageErrors e = hvtest::Compare8Bit(after, before);
  std::cout << "image after the release against before: max " << e.Maximum << "/255, " << hvtest::LitPixels(after)
            << " lit pixels\n";
  HV_CHECK(hvtest::LitPixels(after) > 100, "nothing drawn after the release");
  HV_CHECK(e.Maximum == 0, "the frame after the release differs by " << e.Maximum << "/255");
  window->RemoveRenderer(renderer);
  return EXIT_SUCCESS;
}

// Both mappers drawn; the window releases its resources, then is deleted, while the
// mappers live on; then the mappers.
int CheckWindowFirst(vtkSmartPointer<vtkRenderWindow>& window, vtkUnstructuredGrid* mesh, vtkUnstructuredGrid* tets)
{
  auto hex = vtkSmartPointer<vtkHexahedralRayCastMapper>::New();
  auto tet = vtkSmartPointer<vtkTetrahedralRayCastMapper>::New();
  hex->SetInputData(mesh);
  tet->SetInputData(tets);
  {
    vtkNew<vtkRenderer> renderer;
    window->AddRenderer(renderer);
    vtkNew<vtkVolumeProperty> property;
    hvtest::CoolToWarm(property, 0.0, 1.0, 0.1);
    for (vtkMeshRayCastMapper* mapper : { static_cast<vtkMeshRayCastMapper*>(hex), static_cast<vtkMeshRayCastMapper*>(tet) })
    {
      vtkNew<vtkVolume> volume;
      volume->SetMapper(mapper);
      volume->SetProperty(property);
      renderer->AddVolume(volume);
    }
    renderer->ResetCamera();
    window->Render();
    hvtest::ExitOnGLError(window, "before the window goes");
    HV_CHECK(hex->GetNumberOfShaderVariants() == 1 && tet->GetNumberOfShaderVariants() == 1, "no program to release");
    window->ReleaseGraphicsResources(window); // what Finalize does first
    std::cout << "after the window's release: " << hex->GetNumberOfShaderVariants() << " and "
              << tet->GetNumberOfShaderVariants() << " shader variants\n";
    HV_CHECK(hex->GetNumberOfShaderVariants() == 0 && tet->GetNumberOfShaderVariants() == 0,
      "the window's release left the mappers their programs");
    renderer->RemoveAllViewProps();
    window->RemoveRenderer(renderer);
  }
  window = nullptr; // the last reference: the window and its context go
  hex->ReleaseGraphicsResources(nullptr); // nothing left to release, and nothing to crash on
  hex = nullptr;
  tet = nullptr;
  std::cout << "a window released and deleted before its mappers: fine\n";
  return EXIT_SUCCESS;
}

// The window finalised under the living mapper, the scene moved to a new window.
int CheckNewWindow(vtkUnstructuredGrid* mesh, vtkMeshRayCastMapper* mapper)
{
  double bounds[6], range[2];
  mesh->GetBounds(bounds);
  mesh->GetPointData()->GetScalars()->GetRange(range);
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkVolumeProperty> property;
  hvtest::CoolToWarm(property, range[0], range[1], 0.1);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);
  renderer->AddVolume(volume);
  hvtest::AimCamera(renderer->GetActiveCamera(), bounds, 30.0, 25.0);
  mapper->SetInputData(mesh);

  auto first = vtkSmartPointer<vtkRenderWindow>::New();
  first->SetSize(48, 48);
  first->AddRenderer(renderer);
  first->Render();
  hvtest::ExitOnGLError(first, "the first window's frame");
  vtkSmartPointer<vtkImageData> before = hvtest::GrabRGB(first);
  const int geometryUploads = mapper->GetGeometryUploadCount();
  first->Finalize();
  std::cout << mapper->GetClassName() << ", after the window's Finalize: " << mapper->GetNumberOfShaderVariants()
            << " shader variants\n";
  HV_CHECK(mapper->GetNumberOfShaderVariants() == 0, "Finalize left the mapper its programs");
  first->RemoveRenderer(renderer);
  first = nullptr;

  vtkNew<vtkRenderWindow> second;
  second->SetSize(48, 48);
  second->AddRenderer(renderer);
  second->Render();
  hvtest::ExitOnGLError(second, "the new window's frame");
  vtkSmartPointer<vtkImageData> after = hvtest::GrabRGB(second);
  const hvtest::ImageErrors e = hvtest::Compare8Bit(after, before);
  std::cout << mapper->GetClassName() << ", the new window's frame against the first window's: RMSE " << e.RMSE
            << "/255, max " << e.Maximum << "/255; lit pixels " << hvtest::LitPixels(before) << " and "
            << hvtest::LitPixels(after) << "; geometry uploads " << geometryUploads << " then "
            << mapper->GetGeometryUploadCount() << "\n";
  HV_CHECK(mapper->GetNumberOfShaderVariants() == 1, "the new window's frame did not link its program");
  HV_CHECK(mapper->GetGeometryUploadCount() == geometryUploads + 1, "the mesh was not uploaded to the new context");
  HV_CHECK(hvtest::LitPixels(before) > 100 && hvtest::LitPixels(after) > 100, "nothing drawn in one of the windows");
  // The same program on the same driver: the same pixels (a bound of one level leaves
  // room for a driver that rounds differently in a new context, and no more).
  HV_CHECK(e.Maximum <= 1.0 && e.NonFinite == 0, "the new window's frame differs by " << e.Maximum << "/255");
  second->RemoveRenderer(renderer);
  return EXIT_SUCCESS;
}
}

int TestMeshRayCastMapperLifetime(int, char*[])
{
  vtkNew<vtkHexahedralTestMeshSource> source;
  source->SetResolution(6, 8, 4);
  source->Update();
  vtkUnstructuredGrid* mesh = source->GetOutput();
  auto window = vtkSmartPointer<vtkRenderWindow>::New();
  window->SetSize(48, 48);
  {
    vtkNew<vtkHexahedralRayCastMapper> hex;
    HV_RUN(CheckLifetime(window, mesh, hex, hex));
  }
  vtkNew<vtkHexahedraToTetrahedra> split;
  split->SetInputData(mesh);
  split->Update();
  {
    vtkNew<vtkTetrahedralRayCastMapper> tet;
    HV_RUN(CheckLifetime(window, split->GetOutput(), tet, nullptr));
  }
  HV_RUN(CheckWindowFirst(window, mesh, split->GetOutput()));
  {
    vtkNew<vtkHexahedralRayCastMapper> hex;
    HV_RUN(CheckNewWindow(mesh, hex));
    vtkNew<vtkTetrahedralRayCastMapper> tet;
    HV_RUN(CheckNewWindow(split->GetOutput(), tet));
  }
  return EXIT_SUCCESS;
}
