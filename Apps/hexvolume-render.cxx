// hexvolume-render: render a hexahedral mesh (or the built-in test mesh) to a PNG
// with one of HexVolume's methods, and report how long it took.
//
// Exit status: 0 on success, 2 on bad arguments or input (one line on stderr),
// 1 when rendering itself failed.

#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkHexVolumeMapper.h"
#include "vtkHexahedralMeshReader.h"
#include "vtkHexahedralReferenceRenderer.h"
#include "vtkHexahedralTestMeshSource.h"
#include "vtkImageData.h"
#include "vtkMath.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOutputWindow.h"
#include "vtkPNGWriter.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPremultipliedOverBackground.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkTimerLog.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkWindowToImageFilter.h"
#include "vtksys/SystemTools.hxx"

#include "vtkLogger.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace
{
constexpr int kExitBadInput = 2;
constexpr int kExitRenderFailed = 1;

/// A usage or input error: reported as one line on stderr, exit status 2.
struct InputError : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

//------------------------------------------------------------------------------
// VTK's messages: warnings are passed on as one line each, errors are kept so that
// a failure is reported as one line rather than VTK's multi-line blocks.
class OneLineOutputWindow : public vtkOutputWindow
{
public:
  static OneLineOutputWindow* New();
  vtkTypeMacro(OneLineOutputWindow, vtkOutputWindow);

  void DisplayErrorText(const char* text) override
  {
    if (this->FirstError.empty())
    {
      this->FirstError = LastLine(text);
    }
  }
  void DisplayWarningText(const char* text) override { this->Warnings.push_back(LastLine(text)); }
  void DisplayGenericWarningText(const char* text) override { this->DisplayWarningText(text); }
  void DisplayText(const char* text) override { std::cerr << LastLine(text) << "\n"; }
  void DisplayDebugText(const char*) override {}

  const std::string& PeekError() const { return this->FirstError; }

  std::string TakeError()
  {
    std::string e;
    e.swap(this->FirstError);
    return e;
  }

  /// The first warning held back, if any (the likely cause when a reader fails).
  std::string FirstWarning() const { return this->Warnings.empty() ? std::string() : this->Warnings.front(); }

  /// Print the warnings held back (on success: each is one line).
  void FlushWarnings()
  {
    for (const std::string& w : this->Warnings)
    {
      std::cerr << "hexvolume-render: warning: " << w << "\n";
    }
    this->Warnings.clear();
  }


private:
  static std::string LastLine(const char* text)
  {
    std::string s = text ? text : "";
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r'))
    {
      s.pop_back();
    }
    const size_t nl = s.find_last_of('\n');
    s = nl == std::string::npos ? s : s.substr(nl + 1);
    // "vtkFoo (0x1234): message" -> "vtkFoo: message"
    const size_t paren = s.find(" (0x");
    const size_t close = s.find("): ", paren == std::string::npos ? 0 : paren);
    if (paren != std::string::npos && close != std::string::npos)
    {
      s = s.substr(0, paren) + s.substr(close + 1);
    }
    return s;
  }
  std::string FirstError;
  std::vector<std::string> Warnings;
};
vtkStandardNewMacro(OneLineOutputWindow);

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

//------------------------------------------------------------------------------
struct Options
{
  std::string Input;
  std::string Array;
  std::string Method = "quadrature";
  int Order = 4;
  int Resample[3] = { 128, 128, 128 };
  double Step = 0.0; // 0: the regular methods' default
  int Width = 256;
  int Height = 256;
  double Azimuth = 30.0;
  double Elevation = 25.0;
  double Zoom = 1.0;
  std::string TransferFunction = "default";
  double UnitDistance = 0.0; // 0: from the mesh, as ParaView does
  double Tolerance = 1e-6;
  double Background[3] = { 0.0, 0.0, 0.0 };
  std::string Output = "hexvolume.png";
  int Threads = 0;
  bool Json = false;
};

struct Method
{
  const char* Name;
  const char* Description;
};

// Every method named here exists; the help text is built from this table.
const Method kMethods[] = {
  { "quadrature", "GPU ray casting of the hexahedra, Gauss-Legendre quadrature of order --order (default)" },
  { "adaptive", "GPU ray casting of the hexahedra, adaptive linear pieces with partial pre-integration" },
  { "tet5", "hexahedra split into 5 tetrahedra (vtkHexahedraToTetrahedra), GPU tetrahedral ray casting" },
  { "tet6", "hexahedra split into 6 tetrahedra (vtkHexahedraToTetrahedra), GPU tetrahedral ray casting" },
  { "regular-post", "resampled onto a --resample grid (vtkResampleToImage), GPU ray marching, post-classification" },
  { "regular-preint", "resampled onto a --resample grid, GPU ray marching, 3D pre-integration table" },
  { "reference", "CPU reference renderer: exact traversal and field, error-controlled (ground truth)" },
};

void PrintHelp()
{
  std::cout
    << "Usage: hexvolume-render [options] [FILE]\n"
       "Render an unstructured hexahedral mesh with HexVolume and write a PNG.\n"
       "FILE: .vtu, legacy .vtk, .vts or Exodus .ex2/.exo/.e (structured grids become\n"
       "hexahedra); without FILE, the built-in test mesh (vtkHexahedralTestMeshSource).\n\n"
       "Options:\n"
       "  --array NAME        scalar array (point data, else cell data; default: active scalars)\n"
       "  --method NAME       rendering method (default quadrature):\n";
  for (const Method& m : kMethods)
  {
    std::cout << "                        " << m.Name << ": " << m.Description << "\n";
  }
  std::cout
    << "  --order N           Gauss-Legendre order of the quadrature method, 1..16 (default 4)\n"
       "  --resample NxNxN    grid of the regular methods, in points (default 128x128x128)\n"
       "  --step H            ray step of the regular methods, world units (default: half the\n"
       "                      smallest grid spacing for regular-post, the spacing for regular-preint)\n"
       "  --size WxH          image size in pixels (default 256x256)\n"
       "  --azimuth DEG       camera azimuth about the mesh (default 30)\n"
       "  --elevation DEG     camera elevation (default 25)\n"
       "  --zoom F            camera zoom factor (default 1)\n"
       "  --tf PRESET|FILE    transfer function: default (cool to warm, diverging), grayscale,\n"
       "                      rainbow, peaks (narrow opacity peaks), or a file of lines\n"
       "                      'scalar r g b opacity' ('# ' comments; a line 'relative' makes\n"
       "                      scalars fractions of the data range)\n"
       "  --unit-distance U   ScalarOpacityUnitDistance (default: bounds diagonal / cells^(1/3))\n"
       "  --tolerance E       error tolerance per pixel of the reference method (default 1e-6)\n"
       "  --background R,G,B  background colour, components in [0,1] (default 0,0,0)\n"
       "  --threads N         threads for the CPU methods (default: all)\n"
       "  --output FILE.png   output image (default hexvolume.png)\n"
       "  --json              print the timings as one JSON object\n"
       "  --list-methods      print the method names, one per line, and exit\n"
       "  --help              this text\n";
}

double ParseNumber(const std::string& option, const std::string& text)
{
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v))
  {
    throw InputError("option " + option + " needs a number, got '" + text + "'");
  }
  return v;
}

