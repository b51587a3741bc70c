#include "Scene.h"

#include "IsolatedRead.h"
#include "Messages.h"
#include "Options.h"

#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkContourValues.h"
#include "vtkDataArray.h"
#include "vtkHexahedralMesh.h"
#include "vtkHexahedralMeshReader.h"
#include "vtkHexahedralTestMeshSource.h"
#include "vtkMath.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace
{
using hexvolume::InputError;

/**
 * Silences file descriptor 2 while alive: third-party readers (the Exodus and
 * NetCDF libraries) print their own diagnostics there, and a failure must come out
 * as one line. VTK's messages still reach the output window.
 */
class QuietStderr
{
public:
  QuietStderr()
  {
    std::fflush(stderr);
    this->Saved = dup(2);
    const int null = open("/dev/null", O_WRONLY);
    if (null >= 0)
    {
      dup2(null, 2);
      close(null);
    }
  }
  ~QuietStderr()
  {
    std::fflush(stderr);
    if (this->Saved >= 0)
    {
      dup2(this->Saved, 2);
      close(this->Saved);
    }
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

private:
  int Saved = -1;
};

/// Throws InputError for a bad file.
vtkSmartPointer<vtkUnstructuredGrid> ReadMeshFile(const std::string& path, vtkHexVolumeRenderOutputWindow* messages)
{
  vtkNew<vtkHexahedralMeshReader> reader;
  reader->SetFileName(path.c_str());
  {
    QuietStderr quiet;
    reader->Update();
  }
  std::string error = messages->TakeError();
  if (error.empty() && reader->GetOutput()->GetNumberOfCells() > 0)
  {
    return reader->GetOutput();
  }
  // Whatever went wrong, the file is bad; what follows only words the line. The
  // reader's own "vtkHexahedralMeshReader: Cannot read 'x': ..." becomes
  // "cannot read 'x': ...".
  const std::string prefix = "vtkHexahedralMeshReader: Cannot read";
  if (error.compare(0, prefix.size(), prefix) == 0)
  {
    error = "cannot read" + error.substr(prefix.size());
    if (!error.empty() && error.back() == '.')
    {
      error.pop_back();
    }
    // A reader that gave up with only a warning: the warning says why.
    if (error.find("no cells in the file") != std::string::npos && !messages->FirstWarning().empty())
    {
      error = "cannot read '" + path + "': " + messages->FirstWarning();
    }
    throw InputError(error);
  }
  throw InputError(
    "cannot read '" + path + "': " + (error.empty() ? std::string("no cells in the file") : error));
}

vtkSmartPointer<vtkUnstructuredGrid> LoadMesh(
  const std::string& path, const int resolution[3], vtkHexVolumeRenderOutputWindow* messages)
{
  const bool refined = resolution[0] > 0;
  if (path.empty())
  {
    vtkNew<vtkHexahedralTestMeshSource> source;
    if (refined)
    {
      source->SetResolution(resolution[0], resolution[1], resolution[2]);
    }
    source->Update();
    return source->GetOutput();
  }
  if (refined)
  {
    throw InputError("--resolution applies to the built-in mesh only, not to '" + path + "'");
  }
  return hexvolume::ReadInChildProcess(path, [&]() { return ReadMeshFile(path, messages); }, messages);
}

/// The scalar array: by name (point data, then cell data) or the active scalars.
void SelectArray(vtkUnstructuredGrid* grid, const std::string& name, vtkDataArray*& array, int& association)
{
  association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  if (name.empty())
  {
    array = grid->GetPointData()->GetScalars();
    if (!array)
    {
      association = vtkDataObject::FIELD_ASSOCIATION_CELLS;
      array = grid->GetCellData()->GetScalars();
    }
    if (!array && grid->GetPointData()->GetNumberOfArrays() > 0)
    {
      association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
      array = grid->GetPointData()->GetArray(0);
    }
    if (!array)
    {
      throw InputError("the mesh has no scalar array to render");
    }
    return;
  }
  array = grid->GetPointData()->GetArray(name.c_str());
  if (!array)
  {
    association = vtkDataObject::FIELD_ASSOCIATION_CELLS;
    array = grid->GetCellData()->GetArray(name.c_str());
  }
  if (!array)
  {
    std::string known;
    for (vtkFieldData* fd : { static_cast<vtkFieldData*>(grid->GetPointData()),
           static_cast<vtkFieldData*>(grid->GetCellData()) })
    {
      for (int i = 0; i < fd->GetNumberOfArrays(); ++i)
      {
        if (fd->GetArrayName(i))
        {
          known += (known.empty() ? "" : ", ") + std::string(fd->GetArrayName(i));
        }
      }
    }
    throw InputError("unknown array '" + name + "' (the mesh has: " + (known.empty() ? "none" : known) + ")");
  }
}

/// Scalar range of the array as it is rendered (magnitude for vectors).
void ArrayRange(vtkDataArray* array, double range[2])
{
  array->GetRange(range, array->GetNumberOfComponents() == 1 ? 0 : -1);
  if (!(range[1] > range[0]))
  {
    range[1] = range[0] + 1.0;
  }
}

/// A file of lines "scalar r g b opacity"; a line "relative" makes the scalars
/// fractions of the data range.
void ReadTransferFunction(const std::string& path, const double range[2],
  vtkColorTransferFunction* color, vtkPiecewiseFunction* opacity)
{
  std::ifstream file(path);
  if (!file)
  {
    throw InputError(
      "--tf '" + path + "' is neither a preset (default, grayscale, rainbow, peaks) nor a readable file");
  }
  struct Node
  {
    double S, R, G, B, A;
  };
  bool relative = false;
  std::vector<Node> nodes;
  std::string line;
  int lineNumber = 0;
  while (std::getline(file, line))
  {
    ++lineNumber;
    line = line.substr(0, line.find('#'));
    std::stringstream ss(line);
    std::string first;
    if (!(ss >> first))
    {
      continue;
    }
    if (first == "relative")
    {
      relative = true;
      continue;
    }
    Node n;
    n.S = hexvolume::ParseNumber("--tf", first);
    if (!(ss >> n.R >> n.G >> n.B >> n.A))
    {
      throw InputError(
        "--tf '" + path + "' line " + std::to_string(lineNumber) + ": expected 'scalar r g b opacity'");
    }
    nodes.push_back(n);
  }
  if (nodes.empty())
  {
    throw InputError("--tf '" + path + "' has no points");
  }
  for (const Node& n : nodes)
  {
    const double s = relative ? range[0] + n.S * (range[1] - range[0]) : n.S;
    color->AddRGBPoint(s, n.R, n.G, n.B);
    opacity->AddPoint(s, n.A);
  }
}

/// A preset (default, grayscale, rainbow, peaks) over the data range, or a file.
void BuildTransferFunction(const std::string& spec, const double range[2], vtkVolumeProperty* property)
{
  vtkNew<vtkColorTransferFunction> color;
  vtkNew<vtkPiecewiseFunction> opacity;
  const double lo = range[0], w = range[1] - range[0];
  auto at = [lo, w](double f) { return lo + f * w; };
  if (spec == "default")
  {
    // ParaView's default map: "Cool to Warm", diverging colour space, opacity ramp.
    color->SetColorSpaceToDiverging();
    color->AddRGBPoint(at(0.0), 0.231, 0.299, 0.754);
    color->AddRGBPoint(at(0.5), 0.865, 0.865, 0.865);
    color->AddRGBPoint(at(1.0), 0.706, 0.016, 0.150);
    opacity->AddPoint(at(0.0), 0.0);
    opacity->AddPoint(at(1.0), 1.0);
  }
  else if (spec == "grayscale")
  {
    color->AddRGBPoint(at(0.0), 0.0, 0.0, 0.0);
    color->AddRGBPoint(at(1.0), 1.0, 1.0, 1.0);
    opacity->AddPoint(at(0.0), 0.0);
    opacity->AddPoint(at(1.0), 1.0);
  }
  else if (spec == "rainbow")
  {
    color->SetColorSpaceToHSV();
    color->HSVWrapOff();
    color->AddHSVPoint(at(0.0), 0.667, 1.0, 1.0);
    color->AddHSVPoint(at(1.0), 0.0, 1.0, 1.0);
    opacity->AddPoint(at(0.0), 0.0);
    opacity->AddPoint(at(1.0), 0.8);
  }
  else if (spec == "peaks")
  {
    // Narrow opacity peaks: where the methods differ most.
    color->AddRGBPoint(at(0.0), 0.2, 0.4, 1.0);
    color->AddRGBPoint(at(0.5), 1.0, 1.0, 0.3);
    color->AddRGBPoint(at(1.0), 1.0, 0.2, 0.1);
    opacity->AddPoint(at(0.0), 0.0);
    for (double c : { 0.25, 0.5, 0.75 })
    {
      opacity->AddPoint(at(c - 0.03), 0.0);
      opacity->AddPoint(at(c), 4.0);
      opacity->AddPoint(at(c + 0.03), 0.0);
    }
    opacity->AddPoint(at(1.0), 0.0);
  }
  else
  {
    ReadTransferFunction(spec, range, color, opacity);
  }
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
}

/// ScalarOpacityUnitDistance from the mesh, as ParaView does: bounds diagonal / cells^(1/3).
double DefaultUnitDistance(vtkUnstructuredGrid* grid, const double bounds[6])
{
  double diagonal = std::sqrt(std::pow(bounds[1] - bounds[0], 2) + std::pow(bounds[3] - bounds[2], 2) +
    std::pow(bounds[5] - bounds[4], 2));
  diagonal = diagonal > 0.0 ? diagonal : 1.0;
  return diagonal / std::cbrt(static_cast<double>(std::max<vtkIdType>(grid->GetNumberOfCells(), 1)));
}

/// Camera looking at the mesh's bounding sphere, then turned by azimuth and elevation.
void SetUpCamera(const double bounds[6], const hexvolume::Options& o, vtkCamera* camera)
{
  double center[3], radius = 0.0;
  for (int c = 0; c < 3; ++c)
  {
    center[c] = 0.5 * (bounds[2 * c] + bounds[2 * c + 1]);
    const double half = 0.5 * (bounds[2 * c + 1] - bounds[2 * c]);
    radius += half * half;
  }
  radius = std::max(std::sqrt(radius), 1e-30);
  const double angle = 30.0;
  const double distance = radius / std::sin(vtkMath::RadiansFromDegrees(angle) / 2.0);
  camera->SetViewAngle(angle);
  camera->SetFocalPoint(center);
  camera->SetPosition(center[0], center[1] - distance, center[2]);
  camera->SetViewUp(0.0, 0.0, 1.0);
  camera->Azimuth(o.Azimuth);
  camera->Elevation(o.Elevation);
  camera->OrthogonalizeViewUp();
  camera->Zoom(o.Zoom);
  camera->SetClippingRange(std::max(distance - 1.01 * radius, 1e-3 * distance), distance + 1.01 * radius);
}
}

void hexvolume::BuildScene(const Options& o, vtkHexVolumeRenderOutputWindow* messages, Scene& scene)
{
  scene.Grid = LoadMesh(o.Input, o.Resolution, messages);
  SelectArray(scene.Grid, o.Array, scene.Array, scene.Association);
  if (!scene.Array->GetName())
  {
    // The mappers select their array by name.
    scene.Array->SetName("Scalars");
  }
  double range[2];
  ArrayRange(scene.Array, range);
  BuildTransferFunction(o.TransferFunction, range, scene.Property);
  double bounds[6];
  scene.Grid->GetBounds(bounds);
  scene.Property->SetScalarOpacityUnitDistance(
    o.UnitDistance > 0 ? o.UnitDistance : DefaultUnitDistance(scene.Grid, bounds));
  scene.Property->SetInterpolationTypeToLinear();
  // --iso-values: the volume property's, where every mapper with ISOSURFACE_BLEND reads them.
  vtkContourValues* iso = scene.Property->GetIsoSurfaceValues();
  iso->SetNumberOfContours(static_cast<int>(o.IsoValues.size()));
  for (size_t i = 0; i < o.IsoValues.size(); ++i)
  {
    iso->SetValue(static_cast<int>(i), o.IsoValues[i]);
  }
  // --shade: component 0, the one rendered; what is not given keeps VTK's default.
  scene.Property->SetShade(o.Shade ? 1 : 0);
  if (o.HasAmbient)
  {
    scene.Property->SetAmbient(o.Ambient);
  }
  if (o.HasDiffuse)
  {
    scene.Property->SetDiffuse(o.Diffuse);
  }
  if (o.HasSpecular)
  {
    scene.Property->SetSpecular(o.Specular);
  }
  if (o.HasSpecularPower)
  {
    scene.Property->SetSpecularPower(o.SpecularPower);
  }
  SetUpCamera(bounds, o, scene.Camera);
}

bool hexvolume::IsRenderable(const Scene& scene)
{
  vtkNew<vtkHexahedralMesh> mesh;
  mesh->SetWarnAboutSkippedCells(false);
  return mesh->Build(scene.Grid) && mesh->SetScalars(scene.Array, scene.Association);
}
