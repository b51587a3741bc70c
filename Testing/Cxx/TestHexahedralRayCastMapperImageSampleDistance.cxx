// Image sample distance (issue #16): a still frame with auto-adjustment on is the image
// of a frame with it off at distance 1, to the bit; distance 2 casts a quarter of the
// rays (fewer cell segments) and its bilinear reconstruction stays close to the still
// image; a tiny allotted render time (the window's desired update rate) makes the
// mapper choose a distance > 1 within its maximum, and the next still frame is exact
// again. Nothing is uploaded again when the distance changes.
#include "HexVolumeMapperTestUtilities.h"

#include <cstdlib>

int TestHexahedralRayCastMapperImageSampleDistance(int, char*[])
{
  vtkNew<vtkHexahedralTestMeshSource> source;
  source->Update();
  vtkUnstructuredGrid* mesh = source->GetOutput();
  double bounds[6];
  mesh->GetBounds(bounds);
  hvtest::MapperScene scene(131, 97); // odd sizes: the coarse grid's last samples clamp
  hvtest::CoolToWarm(scene.Property, 0.0, 1.0, 0.12);
  scene.Mapper->SetInputData(mesh);
  hvtest::AimCamera(scene.Camera(), bounds, 30.0, 25.0);
  vtkHexahedralRayCastMapper* m = scene.Mapper;
  HV_CHECK(m->GetAutoAdjustSampleDistances() && m->GetImageSampleDistance() == 1 &&
      m->GetMinimumImageSampleDistance() == 1 && m->GetMaximumImageSampleDistance() == 10,
    "unexpected defaults");

  // Still: VTK's default desired update rate allots the volume thousands of seconds.
  scene.Render(); // compiles; not a measure of a frame's cost
  vtkSmartPointer<vtkImageData> still = scene.Render();
  HV_CHECK(m->GetLastImageSampleDistance() == 1, "still frame at distance " << m->GetLastImageSampleDistance());
  const vtkIdType stillSegments = m->GetLastNumberOfCellSegments();

  m->AutoAdjustSampleDistancesOff();
  m->SetImageSampleDistance(1);
  const hvtest::ImageErrors exact = hvtest::Compare8Bit(scene.Render(), still);
  HV_CHECK(exact.Maximum == 0.0, "auto-adjusted still frame differs from distance 1: max " << exact.Maximum);

  m->SetImageSampleDistance(2);
  vtkSmartPointer<vtkImageData> coarse = scene.Render();
  const vtkIdType coarseSegments = m->GetLastNumberOfCellSegments();
  const hvtest::ImageErrors e2 = hvtest::Compare8Bit(coarse, still);
  std::cout << "distance 2: " << coarseSegments << " cell segments (still " << stillSegments << "), RMSE " << e2.RMSE
            << "/255, max " << e2.Maximum << "/255\n";
  HV_CHECK(m->GetLastImageSampleDistance() == 2, "distance 2 not used");
  HV_CHECK(coarseSegments > 0 && 3 * coarseSegments < stillSegments,
    "distance 2 integrated " << coarseSegments << " segments, still " << stillSegments);
  HV_CHECK(e2.RMSE <= 8.0, "distance 2: RMSE " << e2.RMSE << "/255 against the still frame");

  // Interactive: a tiny allotted time, the largest distance allowed.
  m->AutoAdjustSampleDistancesOn();
  m->SetMaximumImageSampleDistance(4);
  scene.Window->SetDesiredUpdateRate(1e5);
  scene.Render();
  vtkSmartPointer<vtkImageData> interactive = scene.Render();
  const int chosen = m->GetLastImageSampleDistance();
  const hvtest::ImageErrors ei = hvtest::Compare8Bit(interactive, still);
  std::cout << "allotted " << scene.Volume->GetAllocatedRenderTime() << " s: distance " << chosen << ", RMSE "
            << ei.RMSE << "/255\n";
  HV_CHECK(chosen > 1 && chosen <= 4, "interactive frame at distance " << chosen);

  // Still again: exact.
  scene.Window->SetDesiredUpdateRate(0.0001);
  const hvtest::ImageErrors again = hvtest::Compare8Bit(scene.Render(), still);
  HV_CHECK(m->GetLastImageSampleDistance() == 1, "still frame after interaction at distance "
      << m->GetLastImageSampleDistance());
  HV_CHECK(again.Maximum == 0.0, "still frame after interaction differs: max " << again.Maximum);

  HV_CHECK(m->GetGeometryUploadCount() == 1 && m->GetScalarUploadCount() == 1 &&
      m->GetTransferFunctionUploadCount() == 1,
    "a change of distance uploaded data again");
  return EXIT_SUCCESS;
}