int ParseInteger(const std::string& option, const std::string& text)
{
  const double v = ParseNumber(option, text);
  if (v != std::floor(v) || std::abs(v) > 1e9)
  {
    throw InputError("option " + option + " needs an integer, got '" + text + "'");
  }
  return static_cast<int>(v);
}

Options ParseArguments(int argc, char* argv[], bool& help)
{
  Options o;
  help = false;
  std::vector<std::string> args(argv + 1, argv + argc);
  for (size_t i = 0; i < args.size(); ++i)
  {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size())
      {
        throw InputError("option " + a + " needs a value");
      }
      return args[++i];
    };
    if (a == "--help" || a == "-h")
    {
      help = true;
      return o;
    }
    else if (a == "--list-methods")
    {
      for (const Method& m : kMethods)
      {
        std::cout << m.Name << "\n";
      }
      std::exit(0);
    }
    else if (a == "--array")
    {
      o.Array = value();
    }
    else if (a == "--method")
    {
      o.Method = value();
      bool known = false;
      for (const Method& m : kMethods)
      {
        known = known || o.Method == m.Name;
      }
      if (!known)
      {
        throw InputError("unknown method '" + o.Method + "' (see --help)");
      }
    }
    else if (a == "--order")
    {
      o.Order = ParseInteger(a, value());
      if (o.Order < 1 || o.Order > 16)
      {
        throw InputError("--order must be in 1..16");
      }
    }
    else if (a == "--resample")
    {
      const std::string v = value();
      const size_t x = v.find('x'), y = x == std::string::npos ? x : v.find('x', x + 1);
      if (y == std::string::npos)
      {
        throw InputError("--resample needs NxNxN, got '" + v + "'");
      }
      o.Resample[0] = ParseInteger(a, v.substr(0, x));
      o.Resample[1] = ParseInteger(a, v.substr(x + 1, y - x - 1));
      o.Resample[2] = ParseInteger(a, v.substr(y + 1));
      for (int n : o.Resample)
      {
        if (n < 2 || n > 1024)
        {
          throw InputError("--resample dimensions must be in 2..1024");
        }
      }
    }
    else if (a == "--step")
    {
      o.Step = ParseNumber(a, value());
      if (!(o.Step > 0))
      {
        throw InputError("--step must be positive");
      }
    }
    else if (a == "--size")
    {
      const std::string v = value();
      const size_t x = v.find('x');
      if (x == std::string::npos)
      {
        throw InputError("--size needs WxH, got '" + v + "'");
      }
      o.Width = ParseInteger(a, v.substr(0, x));
      o.Height = ParseInteger(a, v.substr(x + 1));
      if (o.Width < 1 || o.Height < 1 || o.Width > 16384 || o.Height > 16384)
      {
        throw InputError("--size must be between 1x1 and 16384x16384");
      }
    }
    else if (a == "--azimuth")
    {
      o.Azimuth = ParseNumber(a, value());
    }
    else if (a == "--elevation")
    {
      o.Elevation = ParseNumber(a, value());
    }
    else if (a == "--zoom")
    {
      o.Zoom = ParseNumber(a, value());
      if (!(o.Zoom > 0))
      {
        throw InputError("--zoom must be positive");
      }
    }
    else if (a == "--tf")
    {
      o.TransferFunction = value();
    }
    else if (a == "--unit-distance")
    {
      o.UnitDistance = ParseNumber(a, value());
      if (!(o.UnitDistance > 0))
      {
        throw InputError("--unit-distance must be positive");
      }
    }
    else if (a == "--tolerance")
    {
      o.Tolerance = ParseNumber(a, value());
      if (!(o.Tolerance >= 1e-12 && o.Tolerance <= 0.1))
      {
        throw InputError("--tolerance must be in [1e-12, 0.1]");
      }
    }
    else if (a == "--background")
    {
      std::stringstream ss(value());
      std::string part;
      for (int c = 0; c < 3; ++c)
      {
        if (!std::getline(ss, part, ','))
        {
          throw InputError("--background needs R,G,B");
        }
        o.Background[c] = ParseNumber(a, part);
      }
    }
    else if (a == "--threads")
    {
      o.Threads = ParseInteger(a, value());
      if (o.Threads < 0)
      {
        throw InputError("--threads must be >= 0");
      }
    }
    else if (a == "--output" || a == "-o")
    {
      o.Output = value();
    }
    else if (a == "--json")
    {
      o.Json = true;
    }
    else if (!a.empty() && a[0] == '-')
    {
      throw InputError("unknown option '" + a + "' (see --help)");
    }
    else if (o.Input.empty())
    {
      o.Input = a;
    }
    else
    {
      throw InputError("more than one input file given ('" + o.Input + "', '" + a + "')");
    }
  }
  return o;
}

