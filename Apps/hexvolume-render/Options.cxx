#include "Options.h"

#include "Messages.h"
#include "Methods.h"

#include "vtkHexVolumeMapper.h"
#include "vtkNew.h"
#include "vtkVolumeProperty.h"

#include "vtksys/CommandLineArguments.hxx"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <ostream>
#include <sstream>
#include <utility>
#include <vector>

namespace
{
using hexvolume::InputError;
using hexvolume::Options;
using hexvolume::Action;

/// One option: its names, its line in --help and what it does with its value.
struct OptionSpec
{
  const char* Name;
  const char* Alias; // nullptr: none (aliases are not shown by --help)
  const char* Value; // how --help names the value; nullptr: the option takes none
  std::string Help;  // lines after the first are indented under the first
  std::function<void(const std::string& option, const std::string& value)> Apply;
};

int ParseInteger(const std::string& option, const std::string& text)
{
  const double v = hexvolume::ParseNumber(option, text);
  if (v != std::floor(v) || std::abs(v) > 1e9)
  {
    throw InputError("option " + option + " needs an integer, got '" + text + "'");
  }
  return static_cast<int>(v);
}

void ParseResample(const std::string& option, const std::string& v, int resample[3])
{
  const size_t x = v.find('x'), y = x == std::string::npos ? x : v.find('x', x + 1);
  if (y == std::string::npos)
  {
    throw InputError("--resample needs NxNxN, got '" + v + "'");
  }
  resample[0] = ParseInteger(option, v.substr(0, x));
  resample[1] = ParseInteger(option, v.substr(x + 1, y - x - 1));
  resample[2] = ParseInteger(option, v.substr(y + 1));
  for (int c = 0; c < 3; ++c)
  {
    if (resample[c] < 2 || resample[c] > 1024)
    {
      throw InputError("--resample dimensions must be in 2..1024");
    }
  }
}

void ParseResolution(const std::string& option, const std::string& v, int resolution[3])
{
  const size_t x = v.find('x'), y = x == std::string::npos ? x : v.find('x', x + 1);
  if (y == std::string::npos)
  {
    throw InputError("--resolution needs NxMxK, got '" + v + "'");
  }
  resolution[0] = ParseInteger(option, v.substr(0, x));
  resolution[1] = ParseInteger(option, v.substr(x + 1, y - x - 1));
  resolution[2] = ParseInteger(option, v.substr(y + 1));
  for (int c = 0; c < 3; ++c)
  {
    if (resolution[c] < 1 || resolution[c] > 1000)
    {
      throw InputError("--resolution cells per axis must be in 1..1000");
    }
  }
}

void ParseSize(const std::string& option, const std::string& v, Options& o)
{
  const size_t x = v.find('x');
  if (x == std::string::npos)
  {
    throw InputError("--size needs WxH, got '" + v + "'");
  }
  o.Width = ParseInteger(option, v.substr(0, x));
  o.Height = ParseInteger(option, v.substr(x + 1));
  if (o.Width < 1 || o.Height < 1 || o.Width > 16384 || o.Height > 16384)
  {
    throw InputError("--size must be between 1x1 and 16384x16384");
  }
}

void ParseBackground(const std::string& option, const std::string& v, double background[3])
{
  std::stringstream ss(v);
  std::string part;
  for (int c = 0; c < 3; ++c)
  {
    if (!std::getline(ss, part, ','))
    {
      throw InputError("--background needs R,G,B");
    }
    background[c] = hexvolume::ParseNumber(option, part);
  }
}

/// A comma-separated list of numbers (at least one).
std::vector<double> ParseNumberList(const std::string& option, const std::string& v)
{
  std::vector<double> values;
  std::stringstream ss(v);
  std::string part;
  while (std::getline(ss, part, ','))
  {
    values.push_back(hexvolume::ParseNumber(option, part));
  }
  if (values.empty() || (!v.empty() && v.back() == ','))
  {
    throw InputError(option + " needs numbers separated by commas, got '" + v + "'");
  }
  return values;
}

std::string BlendModeHelp()
{
  std::string help = "blend mode (docs/blend-modes.md; default composite):";
  std::string names;
  for (int mode = 0; vtkHexVolumeMapper::GetBlendModeName(mode); ++mode)
  {
    names += std::string(names.empty() ? "" : "|") + vtkHexVolumeMapper::GetBlendModeName(mode);
  }
  return help + "\n" + names + "\n(other than composite: quadrature, adaptive, reference, vtk-gpu-resampled)";
}

/// A number that must be positive, for the options whose 0 would mean "the default".
double ParsePositive(const std::string& option, const std::string& v)
{
  const double x = hexvolume::ParseNumber(option, v);
  if (!(x > 0))
  {
    throw InputError(option + " must be positive");
  }
  return x;
}

/// A lighting coefficient of --shade, in [lo, hi].
double ParseCoefficient(const std::string& option, const std::string& v, double lo, double hi)
{
  const double x = hexvolume::ParseNumber(option, v);
  if (!(x >= lo && x <= hi))
  {
    std::ostringstream range;
    range << lo << ".." << hi;
    throw InputError(option + " must be in " + range.str());
  }
  return x;
}

/// The default of a vtkVolumeProperty lighting coefficient, for --help.
std::string DefaultOf(double (vtkVolumeProperty::*get)(int))
{
  vtkNew<vtkVolumeProperty> property;
  std::ostringstream text;
  text << "(default " << ((*property).*get)(0) << ", vtkVolumeProperty's)";
  return text.str();
}

std::string MethodHelp()
{
  std::string help = "rendering method (default quadrature):";
  for (const std::string& name : hexvolume::MethodNames())
  {
    help += "\n  " + name + ": " + hexvolume::MethodDescription(name);
  }
  return help;
}

std::vector<OptionSpec> OptionSpecs(Options& o, Action& action)
{
  using Value = const std::string&;
  return {
    { "--array", nullptr, "NAME", "scalar array (point data, else cell data; default: active scalars)",
      [&o](Value, Value v) { o.Array = v; } },
    { "--method", nullptr, "NAME", MethodHelp(),
      [&o](Value, Value v) {
        if (!hexvolume::IsMethod(v))
        {
          throw InputError("unknown method '" + v + "' (see --help)");
        }
        o.Method = v;
      } },
    { "--order", nullptr, "N", "Gauss-Legendre order of the quadrature method, 1..16 (default 4)",
      [&o](Value a, Value v) {
        o.Order = ParseInteger(a, v);
        if (o.Order < 1 || o.Order > 16)
        {
          throw InputError("--order must be in 1..16");
        }
      } },
    { "--error-tolerance", nullptr, "E",
      "error allowed per pixel and channel of the hexahedral methods, 0..0.1\n"
      "(default 0.001953125, half an 8-bit step; 0: fixed quadrature order, whole chords)",
      [&o](Value a, Value v) {
        o.ErrorTolerance = hexvolume::ParseNumber(a, v);
        if (!(o.ErrorTolerance >= 0.0 && o.ErrorTolerance <= 0.1))
        {
          throw InputError("--error-tolerance must be in 0..0.1");
        }
      } },
    { "--early-ray-termination", nullptr, "A",
      "opacity at which a ray of the GPU methods stops, 0.5..1 (default 0.999; the error\n"
      "tolerance may stop rays later, never earlier)",
      [&o](Value a, Value v) {
        o.EarlyRayTermination = hexvolume::ParseNumber(a, v);
        if (!(o.EarlyRayTermination >= 0.5 && o.EarlyRayTermination <= 1.0))
        {
          throw InputError("--early-ray-termination must be in 0.5..1");
        }
      } },
    { "--maximum-buffer-size", nullptr, "BYTES",
      "largest GPU buffer a mesh method makes (the mapper's MaximumBufferSize): a larger\n"
      "mesh array is split over several storage blocks (default 0: OpenGL's limit)",
      [&o](Value a, Value v) {
        const double bytes = hexvolume::ParseNumber(a, v);
        if (!(bytes >= 0.0 && bytes <= 1.0e18) || bytes != std::floor(bytes))
        {
          throw InputError("--maximum-buffer-size must be a whole number of bytes, 0 or more");
        }
        o.MaximumBufferSize = static_cast<long long>(bytes);
      } },
    { "--blend-mode", nullptr, "MODE", BlendModeHelp(),
      [&o](Value, Value v) {
        if (vtkHexVolumeMapper::GetBlendModeFromName(v.c_str()) < 0)
        {
          throw InputError("unknown blend mode '" + v +
            "' (composite, maximum, minimum, average, additive or isosurface)");
        }
        o.BlendMode = v;
      } },
    { "--iso-values", nullptr, "V1,V2,...",
      "the iso-values of --blend-mode isosurface (scalar values; required there)",
      [&o](Value a, Value v) { o.IsoValues = ParseNumberList(a, v); } },
    { "--average-range", nullptr, "LO,HI",
      "of --blend-mode average: average only where the scalar is in [LO, HI]\n(default: all)",
      [&o](Value a, Value v) {
        const std::vector<double> range = ParseNumberList(a, v);
        if (range.size() != 2 || !(range[0] <= range[1]))
        {
          throw InputError("--average-range needs LO,HI with LO <= HI, got '" + v + "'");
        }
        o.HasAverageRange = true;
        o.AverageRange[0] = range[0];
        o.AverageRange[1] = range[1];
      } },
    { "--shade", nullptr, nullptr,
      "shade the volume (vtkVolumeProperty::ShadeOn: VTK's volume lighting with\n"
      "the renderer's lights, the gradient of the field as the normal); composite\n"
      "and isosurface blend modes; quadrature, adaptive, vtk-gpu-resampled",
      [&o](Value, Value) { o.Shade = true; } },
    { "--ambient", nullptr, "A", "ambient coefficient of --shade, 0..1 " + DefaultOf(&vtkVolumeProperty::GetAmbient),
      [&o](Value a, Value v) {
        o.Ambient = ParseCoefficient(a, v, 0.0, 1.0);
        o.HasAmbient = true;
      } },
    { "--diffuse", nullptr, "D", "diffuse coefficient of --shade, 0..1 " + DefaultOf(&vtkVolumeProperty::GetDiffuse),
      [&o](Value a, Value v) {
        o.Diffuse = ParseCoefficient(a, v, 0.0, 1.0);
        o.HasDiffuse = true;
      } },
    { "--specular", nullptr, "S",
      "specular coefficient of --shade, 0..1 " + DefaultOf(&vtkVolumeProperty::GetSpecular),
      [&o](Value a, Value v) {
        o.Specular = ParseCoefficient(a, v, 0.0, 1.0);
        o.HasSpecular = true;
      } },
    { "--specular-power", nullptr, "P",
      "specular power of --shade, 0..128 " + DefaultOf(&vtkVolumeProperty::GetSpecularPower),
      [&o](Value a, Value v) {
        o.SpecularPower = ParseCoefficient(a, v, 0.0, 128.0);
        o.HasSpecularPower = true;
      } },
    { "--image-sample-distance", nullptr, "S",
      "cast rays every S pixels, 1..32, and interpolate (mesh methods);\n"
      "default: chosen from the update rate (1 for still frames)",
      [&o](Value a, Value v) {
        o.ImageSampleDistance = ParseInteger(a, v);
        if (o.ImageSampleDistance < 1 || o.ImageSampleDistance > 32)
        {
          throw InputError("--image-sample-distance must be in 1..32");
        }
      } },
    { "--update-rate", nullptr, "R",
      "desired update rate of the timed frames, frames per second, as an\n"
      "interactor sets it while the camera moves (default: VTK's still rate)",
      [&o](Value a, Value v) { o.UpdateRate = ParsePositive(a, v); } },
    { "--resolution", nullptr, "NxMxK",
      "cells of the built-in mesh along x, y, z (default 6x24x6; the\n"
      "benchmark's 10^6-cell mesh is 63x252x63); not with FILE",
      [&o](Value a, Value v) { ParseResolution(a, v, o.Resolution); } },
    { "--resample", nullptr, "NxNxN", "grid of the regular methods, in points (default 128x128x128)",
      [&o](Value a, Value v) { ParseResample(a, v, o.Resample); } },
    { "--step", nullptr, "H",
      "ray step of the regular methods, world units (default: half the\n"
      "smallest grid spacing for regular-post, the spacing for regular-preint)",
      [&o](Value a, Value v) { o.Step = ParsePositive(a, v); } },
    { "--size", nullptr, "WxH", "image size in pixels (default 256x256)",
      [&o](Value a, Value v) { ParseSize(a, v, o); } },
    { "--azimuth", nullptr, "DEG", "camera azimuth about the mesh (default 30)",
      [&o](Value a, Value v) { o.Azimuth = hexvolume::ParseNumber(a, v); } },
    { "--elevation", nullptr, "DEG", "camera elevation (default 25)",
      [&o](Value a, Value v) { o.Elevation = hexvolume::ParseNumber(a, v); } },
    { "--zoom", nullptr, "F", "camera zoom factor (default 1)",
      [&o](Value a, Value v) { o.Zoom = ParsePositive(a, v); } },
    { "--tf", nullptr, "PRESET|FILE",
      "transfer function: default (cool to warm, diverging), grayscale,\n"
      "rainbow, peaks (narrow opacity peaks), or a file of lines\n"
      "'scalar r g b opacity' ('# ' comments; a line 'relative' makes\n"
      "scalars fractions of the data range)",
      [&o](Value, Value v) { o.TransferFunction = v; } },
    { "--unit-distance", nullptr, "U",
      "ScalarOpacityUnitDistance (default: bounds diagonal / cells^(1/3))",
      [&o](Value a, Value v) { o.UnitDistance = ParsePositive(a, v); } },
    { "--tolerance", nullptr, "E", "error tolerance per pixel of the reference method (default 1e-6)",
      [&o](Value a, Value v) {
        o.Tolerance = hexvolume::ParseNumber(a, v);
        if (!(o.Tolerance >= 1e-12 && o.Tolerance <= 0.1))
        {
          throw InputError("--tolerance must be in [1e-12, 0.1]");
        }
      } },
    { "--background", nullptr, "R,G,B", "background colour, components in [0,1] (default 0,0,0)",
      [&o](Value a, Value v) { ParseBackground(a, v, o.Background); } },
    { "--threads", nullptr, "N", "threads for the CPU methods (default: all)",
      [&o](Value a, Value v) {
        o.Threads = ParseInteger(a, v);
        if (o.Threads < 0)
        {
          throw InputError("--threads must be >= 0");
        }
      } },
    { "--frames", nullptr, "N", "timed frames after the first; the time per frame is their median (default 5)",
      [&o](Value a, Value v) {
        o.Frames = ParseInteger(a, v);
        if (o.Frames < 1 || o.Frames > 10000)
        {
          throw InputError("--frames must be in 1..10000");
        }
      } },
    { "--camera-path", nullptr, nullptr,
      "the timed frames turn the camera once around the mesh (azimuth steps of\n"
      "360/N degrees, as the benchmark does); default: the same view each frame",
      [&o](Value, Value) { o.CameraPath = true; } },
    { "--compare-reference", nullptr, nullptr,
      "also render the CPU reference of the first view and report the RMSE and\n"
      "maximum difference of the 8-bit images (1/255) in the output",
      [&o](Value, Value) { o.CompareReference = true; } },
    { "--output", "-o", "FILE.png", "output image (default hexvolume.png)",
      [&o](Value, Value v) { o.Output = v; } },
    { "--json", nullptr, nullptr, "print the timings as one JSON object",
      [&o](Value, Value) { o.Json = true; } },
    { "--profile", nullptr, nullptr,
      "profile the frames (quadrature, adaptive, tet5, tet6): GPU time of each\n"
      "pass (boundary, resolve, composite), dispatches, and the work counted\n"
      "by the profile shader variant (segments, pieces, patch tests, storage\n"
      "reads), each the median over the timed frames; its queries stall, so\n"
      "the times per frame are a little longer than without",
      [&o](Value, Value) { o.Profile = true; } },
    { "--list-methods", nullptr, nullptr, "print the method names, one per line, and exit",
      [&action](Value, Value) { action = Action::ListMethods; } },
    { "--help", "-h", nullptr, "this text", [&action](Value, Value) { action = Action::PrintHelp; } },
  };
}

/// What a vtksys callback needs: vtksys stops at a callback that returns 0 but
/// cannot say why, so the reason is left here.
struct ParseState
{
  Action* Requested = nullptr;
  bool Failed = false;
  std::string Error;
};

struct Binding
{
  const OptionSpec* Spec;
  ParseState* State;
};

int Dispatch(const char* option, const char* value, void* data)
{
  const Binding* binding = static_cast<const Binding*>(data);
  try
  {
    binding->Spec->Apply(option, value ? value : "");
  }
  catch (const InputError& e)
  {
    binding->State->Failed = true;
    binding->State->Error = e.what();
    return 0;
  }
  // --help and --list-methods end the command line where they stand.
  return *binding->State->Requested == Action::Render ? 1 : 0;
}

/// The blend-mode options agree with each other and with the method.
void CheckBlendMode(const Options& o)
{
  if (o.BlendMode == "isosurface" && o.IsoValues.empty())
  {
    throw InputError("--blend-mode isosurface needs --iso-values V1,V2,...");
  }
  if (o.BlendMode != "isosurface" && !o.IsoValues.empty())
  {
    throw InputError("--iso-values needs --blend-mode isosurface (the blend mode is " + o.BlendMode + ")");
  }
  if (o.BlendMode != "average" && o.HasAverageRange)
  {
    throw InputError("--average-range needs --blend-mode average (the blend mode is " + o.BlendMode + ")");
  }
  if (!hexvolume::SupportsBlendMode(o.Method, o.BlendMode))
  {
    throw InputError("blend mode " + o.BlendMode + " is not supported by method " + o.Method +
      "; use the hexahedral methods (quadrature, adaptive)");
  }
}

/// The shading options agree with each other, the blend mode and the method.
void CheckShading(const Options& o)
{
  const std::pair<bool, const char*> coefficients[] = { { o.HasAmbient, "--ambient" },
    { o.HasDiffuse, "--diffuse" }, { o.HasSpecular, "--specular" }, { o.HasSpecularPower, "--specular-power" } };
  for (const auto& c : coefficients)
  {
    if (c.first && !o.Shade)
    {
      throw InputError(std::string(c.second) + " needs --shade");
    }
  }
  if (!o.Shade)
  {
    return;
  }
  if (!hexvolume::SupportsShading(o.Method))
  {
    throw InputError("shading is not supported by method " + o.Method +
      "; use the hexahedral methods (quadrature, adaptive), reference or vtk-gpu-resampled");
  }
  if (o.BlendMode != "composite" && o.BlendMode != "isosurface")
  {
    throw InputError("--shade needs --blend-mode composite or isosurface (the blend mode is " + o.BlendMode + ")");
  }
}

/// An argument that is no option: the input file, given once.
void TakeOperand(const std::string& a, Options& o)
{
  if (!a.empty() && a[0] == '-')
  {
    throw InputError("unknown option '" + a + "' (see --help)");
  }
  if (!o.Input.empty())
  {
    throw InputError("more than one input file given ('" + o.Input + "', '" + a + "')");
  }
  o.Input = a;
}
}

