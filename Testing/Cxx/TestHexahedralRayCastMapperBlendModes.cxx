// Blend modes of vtkHexahedralRayCastMapper (docs/blend-modes.md):
// - on a regular grid written as hexahedra, maximum, minimum, average and additive
//   intensity and isosurfaces match vtkGPUVolumeRayCastMapper on the same image data
//   (fine sample distance, the same property) within 2/255 RMSE;
// - a thin isosurface (the field reaches the value only within a twentieth of a node
//   spacing of a layer of nodes) is drawn on every ray that crosses the layer, with the
//   colour of two surfaces in closed form, where VTK's sampling at half the spacing
//   shows most of it missing (the images are written for the README with -T);
// - a blend mode outside 0..5 is an error, an isosurface without values a warning:
//   nothing drawn, no crash.
#include "HexVolumeMapperTestUtilities.h"

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkContourValues.h"
#include "vtkDoubleArray.h"
#include "vtkGPUVolumeRayCastMapper.h"
#include "vtkHexahedralTestMeshSource.h"
#include "vtkImageData.h"
#include "vtkLight.h"
#include "vtkLinearizedTransferFunction.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkVolumeMapper.h"
#include "vtkVolumeProperty.h"

#include <cmath>
#include <functional>

namespace
{
const char* const kModeNames[] = { "composite", "maximum", "minimum", "average", "additive", "isosurface" };

/// n^3 nodes on [-0.5, 0.5]^3 with scalars f(x, y, z).
vtkSmartPointer<vtkImageData> NodeGrid(int n, const std::function<double(double, double, double)>& f)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(n, n, n);
  image->SetOrigin(-0.5, -0.5, -0.5);
  const double h = 1.0 / (n - 1);
  image->SetSpacing(h, h, h);
  vtkNew<vtkDoubleArray> scalars;
  scalars->SetName("f");
  scalars->SetNumberOfTuples(image->GetNumberOfPoints());
  for (vtkIdType i = 0; i < image->GetNumberOfPoints(); ++i)
  {
    double x[3];
    image->GetPoint(i, x);
    scalars->SetValue(i, f(x[0], x[1], x[2]));
  }
  image->GetPointData()->SetScalars(scalars);
  return image;
}

/// The same nodes and values as hexahedra (one per voxel, VTK's corner order).
vtkSmartPointer<vtkUnstructuredGrid> Hexahedra(vtkImageData* image)
{
  int dims[3];
  image->GetDimensions(dims);
  vtkNew<vtkPoints> points;
  points->SetNumberOfPoints(image->GetNumberOfPoints());
  for (vtkIdType i = 0; i < image->GetNumberOfPoints(); ++i)
  {
    points->SetPoint(i, image->GetPoint(i));
  }
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->SetPoints(points);
  auto id = [&](int i, int j, int k) { return static_cast<vtkIdType>(i + dims[0] * (j + dims[1] * k)); };
  for (int k = 0; k + 1 < dims[2]; ++k)
  {
    for (int j = 0; j + 1 < dims[1]; ++j)
    {
      for (int i = 0; i + 1 < dims[0]; ++i)
      {
        const vtkIdType hex[8] = { id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k),
          id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1) };
        grid->InsertNextCell(VTK_HEXAHEDRON, 8, hex);
      }
    }
  }
  grid->GetPointData()->SetScalars(image->GetPointData()->GetScalars());
  return grid;
}

void RampProperty(vtkVolumeProperty* property, double opacity)
{
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(0.0, 0.1, 0.3, 1.0);
  color->AddRGBPoint(0.5, 0.9, 0.9, 0.3);
  color->AddRGBPoint(1.0, 1.0, 0.2, 0.1);
  vtkNew<vtkPiecewiseFunction> alpha;
  alpha->AddPoint(0.0, 0.05);
  alpha->AddPoint(1.0, opacity);
  property->SetColor(color);
  property->SetScalarOpacity(alpha);
  property->SetScalarOpacityUnitDistance(0.25);
  property->SetInterpolationTypeToLinear();
}