//------------------------------------------------------------------------------
vtkSmartPointer<vtkUnstructuredGrid> LoadMesh(const std::string& path, OneLineOutputWindow* messages)
{
  if (path.empty())
  {
    vtkNew<vtkHexahedralTestMeshSource> source;
    source->Update();
    return source->GetOutput();
  }
  vtkNew<vtkHexahedralMeshReader> reader;
  reader->SetFileName(path.c_str());
  {
    QuietStderr quiet; // the Exodus and NetCDF libraries print their own diagnostics
    reader->Update();
  }
  std::string error = messages->TakeError();
  if (error.empty() && reader->GetOutput()->GetNumberOfCells() > 0)
  {
    return reader->GetOutput();
  }
  // "vtkHexahedralMeshReader: Cannot read 'x': ..." -> "cannot read 'x': ..."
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
  throw InputError("cannot read '" + path + "': " + (error.empty() ? std::string("no cells in the file") : error));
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

struct TFPoint
{
  double S, R, G, B, A;
};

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
    std::ifstream file(spec);
    if (!file)
    {
      throw InputError("--tf '" + spec + "' is neither a preset (default, grayscale, rainbow, peaks) nor a readable file");
    }
    bool relative = false;
    std::vector<TFPoint> points;
    std::string line;
    int lineNumber = 0;
    while (std::getline(file, line))
    {
      ++lineNumber;
      const size_t hash = line.find('#');
      line = line.substr(0, hash);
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
      TFPoint p;
      p.S = ParseNumber("--tf", first);
      if (!(ss >> p.R >> p.G >> p.B >> p.A))
      {
        throw InputError("--tf '" + spec + "' line " + std::to_string(lineNumber) + ": expected 'scalar r g b opacity'");
      }
      points.push_back(p);
    }
    if (points.empty())
    {
      throw InputError("--tf '" + spec + "' has no points");
    }
    for (const TFPoint& p : points)
    {
      const double s = relative ? at(p.S) : p.S;
      color->AddRGBPoint(s, p.R, p.G, p.B);
      opacity->AddPoint(s, p.A);
    }
  }
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
}