double hexvolume::ParseNumber(const std::string& option, const std::string& text)
{
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v))
  {
    throw InputError("option " + option + " needs a number, got '" + text + "'");
  }
  return v;
}

hexvolume::Action hexvolume::ParseOptions(int argc, char* argv[], Options& options)
{
  Action action = Action::Render;
  const std::vector<OptionSpec> specs = OptionSpecs(options, action);
  ParseState state;
  state.Requested = &action;
  std::vector<Binding> bindings;
  bindings.reserve(specs.size()); // vtksys keeps pointers to them

  vtksys::CommandLineArguments args;
  args.Initialize(argc, argv);
  args.StoreUnusedArguments(true);
  for (const OptionSpec& spec : specs)
  {
    bindings.push_back({ &spec, &state });
    const auto type = spec.Value ? vtksys::CommandLineArguments::SPACE_ARGUMENT
                                 : vtksys::CommandLineArguments::NO_ARGUMENT;
    for (const char* name : { spec.Name, spec.Alias })
    {
      if (name)
      {
        args.AddCallback(name, type, Dispatch, &bindings.back(), spec.Help.c_str());
      }
    }
  }
  const bool complete = args.Parse() != 0;

  // vtksys sets aside the arguments it does not know and stops at the first option
  // that fails, so every argument set aside came before that option: judging them
  // first reports the first bad argument of the command line.
  int count = 0;
  char** unused = nullptr;
  args.GetUnusedArguments(&count, &unused);
  const std::vector<std::string> operands(unused + std::min(count, 1), unused + count); // past argv[0]
  args.DeleteRemainingArguments(count, &unused);
  for (const std::string& operand : operands)
  {
    TakeOperand(operand, options);
  }
  if (state.Failed)
  {
    throw InputError(state.Error);
  }
  if (!complete && action == Action::Render)
  {
    // Nothing failed, so vtksys stopped at an option with no value: the last argument.
    throw InputError("option " + std::string(argv[argc - 1]) + " needs a value");
  }
  if (action == Action::Render && options.Profile && !IsMeshMethod(options.Method))
  {
    throw InputError("--profile needs a mesh method (quadrature, adaptive, tet5, tet6), not '" + options.Method + "'");
  }
  if (action == Action::Render)
  {
    CheckBlendMode(options);
    CheckShading(options);
  }
  return action;
}

void hexvolume::PrintHelp(std::ostream& os)
{
  os << "Usage: hexvolume-render [options] [FILE]\n"
        "Render an unstructured hexahedral mesh with HexVolume and write a PNG.\n"
        "FILE: .vtu, legacy .vtk, .vts or Exodus .ex2/.exo/.e (structured grids become\n"
        "hexahedra); without FILE, the built-in test mesh (vtkHexahedralTestMeshSource).\n\n"
        "Options:\n";
  const std::string indent(22, ' ');
  Options unusedOptions;
  Action unusedAction = Action::Render;
  for (const OptionSpec& spec : OptionSpecs(unusedOptions, unusedAction))
  {
    std::string head = "  " + std::string(spec.Name) + (spec.Value ? " " + std::string(spec.Value) : "");
    head.resize(std::max(head.size() + 1, indent.size()), ' ');
    std::stringstream help(spec.Help);
    std::string line;
    for (bool first = true; std::getline(help, line); first = false)
    {
      os << (first ? head : indent) << line << "\n";
    }
  }
}

void hexvolume::PrintMethodNames(std::ostream& os)
{
  for (const std::string& name : MethodNames())
  {
    os << name << "\n";
  }
}