/// VTK's image ray caster on `image`, same property, camera and blend mode.
vtkSmartPointer<vtkImageData> RenderVTK(vtkImageData* image, vtkVolumeProperty* property, vtkCamera* camera,
  int size, int mode, double sampleDistance)
{
  hvtest::MapperScene scene(size, size);
  scene.Window->SetMultiSamples(0);
  vtkNew<vtkGPUVolumeRayCastMapper> mapper;
  mapper->SetInputData(image);
  mapper->AutoAdjustSampleDistancesOff();
  mapper->SetSampleDistance(sampleDistance);
  mapper->SetUseJittering(0);
  mapper->SetBlendMode(mode);
  scene.Volume->SetMapper(mapper);
  scene.Volume->SetProperty(property);
  scene.Renderer->GetActiveCamera()->DeepCopy(camera);
  return scene.Render();
}

int CompareWithVTK(int size)
{
  // Two blobs: extrema inside cells, and iso-surfaces that close inside the grid.
  auto blobs = [](double x, double y, double z) {
    return 0.15 + 0.8 * std::exp(-12.0 * ((x - 0.15) * (x - 0.15) + y * y + (z - 0.1) * (z - 0.1))) +
      0.5 * std::exp(-20.0 * ((x + 0.25) * (x + 0.25) + (y - 0.2) * (y - 0.2) + (z + 0.2) * (z + 0.2)));
  };
  vtkSmartPointer<vtkImageData> image = NodeGrid(9, blobs);
  vtkSmartPointer<vtkUnstructuredGrid> hexes = Hexahedra(image);
  hvtest::MapperScene scene(size, size);
  scene.Window->SetMultiSamples(0);
  scene.Mapper->SetInputData(hexes);
  RampProperty(scene.Property, 0.8);
  scene.Property->GetIsoSurfaceValues()->SetValue(0, 0.35);
  scene.Property->GetIsoSurfaceValues()->SetValue(1, 0.7);
  const double bounds[6] = { -0.5, 0.5, -0.5, 0.5, -0.5, 0.5 };
  hvtest::AimCamera(scene.Camera(), bounds, 30.0, 25.0);
  const double spacing = 1.0 / 8.0;
  for (int mode : { vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND, vtkVolumeMapper::MINIMUM_INTENSITY_BLEND,
         vtkVolumeMapper::AVERAGE_INTENSITY_BLEND, vtkVolumeMapper::ADDITIVE_BLEND,
         vtkVolumeMapper::ISOSURFACE_BLEND })
  {
    for (int method : { vtkHexahedralRayCastMapper::QUADRATURE, vtkHexahedralRayCastMapper::ADAPTIVE_LINEAR })
    {
      scene.Mapper->SetIntegrationMethod(method);
      scene.Mapper->SetBlendMode(mode);
      vtkSmartPointer<vtkImageData> ours = scene.Render();
      vtkSmartPointer<vtkImageData> theirs =
        RenderVTK(image, scene.Property, scene.Camera(), size, mode, spacing / 16.0);
      const std::string name = std::string(kModeNames[mode]) +
        (method == vtkHexahedralRayCastMapper::QUADRATURE ? ", quadrature" : ", adaptive") +
        ", against vtkGPUVolumeRayCastMapper";
      const hvtest::ImageErrors e = hvtest::Compare8Bit(ours, theirs);
      std::cout << name << ": RMSE " << e.RMSE << "/255, max " << e.Maximum << "/255, lit " << hvtest::LitPixels(ours)
                << " and " << hvtest::LitPixels(theirs) << " pixels\n";
      HV_CHECK(hvtest::LitPixels(ours) > size * size / 8, name << ": hardly anything drawn");
      HV_RUN(hvtest::CheckErrors(name, e, 2.0, 255.0));
    }
  }
  scene.Mapper->SetBlendMode(vtkVolumeMapper::COMPOSITE_BLEND);
  return EXIT_SUCCESS;
}