/// Camera looking at the mesh's bounding sphere, then turned by azimuth and elevation.
void SetUpCamera(const double bounds[6], const Options& o, vtkCamera* camera)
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

struct RenderResult
{
  vtkSmartPointer<vtkImageData> Image; // premultiplied float RGBA (CPU methods)
  vtkSmartPointer<vtkImageData> Frame; // 8-bit RGB framebuffer (GPU methods)
  double FirstFrame = 0.0;
  double TimePerFrame = 0.0;
  vtkIdType LostRays = 0;
  double BytesPerCell = 0.0;
};

RenderResult RenderReference(vtkUnstructuredGrid* grid, vtkDataArray* array, int association,
  vtkVolumeProperty* property, vtkCamera* camera, const Options& o)
{
  vtkNew<vtkHexahedralReferenceRenderer> renderer;
  renderer->SetInputData(grid);
  renderer->SetInputArrayToProcess(0, 0, 0, association, array->GetName());
  renderer->SetVolumeProperty(property);
  renderer->SetCamera(camera);
  renderer->SetImageSize(o.Width, o.Height);
  renderer->SetErrorTolerance(o.Tolerance);
  renderer->SetNumberOfThreads(o.Threads);
  const double start = vtkTimerLog::GetUniversalTime();
  renderer->Update();
  RenderResult result;
  result.FirstFrame = vtkTimerLog::GetUniversalTime() - start;
  result.TimePerFrame = renderer->GetLastRenderTime();
  result.Image = renderer->GetOutput();
  return result;
}

/// Render with vtkHexahedralRayCastMapper in an offscreen window; the image is the
/// framebuffer (8-bit, over the background). Time per frame: median of re-renders.
RenderResult RenderMapper(vtkUnstructuredGrid* grid, vtkDataArray* array, int association,
  vtkVolumeProperty* property, vtkCamera* camera, const Options& o, OneLineOutputWindow* messages)
{
  vtkNew<vtkHexVolumeMapper> mapper;
  mapper->SetInputData(grid);
  mapper->SetMethod(vtkHexVolumeMapper::GetMethodFromName(o.Method.c_str()));
  mapper->SetQuadratureOrder(o.Order);
  mapper->SetSampleDimensions(o.Resample);
  mapper->SetSampleDistance(o.Step);
  if (association == vtkDataObject::FIELD_ASSOCIATION_CELLS)
  {
    mapper->SetScalarModeToUseCellFieldData();
  }
  else
  {
    mapper->SetScalarModeToUsePointFieldData();
  }
  mapper->SelectScalarArray(array->GetName());
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);
  vtkNew<vtkRenderer> renderer;
  renderer->AddVolume(volume);
  renderer->SetBackground(o.Background[0], o.Background[1], o.Background[2]);
  renderer->GetActiveCamera()->DeepCopy(camera);
  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  window->SetSize(o.Width, o.Height);
  window->AddRenderer(renderer);

  RenderResult result;
  double start = vtkTimerLog::GetUniversalTime();
  window->Render();
  result.FirstFrame = vtkTimerLog::GetUniversalTime() - start;
  if (!messages->PeekError().empty())
  {
    return result;
  }
  std::vector<double> times;
  for (int i = 0; i < 5; ++i)
  {
    renderer->GetActiveCamera()->Modified();
    start = vtkTimerLog::GetUniversalTime();
    window->Render();
    times.push_back(vtkTimerLog::GetUniversalTime() - start);
  }
  std::sort(times.begin(), times.end());
  result.TimePerFrame = times[times.size() / 2];
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->Update();
  result.Frame = vtkSmartPointer<vtkImageData>::New();
  result.Frame->DeepCopy(grab->GetOutput());
  result.LostRays = mapper->GetLastNumberOfLostRays();
  result.BytesPerCell = mapper->GetUploadedBytesPerCell();
  return result;
}

