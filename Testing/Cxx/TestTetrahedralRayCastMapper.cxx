// vtkTetrahedralRayCastMapper against exact answers: a linear field is exact in
// tetrahedra, so on a jittered box split by vtkHexahedraToTetrahedra the image must match
// the analytic integral along each ray (several views, the camera inside), and on the
// non-convex built-in mesh (planar boundary, linear field) the hexahedral reference.
// Opaque geometry, the upload counters and the memory per cell as for the hexahedral
// mapper. Then the accuracy argument of Miranda & Celes ("Accurate volume rendering of
// unstructured hexahedral meshes"; docs/tetrahedral-path.md), asserted: on the built-in mesh's trilinear
// saddle field the hexahedral mapper (quadrature order 4, adaptive linear) stays within
// its bound of the reference, and the five- and six-way splits are off by at least a
// set RMSE and by at least a set multiple of the hexahedral error, with a smooth map
// and with narrow opacity peaks.
#include "HexVolumeMapperTestUtilities.h"

#include "vtkActor.h"
#include "vtkHexahedraToTetrahedra.h"
#include "vtkPolyDataMapper.h"
#include "vtkProperty.h"
#include "vtkSphereSource.h"
#include "vtkTetrahedralRayCastMapper.h"

#include <algorithm>
#include <cstdlib>
#include <string>

namespace
{
struct TetScene
{
  vtkNew<vtkRenderWindow> Window;
  vtkNew<vtkRenderer> Renderer;
  vtkNew<vtkVolume> Volume;
  vtkNew<vtkTetrahedralRayCastMapper> Mapper;
  vtkNew<vtkVolumeProperty> Property;
  TetScene(int size)
  {
    this->Window->SetSize(size, size);
    this->Window->SetMultiSamples(0);
    this->Window->AddRenderer(this->Renderer);
    this->Renderer->SetBackground(0, 0, 0);
    this->Volume->SetMapper(this->Mapper);
    this->Volume->SetProperty(this->Property);
    this->Renderer->AddVolume(this->Volume);
  }
  vtkSmartPointer<vtkImageData> Render() { return hvtest::RenderRGB(this->Window); }
};

vtkSmartPointer<vtkUnstructuredGrid> Split(vtkUnstructuredGrid* hexes, int mode)
{
  vtkNew<vtkHexahedraToTetrahedra> split;
  split->SetInputData(hexes);
  split->SetSplitMode(mode);
  split->Update();
  return split->GetOutput();
}

double Evaluate(const double c[8], const hvtest::V3& x)
{
  return c[0] + c[1] * x[0] + c[2] * x[1] + c[3] * x[2];
}
}

