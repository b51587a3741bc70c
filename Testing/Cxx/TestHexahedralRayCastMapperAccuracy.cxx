// The GPU mapper against the reference renderer on the built-in mesh, the Blunt Fin
// and disk_out_ref, three views each, 128x128, 8-bit framebuffer: quadrature of order
// 8 within 1/255 RMSE and 4/255 maximum, adaptive linear within 2/255 RMSE, no lost
// rays. The figures are printed (the README quotes them).
#include "HexVolumeMapperTestUtilities.h"

#include <cstdlib>

int TestHexahedralRayCastMapperAccuracy(int argc, char* argv[])
{
  struct Dataset
  {
    const char* Name;
    vtkSmartPointer<vtkUnstructuredGrid> Mesh;
    const char* Array;
  };
  vtkNew<vtkHexahedralTestMeshSource> builtIn;
  builtIn->Update();
  const Dataset datasets[] = {
    { "built-in mesh", builtIn->GetOutput(), "Scalar" },
    { "bluntfin", hvtest::ReadMesh(hvtest::DataPath(argc, argv, "bluntfin/bluntfin.vts")), "Density" },
    { "disk_out_ref", hvtest::ReadMesh(hvtest::DataPath(argc, argv, "disk_out_ref/disk_out_ref.ex2")), "Temp" },
  };
  const double views[3][2] = { { 30.0, 25.0 }, { 150.0, -20.0 }, { 260.0, 60.0 } };
  const int size = 128;
  hvtest::MapperScene scene(size, size);
  double worstQuadratureRMSE = 0, worstQuadratureMax = 0, worstAdaptiveRMSE = 0;
  for (const Dataset& data : datasets)
  {
    HV_CHECK(data.Mesh && data.Mesh->GetNumberOfCells() > 0, data.Name << ": not read");
    double range[2];
    data.Mesh->GetPointData()->GetArray(data.Array)->GetRange(range);
    double bounds[6];
    data.Mesh->GetBounds(bounds);
    const double extent = std::max(bounds[1] - bounds[0], std::max(bounds[3] - bounds[2], bounds[5] - bounds[4]));
    hvtest::CoolToWarm(scene.Property, range[0], range[1], extent / 15.0);
    scene.Mapper->SetInputData(data.Mesh);
    scene.Mapper->SetScalarModeToUsePointFieldData();
    scene.Mapper->SelectScalarArray(data.Array);
    for (const auto& view : views)
    {
      hvtest::AimCamera(scene.Camera(), bounds, view[0], view[1]);
      vtkSmartPointer<vtkImageData> reference =
        hvtest::ReferenceImage(data.Mesh, scene.Property, scene.Camera(), size, size, data.Array);
      scene.Mapper->SetIntegrationMethodToQuadrature();
      scene.Mapper->SetQuadratureOrder(8);
      vtkSmartPointer<vtkImageData> gpu = scene.Render();
      const hvtest::ImageErrors q = hvtest::Compare8Bit(gpu, reference);
      if (q.RMSE > 1.0 || q.Maximum > 4.0)
      {
        hvtest::WritePNG(gpu, hvtest::TemporaryPath(argc, argv, "MapperAccuracyFailure.png"));
        hvtest::WritePNG(reference, hvtest::TemporaryPath(argc, argv, "MapperAccuracyReference.png"));
      }
      const vtkIdType lostQ = scene.Mapper->GetLastNumberOfLostRays();
      scene.Mapper->SetIntegrationMethodToAdaptiveLinear();
      const hvtest::ImageErrors a = hvtest::Compare8Bit(scene.Render(), reference);
      const vtkIdType lostA = scene.Mapper->GetLastNumberOfLostRays();
      std::cout << data.Name << ", azimuth " << view[0] << ", elevation " << view[1]
                << ": quadrature n=8 RMSE " << q.RMSE << "/255 max " << q.Maximum << "/255; adaptive linear RMSE "
                << a.RMSE << "/255 max " << a.Maximum << "/255; lost rays " << lostQ << ", " << lostA << "\n";
      HV_CHECK(q.RMSE <= 1.0 && q.Maximum <= 4.0, data.Name << ": quadrature RMSE " << q.RMSE << " max " << q.Maximum);
      HV_CHECK(a.RMSE <= 2.0, data.Name << ": adaptive linear RMSE " << a.RMSE);
      HV_CHECK(q.NonFinite == 0 && a.NonFinite == 0, "non-finite pixels");
      HV_CHECK(lostQ == 0 && lostA == 0, data.Name << ": lost rays " << lostQ << " " << lostA);
      worstQuadratureRMSE = std::max(worstQuadratureRMSE, q.RMSE);
      worstQuadratureMax = std::max(worstQuadratureMax, q.Maximum);
      worstAdaptiveRMSE = std::max(worstAdaptiveRMSE, a.RMSE);
    }
  }
  std::cout << "worst: quadrature n=8 RMSE " << worstQuadratureRMSE << "/255, max " << worstQuadratureMax
            << "/255; adaptive linear RMSE " << worstAdaptiveRMSE << "/255\n";
  return EXIT_SUCCESS;
}
