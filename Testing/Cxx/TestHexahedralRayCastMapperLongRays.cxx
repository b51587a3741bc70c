// Long rays: the built-in mesh refined to 63x252x63 or 80x320x80 cells (10^6 and
// 2.05·10^6; argument "63" or "80", default 63), 256x256, seen along its long
// (angular) direction, with both integration methods. The long direction of the
// sector is an arc, so the longest straight rays along it are chords near the inner
// wall: in parallel projection the view shows the band 0.45 <= |x| <= 0.75 from
// beyond the end of the sector's half x < 0 (looking along +y, tilted up by 10
// degrees so that the rays also cross the layers in z), where the rays cross both
// walls' radial layers and 80-120 degrees of the arc, and some graze the inner wall:
// 237 cell segments per pixel on average at 63x252x63, so that most rays take more
// than the steps one invocation of the resumable resolve takes
// (vtkHexVolumeRayCastPasses::kStepsPerDispatch, 64) and are resumed. Before the
// resolve was resumable, llvmpipe's loop limiter (65535 iterations per invocation,
// all loops together) cut such rays off.
// Checked per frame: no lost ray, no ray at the step limit, no truncated pixel; the
// cell segments per pixel at least 0.9 of the radial and angular layers the chords
// cross (so the test fails if the view does not go along the arc: seen from above, a
// ray crosses about 63 cells); every pixel lit (a NaN or a ray cut off at its start
// reads back black); and the two methods' images within 1/255 RMSE of each other.
//
// Measured (llvmpipe): 0 lost at both resolutions with both methods. Before the walk's
// rescue test (NextCrossing, kCrossingRescue: a ray nearly tangent to a curved face),
// 1-3 rays per frame were lost in this view at 80x320x80 and where rays graze the
// inner wall at 63x252x63; the rescue now finds their exit (1 rescued step per frame
// at 63x252x63, printed as "rescued steps").
#include "HexVolumeMapperTestUtilities.h"

#include "vtkTimerLog.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>

namespace
{
constexpr int kSize = 256;
// The band seen, in world units: centre and half width (the parallel scale).
constexpr double kBandCenter = -0.6;
constexpr double kBandHalfWidth = 0.15;

vtkSmartPointer<vtkUnstructuredGrid> RefinedMesh(vtkHexahedralTestMeshSource* source, int n)
{
  source->SetResolution(n, 4 * n, n);
  source->Update();
  auto mesh = vtkSmartPointer<vtkUnstructuredGrid>::New();
  mesh->ShallowCopy(source->GetOutput());
  return mesh;
}

/// Radial and angular cell layers that a straight ray at distance `a` from the sector's
/// axis, in a plane z = const, crosses from the outer wall round to the outer wall:
/// each wall's radial layers between `a` and the outer radius, twice, and the
/// layers of the arc the chord subtends. Every layer crossed starts a new cell segment
/// (the jitter moves the layers by less than a cell), so this is about the fewest
/// segments such a ray can have.
double LayersCrossed(vtkHexahedralTestMeshSource* source, double a)
{
  const double r0 = source->GetInnerRadius(), r1 = source->GetOuterRadius();
  const int* n = source->GetResolution();
  const double radial = 2.0 * (r1 - a) / (r1 - r0) * n[0];
  const double arc = 2.0 * std::acos(a / r1) / vtkMath::RadiansFromDegrees(source->GetSectorAngle());
  return radial + arc * n[1];
}

/// The mean of LayersCrossed over the columns of the image (the band's x values).
double MeanLayersCrossed(vtkHexahedralTestMeshSource* source)
{
  double sum = 0.0;
  for (int i = 0; i < kSize; ++i)
  {
    const double x = kBandCenter + kBandHalfWidth * (2.0 * (i + 0.5) / kSize - 1.0);
    sum += LayersCrossed(source, std::abs(x));
  }
  return sum / kSize;
}

/// Parallel projection along +y, tilted up by `tilt` degrees, centred on the band at
/// half height: the chords through the half x < 0 of the sector (angles 120-240
/// degrees, inside the sector at every height despite the twist), inside the slab
/// 0 <= z <= 0.5 over their whole length for tilts up to 10 degrees.
void LookAlongChords(vtkCamera* camera, double height, double tilt)
{
  const double t = vtkMath::RadiansFromDegrees(tilt);
  const double focal[3] = { kBandCenter, 0.0, 0.5 * height };
  camera->ParallelProjectionOn();
  camera->SetParallelScale(kBandHalfWidth);
  camera->SetFocalPoint(focal);
  camera->SetPosition(focal[0], focal[1] - 3.0 * std::cos(t), focal[2] - 3.0 * std::sin(t));
  camera->SetViewUp(0, 0, 1);
  camera->OrthogonalizeViewUp();
  camera->SetClippingRange(1.0, 5.0);
}

/// Render one frame and check the mapper's counters and the image read back.
int CheckFrame(hvtest::MapperScene& scene, const std::string& name, double minimumSegmentsPerPixel,
  const std::string& failurePath, vtkSmartPointer<vtkImageData>& image)
{
  vtkNew<vtkTimerLog> timer;
  timer->StartTimer();
  image = scene.Render();
  timer->StopTimer();
  vtkHexahedralRayCastMapper* m = scene.Mapper;
  const vtkIdType pixels = vtkIdType(kSize) * kSize;
  const vtkIdType lit = hvtest::LitPixels(image);
  const double perPixel = double(m->GetLastNumberOfCellSegments()) / pixels;
  std::cout << name << ": " << timer->GetElapsedTime() << " s, lost rays " << m->GetLastNumberOfLostRays()
            << ", step-limit hits " << m->GetLastNumberOfStepLimitHits() << ", rescued steps "
            << m->GetLastNumberOfRescuedSteps() << ", truncated pixels "
            << m->GetLastNumberOfTruncatedPixels() << ", cell segments " << m->GetLastNumberOfCellSegments()
            << " (" << perPixel << " per pixel, bound " << minimumSegmentsPerPixel << "), lit pixels " << lit
            << "\n";
  if (lit != pixels || m->GetLastNumberOfLostRays() != 0 || m->GetLastNumberOfStepLimitHits() != 0)
  {
    hvtest::WritePNG(image, failurePath);
  }
  HV_CHECK(m->GetLastNumberOfLostRays() == 0, name << ": " << m->GetLastNumberOfLostRays() << " lost rays");
  HV_CHECK(m->GetLastNumberOfStepLimitHits() == 0,
    name << ": " << m->GetLastNumberOfStepLimitHits() << " rays stopped by the step limit");
  HV_CHECK(m->GetLastNumberOfTruncatedPixels() == 0,
    name << ": " << m->GetLastNumberOfTruncatedPixels() << " truncated pixels");
  HV_CHECK(perPixel >= minimumSegmentsPerPixel,
    name << ": " << perPixel << " cell segments per pixel, fewer than the chords' " << minimumSegmentsPerPixel
         << ": the rays do not run along the arc");
  HV_CHECK(lit == pixels, name << ": " << pixels - lit << " of " << pixels << " pixels black (all inside the mesh)");
  return EXIT_SUCCESS;
}
}