int ThinIsosurface(int size, const std::string& outputDirectory)
{
  // A layer of nodes at x = 0 with value 1, every other node 0: along x the field is a
  // tent, and it exceeds 0.95 only within a twentieth of a spacing of the layer.
  const int n = 9;
  const double h = 1.0 / (n - 1);
  auto tent = [h](double x, double, double) { return std::abs(x) < 0.25 * h ? 1.0 : 0.0; };
  vtkSmartPointer<vtkImageData> image = NodeGrid(n, tent);
  vtkSmartPointer<vtkUnstructuredGrid> hexes = Hexahedra(image);
  hvtest::MapperScene scene(size, size);
  scene.Window->SetMultiSamples(0);
  scene.Mapper->SetInputData(hexes);
  RampProperty(scene.Property, 0.8);
  const double iso = 0.95;
  scene.Property->GetIsoSurfaceValues()->SetValue(0, iso);
  scene.Mapper->SetBlendMode(vtkVolumeMapper::ISOSURFACE_BLEND);
  // Looking at the layer obliquely: every ray that crosses the layer's square passes the value
  // twice (up and down the tent).
  vtkCamera* camera = scene.Camera();
  camera->SetParallelProjection(1);
  camera->SetFocalPoint(0, 0, 0);
  camera->SetPosition(3.0, -1.2, 0.6);
  camera->SetViewUp(0, 0, 1);
  camera->SetParallelScale(0.75);
  camera->SetClippingRange(0.5, 8.0);
  vtkSmartPointer<vtkImageData> ours = scene.Render();

  // Two surfaces of the colour and opacity at the value, over black.
  double rgb[3];
  scene.Property->GetRGBTransferFunction()->GetColor(iso, rgb);
  const double alpha = scene.Property->GetScalarOpacity()->GetValue(iso);
  // The pixels whose ray crosses the layer's square {x = 0, |y|, |z| < 0.5} away from
  // its edges: how many there are, how many each image draws, and our worst channel.
  int inside = 0, drawn = 0, drawnByVTK = 0;
  double worst = 0.0;
  vtkSmartPointer<vtkImageData> theirs = RenderVTK(image, scene.Property, camera, size,
    vtkVolumeMapper::ISOSURFACE_BLEND, 0.5 * h);
  const unsigned char* p = static_cast<unsigned char*>(ours->GetScalarPointer());
  const unsigned char* q = static_cast<unsigned char*>(theirs->GetScalarPointer());
  for (int j = 0; j < size; ++j)
  {
    for (int i = 0; i < size; ++i)
    {
      const hvtest::Ray ray = hvtest::PixelRay(camera, size, size, i, j);
      const double t = -ray.Origin[0] / ray.Direction[0];
      const double y = ray.Origin[1] + t * ray.Direction[1];
      const double z = ray.Origin[2] + t * ray.Direction[2];
      if (!(std::abs(y) < 0.45 && std::abs(z) < 0.45))
      {
        continue;
      }
      ++inside;
      const unsigned char* pixel = p + 3 * (i + size * j);
      const unsigned char* pixelVTK = q + 3 * (i + size * j);
      drawn += (pixel[0] | pixel[1] | pixel[2]) ? 1 : 0;
      drawnByVTK += (pixelVTK[0] | pixelVTK[1] | pixelVTK[2]) ? 1 : 0;
      for (int k = 0; k < 3; ++k)
      {
        const double expected = 255.0 * (alpha * rgb[k] + (1.0 - alpha) * alpha * rgb[k]);
        worst = std::max(worst, std::abs(pixel[k] - expected));
      }
    }
  }
  std::cout << "thin isosurface (value " << iso << ", within h/20 of a node layer): " << drawn << " of " << inside
            << " rays across the layer drawn, worst channel " << worst
            << "/255 from two surfaces in closed form; vtkGPUVolumeRayCastMapper at step h/2 draws " << drawnByVTK
            << "\n";
  if (!outputDirectory.empty())
  {
    hvtest::WritePNG(ours, outputDirectory + "/thin-isosurface-hexvolume.png");
    hvtest::WritePNG(theirs, outputDirectory + "/thin-isosurface-vtk.png");
  }
  HV_CHECK(inside > size * size / 8, "the layer covers too few pixels: " << inside);
  HV_CHECK(drawn == inside, (inside - drawn) << " rays across the layer missed the thin isosurface");
  HV_CHECK(worst <= 1.0, "the thin isosurface's colour is " << worst << "/255 from two surfaces' closed form");
  HV_CHECK(drawnByVTK < inside / 2, "the sampled ray caster found the thin isosurface on " << drawnByVTK << " of "
                                                                                           << inside << " rays");
  return EXIT_SUCCESS;
}