std::string JsonString(const std::string& s)
{
  std::string out = "\"";
  for (char c : s)
  {
    if (c == '"' || c == '\\')
    {
      out += '\\';
    }
    out += c;
  }
  return out + "\"";
}
}

int main(int argc, char* argv[])
{
  vtkNew<OneLineOutputWindow> messages;
  vtkOutputWindow::SetInstance(messages);
  // VTK's logger would print every error again, in several lines.
  vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  Options o;
  vtkSmartPointer<vtkUnstructuredGrid> grid;
  vtkDataArray* array = nullptr;
  int association = 0;
  vtkNew<vtkVolumeProperty> property;
  vtkNew<vtkCamera> camera;
  try
  {
    bool help = false;
    o = ParseArguments(argc, argv, help);
    if (help)
    {
      PrintHelp();
      return 0;
    }
    grid = LoadMesh(o.Input, messages);
    SelectArray(grid, o.Array, array, association);
    if (!array->GetName())
    {
      array->SetName("Scalars");
    }
    double range[2];
    ArrayRange(array, range);
    BuildTransferFunction(o.TransferFunction, range, property);
    double bounds[6];
    grid->GetBounds(bounds);
    double diagonal = std::sqrt(std::pow(bounds[1] - bounds[0], 2) +
      std::pow(bounds[3] - bounds[2], 2) + std::pow(bounds[5] - bounds[4], 2));
    diagonal = diagonal > 0.0 ? diagonal : 1.0;
    property->SetScalarOpacityUnitDistance(o.UnitDistance > 0
        ? o.UnitDistance
        : diagonal / std::cbrt(static_cast<double>(std::max<vtkIdType>(grid->GetNumberOfCells(), 1))));
    property->SetInterpolationTypeToLinear();
    SetUpCamera(bounds, o, camera);
  }
  catch (const InputError& e)
  {
    std::cerr << "hexvolume-render: " << e.what() << "\n";
    return kExitBadInput;
  }
  messages->FlushWarnings();

  RenderResult result;
  if (o.Method == "reference")
  {
    result = RenderReference(grid, array, association, property, camera, o);
  }
  else
  {
    result = RenderMapper(grid, array, association, property, camera, o, messages);
  }
  const std::string renderError = messages->TakeError();
  if (!renderError.empty() || (!result.Image && !result.Frame))
  {
    std::cerr << "hexvolume-render: rendering failed: " << (renderError.empty() ? "no image" : renderError) << "\n";
    // Bad data (no hexahedra, a wrong array) is an input error; anything else a failure.
    return renderError.find("no hexahedron") != std::string::npos ||
        renderError.find("tuples") != std::string::npos
      ? kExitBadInput
      : kExitRenderFailed;
  }

  vtkNew<vtkPremultipliedOverBackground> over;
  vtkNew<vtkPNGWriter> writer;
  if (result.Frame)
  {
    writer->SetInputData(result.Frame);
  }
  else
  {
    over->SetInputData(result.Image);
    over->SetBackground(o.Background);
    writer->SetInputConnection(over->GetOutputPort());
  }
  writer->SetFileName(o.Output.c_str());
  writer->Write();
  const std::string writeError = messages->TakeError();
  if (!writeError.empty() || writer->GetErrorCode() != 0)
  {
    std::cerr << "hexvolume-render: cannot write '" << o.Output << "': "
              << (writeError.empty() ? "write error" : writeError) << "\n";
    return kExitBadInput;
  }

  if (o.Json)
  {
    std::cout << "{\"method\": " << JsonString(o.Method) << ", \"input\": "
              << JsonString(o.Input.empty() ? "(built-in test mesh)" : o.Input)
              << ", \"array\": " << JsonString(array->GetName()) << ", \"cells\": " << grid->GetNumberOfCells()
              << ", \"width\": " << o.Width << ", \"height\": " << o.Height
              << ", \"first_frame_s\": " << result.FirstFrame
              << ", \"time_per_frame_s\": " << result.TimePerFrame << ", \"lost_rays\": " << result.LostRays
              << ", \"bytes_per_cell\": " << result.BytesPerCell << ", \"output\": " << JsonString(o.Output)
              << "}\n";
  }
  else
  {
    std::cout << o.Method << ": " << o.Width << "x" << o.Height << ", " << grid->GetNumberOfCells()
              << " cells, " << result.TimePerFrame << " s per frame -> " << o.Output << "\n";
  }
  return 0;
}