int TestHexahedralRayCastMapperLongRays(int argc, char* argv[])
{
  hvtest::MapperScene scene(kSize, kSize);
  scene.Window->SetMultiSamples(0);
  int n = 63;
  for (int i = 1; i < argc; ++i)
  {
    n = std::strcmp(argv[i], "80") == 0 ? 80 : n;
  }
  vtkNew<vtkHexahedralTestMeshSource> source;
  {
    vtkSmartPointer<vtkUnstructuredGrid> mesh = RefinedMesh(source, n);
    const std::string cells = std::to_string(n) + "x" + std::to_string(4 * n) + "x" + std::to_string(n);
    const double bound = 0.9 * MeanLayersCrossed(source);
    double range[2];
    mesh->GetPointData()->GetScalars()->GetRange(range);
    // Translucent along the whole chord (optical depth about 2), so that no ray ends
    // early by opacity and every cell on the way is integrated.
    hvtest::CoolToWarm(scene.Property, range[0], range[1], 0.5);
    scene.Mapper->SetInputData(mesh);
    for (double tilt : { 10.0 })
    {
      LookAlongChords(scene.Camera(), source->GetHeight(), tilt);
      const std::string view = cells + ", tilt " + std::to_string(int(tilt));
      const std::string failure = hvtest::TemporaryPath(argc, argv, "LongRays-" + cells + "-tilt" +
          std::to_string(int(tilt)));
      vtkSmartPointer<vtkImageData> quadrature, adaptive;
      scene.Mapper->SetIntegrationMethodToQuadrature();
      scene.Mapper->SetQuadratureOrder(4);
      HV_RUN(CheckFrame(scene, view + ", quadrature 4", bound, failure + "-quadrature.png", quadrature));
      scene.Mapper->SetIntegrationMethodToAdaptiveLinear();
      HV_RUN(CheckFrame(scene, view + ", adaptive", bound, failure + "-adaptive.png", adaptive));
      // A ray cut short by one method only would show here.
      HV_RUN(hvtest::CheckErrors(view + ", quadrature 4 against adaptive", hvtest::Compare8Bit(quadrature, adaptive),
        1.0, 8.0));
    }
  }
  return EXIT_SUCCESS;
}