/// Mean of the red channel over the pixels of one half of the image (right or left)
/// that are lit at all.
double MeanRed(vtkImageData* image, int size, bool right)
{
  const unsigned char* p = static_cast<unsigned char*>(image->GetScalarPointer());
  double sum = 0.0;
  int count = 0;
  for (int j = 0; j < size; ++j)
  {
    for (int i = right ? size / 2 : 0; i < (right ? size : size / 2); ++i)
    {
      const unsigned char* pixel = p + 3 * (i + size * j);
      if (pixel[0] | pixel[1] | pixel[2])
      {
        sum += pixel[0];
        ++count;
      }
    }
  }
  return count > 0 ? sum / count : 0.0;
}

int Shading(int size)
{
  // One blob in the middle: its gradient points to its centre.
  auto blob = [](double x, double y, double z) { return std::exp(-6.0 * (x * x + y * y + z * z)); };
  vtkSmartPointer<vtkImageData> image = NodeGrid(17, blob);
  vtkSmartPointer<vtkUnstructuredGrid> hexes = Hexahedra(image);
  hvtest::MapperScene scene(size, size);
  scene.Window->SetMultiSamples(0);
  scene.Mapper->SetInputData(hexes);
  RampProperty(scene.Property, 0.8);
  scene.Property->ShadeOn();
  scene.Property->SetAmbient(0.2);
  scene.Property->SetDiffuse(0.8);
  scene.Property->SetSpecular(0.3);
  scene.Property->SetSpecularPower(20.0);
  const double bounds[6] = { -0.5, 0.5, -0.5, 0.5, -0.5, 0.5 };
  hvtest::AimCamera(scene.Camera(), bounds, 0.0, 0.0); // looking along +y, x to the right
  // The default headlight, shaded against unshaded, and against VTK's image ray caster.
  vtkSmartPointer<vtkImageData> headlit = scene.Render();
  scene.Property->ShadeOff();
  vtkSmartPointer<vtkImageData> flat = scene.Render();
  scene.Property->ShadeOn();
  vtkNew<vtkVolumeProperty> imageProperty;
  vtkLinearizedTransferFunction::ToImageMapperConvention(scene.Property, 0.0, 1.0, imageProperty);
  imageProperty->ShadeOn();
  imageProperty->SetAmbient(0.2);
  imageProperty->SetDiffuse(0.8);
  imageProperty->SetSpecular(0.3);
  imageProperty->SetSpecularPower(20.0);
  imageProperty->SetInterpolationTypeToLinear();
  vtkSmartPointer<vtkImageData> theirs = RenderVTK(
    image, imageProperty, scene.Camera(), size, vtkVolumeMapper::COMPOSITE_BLEND, 1.0 / 256.0);
  const hvtest::ImageErrors e = hvtest::Compare8Bit(headlit, theirs);
  const hvtest::ImageErrors change = hvtest::Compare8Bit(headlit, flat);
  std::cout << "shaded (headlight): against unshaded RMSE " << change.RMSE << "/255; against vtkGPUVolumeRayCastMapper "
            << "(central-difference gradients) RMSE " << e.RMSE << "/255, max " << e.Maximum << "/255\n";
  HV_CHECK(change.RMSE > 5.0, "shading changed the image by only " << change.RMSE << "/255 RMSE");
  HV_CHECK(e.RMSE <= 6.0, "shaded, against VTK's image ray caster: RMSE " << e.RMSE);

  // One directional light from +x, one-sided: the blob's +x half (its gradient, pointing
  // to the centre, facing the light's way) lit, the -x half only ambient.
  scene.Renderer->RemoveAllLights();
  vtkNew<vtkLight> light;
  light->SetLightTypeToSceneLight();
  light->SetPosition(5.0, 0.0, 0.0);
  light->SetFocalPoint(0.0, 0.0, 0.0);
  scene.Renderer->AddLight(light);
  scene.Renderer->TwoSidedLightingOff();
  vtkSmartPointer<vtkImageData> side = scene.Render();
  const double right = MeanRed(side, size, true), left = MeanRed(side, size, false);
  std::cout << "shaded (light from +x, one-sided): mean red " << right << " on the +x half, " << left
            << " on the -x half\n";
  HV_CHECK(right > 1.5 * left + 5.0, "the lit half (" << right << ") is not brighter than the unlit (" << left << ")");
  return EXIT_SUCCESS;
}

