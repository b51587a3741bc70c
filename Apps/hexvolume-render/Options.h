// hexvolume-render: the command line.

#ifndef hexvolume_render_Options_h
#define hexvolume_render_Options_h

#include <iosfwd>
#include <string>
#include <vector>

namespace hexvolume
{
struct Options
{
  std::string Input; // empty: the built-in test mesh
  int Resolution[3] = { 0, 0, 0 }; // cells of the built-in mesh per axis; 0: its default
  std::string Array;
  std::string Method = "quadrature";
  int Order = 4;
  double ErrorTolerance = 1.0 / 512.0;
  double EarlyRayTermination = 0.999; // opacity at which a ray stops (the mapper's default)
  long long MaximumBufferSize = 0; // 0: the GL limit
  std::string BlendMode = "composite"; // a vtkHexVolumeMapper::GetBlendModeName()
  std::vector<double> IsoValues;       // --iso-values (isosurface)
  bool HasAverageRange = false;        // --average-range given (average); else all scalars
  double AverageRange[2] = { 0.0, 0.0 };
  bool Shade = false; // --shade: vtkVolumeProperty::ShadeOn, lit by the renderer's lights
  // --ambient, --diffuse, --specular, --specular-power (only with --shade): each one
  // given is set on the volume property; the others keep vtkVolumeProperty's defaults.
  bool HasAmbient = false, HasDiffuse = false, HasSpecular = false, HasSpecularPower = false;
  double Ambient = 0.0, Diffuse = 0.0, Specular = 0.0, SpecularPower = 0.0;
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
  int Frames = 5;          // timed frames after the first
  bool CameraPath = false; // the frames turn the camera once around the mesh
  bool CompareReference = false;
  bool Json = false;
  bool Profile = false; // time the passes and count the work (mesh methods)
  int ImageSampleDistance = 0; // 0: auto-adjusted to the update rate; else fixed (auto off)
  double UpdateRate = 0.0;      // desired update rate of the timed frames; 0: VTK's still rate
};

/// What the command line asks for.
enum class Action
{
  Render,
  PrintHelp,
  ListMethods
};

/**
 * Fill `options` from the command line. --help and --list-methods end it where they
 * stand. Throws InputError for the first bad argument, in command-line order.
 */
Action ParseOptions(int argc, char* argv[], Options& options);

void PrintHelp(std::ostream& os);

/// --list-methods: one name per line.
void PrintMethodNames(std::ostream& os);

/// A finite number; `option` names it in the InputError otherwise.
double ParseNumber(const std::string& option, const std::string& text);
}

#endif
