// A mesh written with left-handed ordering renders like its right-handed twin in
// every method of vtkHexVolumeMapper: the built-in mesh and its twin
// (vtkHexahedralTestMeshSource::InvertOrdering), 64x64, regular methods on a 48^3 grid.
// With error tolerance 0 (the fixed rule) the 8-bit images must be identical (max
// difference 0). At the default tolerance (1/512) the hexahedral methods' refinement
// decisions (parts, sub-pieces) compare float numbers that the twins round differently,
// so a decision can fall the other way; each image is then still within the tolerance
// of the exact one, and the twins may differ by 1/255 (measured: 1/255 in quadrature,
// 0 in adaptive).
#include "HexVolumeMapperTestUtilities.h"

#include "vtkHexVolumeMapper.h"

#include <cstdlib>
#include <sstream>
#include <string>

namespace
{
// The twins in one method at one tolerance: identical at 0, within 1/255 otherwise.
int TestTwins(hvtest::MapperScene& scene, vtkHexVolumeMapper* mapper, vtkSmartPointer<vtkUnstructuredGrid> twins[2],
  int method, double tolerance)
{
  mapper->SetMethod(method);
  vtkSmartPointer<vtkImageData> images[2];
  for (int inverted = 0; inverted < 2; ++inverted)
  {
    mapper->SetInputData(twins[inverted]);
    images[inverted] = scene.Render();
  }
  const hvtest::ImageErrors e = hvtest::Compare8Bit(images[0], images[1]);
  std::ostringstream label;
  label << vtkHexVolumeMapper::GetMethodName(method) << " at tolerance " << 255.0 * tolerance << "/255";
  const std::string name = label.str();
  std::cout << "left-handed twin, " << name << ": max " << e.Maximum << "/255, lost rays "
            << mapper->GetLastNumberOfLostRays() << "\n";
  HV_CHECK(hvtest::LitPixels(images[0]) > 64 * 64 / 10,
    name << ": the image shows " << hvtest::LitPixels(images[0]) << " pixels only");
  const double bound = tolerance > 0.0 ? 1.0 : 0.0;
  HV_CHECK(e.NonFinite == 0 && e.Maximum <= bound, name << ": the left-handed twin differs by " << e.Maximum);
  return EXIT_SUCCESS;
}
}

int TestHexVolumeMapperLeftHandedTwins(int, char*[])
{
  hvtest::MapperScene scene(64, 64);
  scene.Window->SetMultiSamples(0);
  vtkNew<vtkHexVolumeMapper> mapper;
  mapper->SetSampleDimensions(48, 48, 48);
  scene.Volume->SetMapper(mapper);
  vtkSmartPointer<vtkUnstructuredGrid> twins[2];
  for (int inverted = 0; inverted < 2; ++inverted)
  {
    vtkNew<vtkHexahedralTestMeshSource> source;
    source->SetInvertOrdering(inverted != 0);
    source->Update();
    twins[inverted] = source->GetOutput();
  }
  double range[2], bounds[6];
  twins[0]->GetPointData()->GetScalars()->GetRange(range);
  twins[0]->GetBounds(bounds);
  hvtest::CoolToWarm(scene.Property, range[0], range[1], 0.2);
  hvtest::AimCamera(scene.Camera(), bounds, 30.0, 25.0);
  const double defaultTolerance = mapper->GetErrorTolerance();
  for (int run = 0; run < 2; ++run)
  {
    const double tolerance = run == 0 ? 0.0 : defaultTolerance;
    mapper->SetErrorTolerance(tolerance);
    for (int method = vtkHexVolumeMapper::QUADRATURE; method <= vtkHexVolumeMapper::REGULAR_PREINTEGRATED; ++method)
    {
      if (run == 1 && method != vtkHexVolumeMapper::QUADRATURE && method != vtkHexVolumeMapper::ADAPTIVE_LINEAR)
      {
        continue; // the tolerance is the hexahedral methods' only
      }
      if (TestTwins(scene, mapper, twins, method, tolerance) != EXIT_SUCCESS)
      {
        return EXIT_FAILURE;
      }
    }
  }
  return EXIT_SUCCESS;
}