int TestTetrahedralRayCastMapper(int, char*[])
{
  const int size = 64;
  TetScene scene(size);
  // Several nodes, RGB space: VTK's own evaluation is the piecewise-linear table.
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(0.0, 0.2, 0.3, 1.0);
  color->AddRGBPoint(0.5, 1.0, 0.9, 0.2);
  color->AddRGBPoint(1.0, 0.9, 0.1, 0.2);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0.0, 0.2);
  opacity->AddPoint(0.35, 1.8);
  opacity->AddPoint(0.45, 0.1);
  opacity->AddPoint(1.0, 0.9);
  scene.Property->SetColor(color);
  scene.Property->SetScalarOpacity(opacity);
  scene.Property->SetScalarOpacityUnitDistance(0.6);
  const hvtest::DirectTransferFunction direct{ color, opacity, 0.6 };

  // 1. Linear field in a jittered box, split six ways: the analytic answer per pixel.
  const double bounds[6] = { -0.5, 0.7, -0.4, 0.6, -0.3, 0.5 };
  const double linear[8] = { 0.5, 0.45, -0.3, 0.35, 0, 0, 0, 0 };
  vtkSmartPointer<vtkUnstructuredGrid> boxHexes = hvtest::BoxMesh(5, 0.35, linear, bounds);
  vtkSmartPointer<vtkUnstructuredGrid> box = Split(boxHexes, vtkHexahedraToTetrahedra::SIX);
  scene.Mapper->SetInputData(box);
  struct View
  {
    const char* Name;
    hvtest::V3 Position, Focal;
  };
  const View views[] = { { "outside", { 2.2, -1.6, 1.4 }, { 0.1, 0.1, 0.1 } },
    { "outside, below", { -1.5, 2.0, -1.2 }, { 0.1, 0.1, 0.1 } },
    { "camera inside", { 0.05, -0.1, 0.02 }, { 0.6, 0.5, 0.4 } } };
  for (const View& view : views)
  {
    vtkCamera* camera = scene.Renderer->GetActiveCamera();
    hvtest::SetCamera(camera, view.Position, view.Focal, { 0, 0, 1 }, 40.0, 0.01, 10.0);
    vtkSmartPointer<vtkImageData> image = scene.Render();
    unsigned char* px = static_cast<unsigned char*>(image->GetScalarPointer());
    double worst = 0.0, sum = 0.0;
    for (int j = 0; j < size; ++j)
    {
      for (int i = 0; i < size; ++i)
      {
        const hvtest::Ray ray = hvtest::PixelRay(camera, size, size, i, j);
        double t0, t1;
        std::array<double, 4> truth = { 0, 0, 0, 0 };
        if (hvtest::BoxInterval(bounds, ray, t0, t1))
        {
          const double rayLength = hvtest::Norm(ray.Direction);
          const hvtest::V3 start = hvtest::Add(ray.Origin, hvtest::Scale(ray.Direction, t0));
          const hvtest::V3 unit = hvtest::Scale(ray.Direction, 1.0 / rayLength);
          const double length = (t1 - t0) * rayLength;
          auto s = [&](double x) { return Evaluate(linear, hvtest::Add(start, hvtest::Scale(unit, x))); };
          std::vector<double> splits;
          for (double node : { 0.0, 0.35, 0.45, 0.5, 1.0 })
          {
            hvtest::AppendCrossings(s, length, node, splits);
          }
          truth = hvtest::BruteForceIntegral(s, length, splits, direct, 16);
        }
        for (int c = 0; c < 3; ++c)
        {
          const double e = std::abs(px[3 * (j * size + i) + c] - 255.0 * truth[c]);
          worst = std::max(worst, e);
          sum += e * e;
        }
      }
    }
    const double rmse = std::sqrt(sum / (3.0 * size * size));
    std::cout << "linear field in a split box, " << view.Name << ": RMSE " << rmse << "/255, max " << worst
              << "/255, lost rays " << scene.Mapper->GetLastNumberOfLostRays() << "\n";
    HV_CHECK(rmse <= 1.0 && worst <= 4.0, view.Name << ": RMSE " << rmse << " max " << worst);
    HV_CHECK(scene.Mapper->GetLastNumberOfLostRays() == 0, "lost rays");
  }
  const double perTet = scene.Mapper->GetUploadedBytesPerCell();
  const double perHex = scene.Mapper->GetUploadedBytesPerOriginalCell();
  std::cout << scene.Mapper->GetNumberOfTetrahedra() << " tetrahedra from " << boxHexes->GetNumberOfCells()
            << " hexahedra: " << perTet << " bytes per tetrahedron, " << perHex << " per hexahedron\n";
  // 32 bytes of ids and neighbours per tetrahedron, plus 16 per point and per boundary
  // triangle (docs/tetrahedral-path.md, section 1): 43.6 here, 249 per hexahedron.
  HV_CHECK(perTet >= 32.0 && perTet <= 48.0, "bytes per tetrahedron " << perTet);
  HV_CHECK(perHex >= 5 * 32.0 && perHex <= 6 * 48.0, "bytes per hexahedron " << perHex);

  // 2. Non-convex (re-entry): the built-in sector with planar boundary faces and a
  // linear field, against the hexahedral reference, both splits.
  vtkNew<vtkHexahedralTestMeshSource> sector;
  sector->SetTwist(0.0);
  sector->SetFieldToPolynomial();
  const double ramp[8] = { 0.5, 0.3, 0.3, 0.4, 0, 0, 0, 0 };
  sector->SetFieldCoefficients(const_cast<double*>(ramp));
  sector->Update();
  vtkUnstructuredGrid* sectorHexes = sector->GetOutput();
  double sectorBounds[6];
  sectorHexes->GetBounds(sectorBounds);
  vtkCamera* camera = scene.Renderer->GetActiveCamera();
  hvtest::AimCamera(camera, sectorBounds, 135.0, 5.0);
  camera->SetParallelProjection(false);
  vtkSmartPointer<vtkImageData> reference = hvtest::ReferenceImage(sectorHexes, scene.Property, camera, size, size);
  {
    double range[2];
    reference->GetPointData()->GetScalars()->GetRange(range, 0);
    HV_CHECK(range[1] > 50, "the sector view is empty (red up to " << range[1] << ")");
  }
  for (int mode : { 5, 6 })
  {
    scene.Mapper->SetInputData(Split(sectorHexes, mode));
    const hvtest::ImageErrors e = hvtest::Compare8Bit(scene.Render(), reference);
    std::cout << "non-convex sector, linear field, split " << mode << ": RMSE " << e.RMSE << "/255, max "
              << e.Maximum << "/255\n";
    HV_CHECK(e.RMSE <= 1.0 && e.Maximum <= 4.0, "split " << mode << ": RMSE " << e.RMSE << " max " << e.Maximum);
    HV_CHECK(scene.Mapper->GetLastNumberOfLostRays() == 0, "lost rays");
  }

  // 3. Opaque geometry inside the box.
  scene.Mapper->SetInputData(box);
  hvtest::AimCamera(camera, bounds, 30.0, 25.0);
  vtkNew<vtkSphereSource> sphere;
  sphere->SetCenter(0.1, 0.1, 0.1);
  sphere->SetRadius(0.25);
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
  vtkNew<vtkWindowToImageFilter> zbuffer;
  zbuffer->SetInput(scene.Window);
  zbuffer->SetInputBufferTypeToZBuffer();
  zbuffer->ReadFrontBufferOff();
  zbuffer->ShouldRerenderOff();
  zbuffer->Update();
  vtkNew<vtkImageData> depth;
  depth->DeepCopy(zbuffer->GetOutput());
  scene.Volume->VisibilityOn();
  {
    const hvtest::ImageErrors e = hvtest::Compare8Bit(scene.Render(),
      hvtest::ReferenceImage(boxHexes, scene.Property, camera, size, size, nullptr, 0, depth, background));
    std::cout << "opaque geometry inside: RMSE " << e.RMSE << "/255, max " << e.Maximum << "/255\n";
    HV_CHECK(e.RMSE <= 1.0 && e.Maximum <= 4.0, "opaque geometry: RMSE " << e.RMSE << " max " << e.Maximum);
  }
  scene.Renderer->RemoveActor(sphereActor);

  // 4. Only what changed is uploaded.
  const int geometry = scene.Mapper->GetGeometryUploadCount();
  const int scalars = scene.Mapper->GetScalarUploadCount();
  const int tf = scene.Mapper->GetTransferFunctionUploadCount();
  for (int i = 0; i < 3; ++i)
  {
    camera->Azimuth(25.0);
    scene.Render();
  }
  HV_CHECK(scene.Mapper->GetGeometryUploadCount() == geometry && scene.Mapper->GetScalarUploadCount() == scalars &&
      scene.Mapper->GetTransferFunctionUploadCount() == tf,
    "a camera move uploaded something");
  opacity->AddPoint(0.8, 0.5);
  scene.Render();
  HV_CHECK(scene.Mapper->GetTransferFunctionUploadCount() == tf + 1 && scene.Mapper->GetGeometryUploadCount() == geometry,
    "a transfer-function edit");
  opacity->RemovePoint(0.8);

  // 5. The accuracy argument (README, Methods): on the built-in mesh's saddle field,
  // trilinear in each hexahedron, the hexahedral mapper (quadrature of the default
  // order 4, and adaptive linear) stays close to the reference; split into 5 or 6
  // tetrahedra the field becomes piecewise linear and the picture changes: with a smooth
  // map by a few 1/255 RMSE, with narrow opacity peaks by more than ten.
  vtkNew<vtkHexahedralTestMeshSource> builtIn;
  builtIn->Update();
  vtkUnstructuredGrid* saddle = builtIn->GetOutput();
  vtkSmartPointer<vtkUnstructuredGrid> tetrahedra[2] = { Split(saddle, 5), Split(saddle, 6) };
  vtkNew<vtkHexahedralRayCastMapper> hexahedral;
  hexahedral->SetInputData(saddle);
  hvtest::AimCamera(camera, sectorBounds, 30.0, 25.0);
  struct Map
  {
    const char* Name;
    bool Peaks;
    double HexRMSE, HexMaximum; // the hexahedral mapper's bounds (1/255; 255: max not bounded)
    double TetRMSE;             // the least RMSE of a split (1/255)
    double Ratio;               // the least ratio of a split's RMSE to the hexahedral one
  };
  // Measured (64x64): smooth map, hexahedra 0.20 (quadrature) and 0.22 (adaptive), max
  // 3; tetrahedra 2.90 (5) and 4.77 (6), 13 and 21 times the hexahedral RMSE. Peaks:
  // hexahedra 1.21 and 1.87 (single rays grazing the thin shells are off by up to 79,
  // so the maximum is printed, not bounded); tetrahedra 19.1 and 21.8, 10 and 12 times.
  const Map maps[] = { { "smooth map", false, 0.5, 4.0, 1.0, 5.0 },
    { "narrow opacity peaks", true, 2.5, 255.0, 10.0, 5.0 } };
  for (const Map& map : maps)
  {
    if (map.Peaks)
    {
      hvtest::OpacityPeaks(scene.Property, 0.0, 1.0, 0.12);
    }
    else
    {
      hvtest::CoolToWarm(scene.Property, 0.0, 1.0, 0.12);
    }
    reference = hvtest::ReferenceImage(saddle, scene.Property, camera, size, size);
    scene.Volume->SetMapper(hexahedral);
    double hexWorst = 0.0;
    for (int method : { vtkHexahedralRayCastMapper::QUADRATURE, vtkHexahedralRayCastMapper::ADAPTIVE_LINEAR })
    {
      hexahedral->SetIntegrationMethod(method);
      const std::string name = std::string(map.Name) + ", hexahedra, " +
        (method == vtkHexahedralRayCastMapper::QUADRATURE ? "quadrature order 4" : "adaptive linear");
      const hvtest::ImageErrors e = hvtest::Compare8Bit(scene.Render(), reference);
      HV_RUN(hvtest::CheckErrors(name, e, map.HexRMSE, map.HexMaximum));
      HV_CHECK(hexahedral->GetLastNumberOfLostRays() == 0, name << ": lost rays");
      hexWorst = std::max(hexWorst, e.RMSE);
    }
    scene.Volume->SetMapper(scene.Mapper);
    for (int split = 0; split < 2; ++split)
    {
      scene.Mapper->SetInputData(tetrahedra[split]);
      const hvtest::ImageErrors e = hvtest::Compare8Bit(scene.Render(), reference);
      const double ratio = e.RMSE / std::max(hexWorst, 1e-3);
      std::cout << map.Name << ", " << 5 + split << " tetrahedra per hexahedron: RMSE " << e.RMSE << "/255, max "
                << e.Maximum << "/255, " << ratio << " times the hexahedral mapper's worst RMSE " << hexWorst << "\n";
      HV_CHECK(e.NonFinite == 0 && scene.Mapper->GetLastNumberOfLostRays() == 0,
        5 + split << " tetrahedra: non-finite pixels or lost rays");
      HV_CHECK(e.RMSE >= map.TetRMSE && ratio >= map.Ratio,
        map.Name << ", " << 5 + split << " tetrahedra: RMSE " << e.RMSE << " (at least " << map.TetRMSE
                 << " expected), " << ratio << " times the hexahedral error (at least " << map.Ratio << ")");
    }
  }
  return EXIT_SUCCESS;
}