/// The reference renderer's image of the scene's view with the scene's blend mode,
/// iso-values, shading and lights, over black, 8-bit.
vtkSmartPointer<vtkImageData> Reference(hvtest::MapperScene& scene, vtkUnstructuredGrid* mesh, int size)
{
  vtkNew<vtkHexahedralReferenceRenderer> reference;
  reference->SetInputData(mesh);
  reference->SetVolumeProperty(scene.Property);
  reference->SetCamera(scene.Camera());
  reference->SetImageSize(size, size);
  reference->SetBlendMode(scene.Mapper->GetBlendMode());
  reference->SetTwoSidedLighting(scene.Renderer->GetTwoSidedLighting());
  vtkCollectionSimpleIterator it;
  scene.Renderer->GetLights()->InitTraversal(it);
  while (vtkLight* light = scene.Renderer->GetLights()->GetNextLight(it))
  {
    reference->AddLight(light);
  }
  vtkNew<vtkPremultipliedOverBackground> over;
  over->SetInputConnection(reference->GetOutputPort());
  over->Update();
  auto out = vtkSmartPointer<vtkImageData>::New();
  out->DeepCopy(over->GetOutput());
  return out;
}

/// Curved meshes (an annular sector; a jittered, twisted box), every blend mode and
/// shading, both methods at the tolerance 1/512 (curved cells followed), against the
/// reference renderer: blend modes within 1/255 at the worst pixel, shading within
/// 1/255 RMSE.
int CurvedAgainstReference(int size)
{
  vtkNew<vtkHexahedralTestMeshSource> sector;
  sector->SetShapeToAnnularSector();
  sector->SetResolution(3, 6, 2);
  sector->SetSectorAngle(150.0);
  sector->SetJitter(0.2);
  vtkNew<vtkHexahedralTestMeshSource> box;
  box->SetShapeToBox();
  box->SetResolution(4, 4, 4);
  box->SetJitter(0.3);
  box->SetTwist(40.0);
  int failures = 0;
  for (vtkHexahedralTestMeshSource* source : { sector.Get(), box.Get() })
  {
    source->Update();
    vtkUnstructuredGrid* mesh = source->GetOutput();
    const char* meshName = source == sector.Get() ? "annular sector" : "jittered twisted box";
    double range[2];
    mesh->GetPointData()->GetScalars()->GetRange(range);
    hvtest::MapperScene scene(size, size);
    scene.Window->SetMultiSamples(0);
    scene.Mapper->SetInputData(mesh);
    scene.Mapper->SetErrorTolerance(1.0 / 512.0);
    hvtest::CoolToWarm(scene.Property, range[0], range[1], 0.5 * (mesh->GetLength() / 4.0));
    scene.Property->SetInterpolationTypeToLinear();
    scene.Property->GetIsoSurfaceValues()->SetValue(0, range[0] + 0.4 * (range[1] - range[0]));
    scene.Property->GetIsoSurfaceValues()->SetValue(1, range[0] + 0.7 * (range[1] - range[0]));
    hvtest::AimCamera(scene.Camera(), mesh->GetBounds(), 35.0, 30.0);
    struct Case
    {
      int Mode;
      bool Shade;
    };
    for (const Case& c : { Case{ vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND, false },
           Case{ vtkVolumeMapper::MINIMUM_INTENSITY_BLEND, false }, Case{ vtkVolumeMapper::AVERAGE_INTENSITY_BLEND, false },
           Case{ vtkVolumeMapper::ADDITIVE_BLEND, false }, Case{ vtkVolumeMapper::ISOSURFACE_BLEND, false },
           Case{ vtkVolumeMapper::COMPOSITE_BLEND, true }, Case{ vtkVolumeMapper::ISOSURFACE_BLEND, true } })
    {
      scene.Mapper->SetBlendMode(c.Mode);
      scene.Property->SetShade(c.Shade ? 1 : 0);
      vtkSmartPointer<vtkImageData> truth = Reference(scene, mesh, size);
      for (int method : { vtkHexahedralRayCastMapper::QUADRATURE, vtkHexahedralRayCastMapper::ADAPTIVE_LINEAR })
      {
        scene.Mapper->SetIntegrationMethod(method);
        vtkSmartPointer<vtkImageData> ours = scene.Render();
        const hvtest::ImageErrors e = hvtest::Compare8Bit(ours, truth);
        const std::string name = std::string(meshName) + ", " + kModeNames[c.Mode] + (c.Shade ? " shaded" : "") +
          (method == vtkHexahedralRayCastMapper::QUADRATURE ? ", quadrature" : ", adaptive") + ", against the reference";
        const vtkIdType lit = hvtest::LitPixels(truth);
        std::cout << name << ": RMSE " << e.RMSE << "/255, max " << e.Maximum << "/255 (" << lit << " pixels lit)\n";
        const bool ok = e.NonFinite == 0 && (c.Shade ? e.RMSE <= 1.0 : e.Maximum <= 1.0) && lit > size * size / 10;
        if (!ok)
        {
          std::cerr << "FAILED: " << name << "\n";
          ++failures;
        }
      }
    }
  }
  HV_CHECK(failures == 0, failures << " comparisons with the reference out of bounds");
  return EXIT_SUCCESS;
}

int BadSettings()
{
  hvtest::MapperScene scene(64, 64);
  const double field[8] = { 0.0, 1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 1.0 };
  scene.Mapper->SetInputData(hvtest::BoxMesh(2, 0.0, field));
  RampProperty(scene.Property, 0.8);
  vtkNew<hvtest::WarningCounter> errors, warnings;
  scene.Mapper->AddObserver(vtkCommand::ErrorEvent, errors);
  scene.Mapper->AddObserver(vtkCommand::WarningEvent, warnings);
  scene.Mapper->SetBlendMode(vtkVolumeMapper::SLICE_BLEND);
  vtkSmartPointer<vtkImageData> image = scene.Render();
  HV_CHECK(errors->Has("Blend mode 6 is not supported"), "no error for the slice blend mode: " << errors->Last());
  HV_CHECK(hvtest::LitPixels(image) == 0, "the unsupported blend mode drew something");
  scene.Mapper->SetBlendMode(vtkVolumeMapper::ISOSURFACE_BLEND);
  scene.Property->GetIsoSurfaceValues()->SetNumberOfContours(0); // a new property has one, at 0
  image = scene.Render();
  HV_CHECK(warnings->Has("no (finite) iso-values"), "no warning for isosurfaces without values: " << warnings->Last());
  HV_CHECK(hvtest::LitPixels(image) == 0, "isosurfaces without values drew something");
  scene.Property->GetIsoSurfaceValues()->SetValue(0, 0.5);
  image = scene.Render();
  HV_CHECK(hvtest::LitPixels(image) > 0, "an iso-value given, nothing drawn");
  std::cout << "slice blend mode: error; isosurface without values: warning; then one value: drawn\n";
  return EXIT_SUCCESS;
}
}

int TestHexahedralRayCastMapperBlendModes(int argc, char* argv[])
{
  const std::string output = hvtest::TemporaryPath(argc, argv, "");
  HV_RUN(BadSettings());
  HV_RUN(CompareWithVTK(96));
  HV_RUN(ThinIsosurface(96, output));
  HV_RUN(Shading(96));
  HV_RUN(CurvedAgainstReference(64));
  return EXIT_SUCCESS;
}
