#include "Render.h"

#include "Messages.h"
#include "Methods.h"
#include "Options.h"
#include "Scene.h"

#include "VtkMappers.h"
#include "WindowDisplay.h"

#include "vtkCamera.h"
#include "vtkDataArray.h"
#include "vtkHexVolumeImageComparison.h"
#include "vtkHexVolumeMapper.h"
#include "vtkHexahedralRayCastMapper.h"
#include "vtkHexahedralReferenceRenderer.h"
#include "vtkMeshRayCastMapper.h"
#include "vtkNew.h"
#include "vtkPremultipliedOverBackground.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkTetrahedralRayCastMapper.h"
#include "vtkTimerLog.h"
#include "vtkVolume.h"
#include "vtkWindowToImageFilter.h"
#include "vtk_glew.h"

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

namespace
{
using hexvolume::Options;
using hexvolume::RenderResult;
using hexvolume::Scene;

RenderResult RenderReference(const Scene& scene, const Options& o)
{
  vtkNew<vtkHexahedralReferenceRenderer> renderer;
  renderer->SetInputData(scene.Grid);
  renderer->SetInputArrayToProcess(0, 0, 0, scene.Association, scene.Array->GetName());
  renderer->SetVolumeProperty(scene.Property);
  renderer->SetCamera(scene.Camera);
  renderer->SetImageSize(o.Width, o.Height);
  renderer->SetErrorTolerance(o.Tolerance);
  renderer->SetNumberOfThreads(o.Threads);
  // The iso-values are the volume property's (GetIsoSurfaceValues(), set by BuildScene).
  renderer->SetBlendMode(vtkHexVolumeMapper::GetBlendModeFromName(o.BlendMode.c_str()));
  if (o.HasAverageRange)
  {
    renderer->SetAverageIPScalarRange(o.AverageRange[0], o.AverageRange[1]);
  }
  const double start = vtkTimerLog::GetUniversalTime();
  renderer->Update();
  RenderResult result;
  result.FirstFrame = vtkTimerLog::GetUniversalTime() - start;
  result.TimePerFrame = renderer->GetLastRenderTime();
  result.Image = renderer->GetOutput();
  return result;
}

// The mapper of a HexVolume method, set up from the options.
vtkSmartPointer<vtkHexVolumeMapper> MakeHexVolumeMapper(const Scene& scene, const Options& o)
{
  auto mapper = vtkSmartPointer<vtkHexVolumeMapper>::New();
  mapper->SetInputData(scene.Grid);
  mapper->SetMethod(vtkHexVolumeMapper::GetMethodFromName(o.Method.c_str()));
  mapper->SetQuadratureOrder(o.Order);
  mapper->SetErrorTolerance(o.ErrorTolerance);
  mapper->SetEarlyRayTerminationOpacity(o.EarlyRayTermination);
  mapper->SetMaximumBufferSize(static_cast<vtkIdType>(o.MaximumBufferSize));
  mapper->SetBlendMode(vtkHexVolumeMapper::GetBlendModeFromName(o.BlendMode.c_str()));
  if (o.HasAverageRange)
  {
    mapper->SetAverageIPScalarRange(o.AverageRange[0], o.AverageRange[1]);
  }
  mapper->SetSampleDimensions(o.Resample);
  mapper->SetSampleDistance(o.Step);
  mapper->SetAutoAdjustSampleDistances(o.ImageSampleDistance == 0);
  mapper->SetImageSampleDistance(std::max(1, o.ImageSampleDistance));
  if (scene.Association == vtkDataObject::FIELD_ASSOCIATION_CELLS)
  {
    mapper->SetScalarModeToUseCellFieldData();
  }
  else
  {
    mapper->SetScalarModeToUsePointFieldData();
  }
  mapper->SelectScalarArray(scene.Array->GetName());
  // Both mesh mappers, so that a fallback between them is profiled too.
  mapper->GetHexahedralMapper()->SetProfile(o.Profile);
  mapper->GetTetrahedralMapper()->SetProfile(o.Profile);
  return mapper;
}

double Median(std::vector<double> values)
{
  if (values.empty())
  {
    return 0.0;
  }
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// The profile of each timed frame, as the mapper left it; their medians, one by one.
struct ProfileFrames
{
  static constexpr int kCounts = 13;
  std::vector<double> Values[kCounts];

  void Add(vtkMeshRayCastMapper* m)
  {
    const double v[kCounts] = { m->GetLastBoundaryPassTime(), m->GetLastResolvePassTime(),
      m->GetLastCompositePassTime(), double(m->GetLastNumberOfDispatches()), double(m->GetLastNumberOfCrossings()),
      double(m->GetLastNumberOfCoveredPixels()), double(m->GetLastNumberOfCellSegments()),
      double(m->GetLastNumberOfIntegratedPieces()), double(m->GetLastNumberOfPatchTests()),
      double(m->GetLastNumberOfTransferFunctionReads()), double(m->GetLastNumberOfPsiTableReads()),
      double(m->GetLastNumberOfMappedPoints()), double(m->GetLastNumberOfDeferredRays()) };
    for (int k = 0; k < kCounts; ++k)
    {
      this->Values[k].push_back(v[k]);
    }
  }

  hexvolume::ProfileResult Medians() const
  {
    hexvolume::ProfileResult p;
    double* out[kCounts] = { &p.BoundaryPass, &p.ResolvePass, &p.CompositePass, &p.Dispatches, &p.Crossings,
      &p.CoveredPixels, &p.CellSegments, &p.IntegratedPieces, &p.PatchTests, &p.TransferFunctionReads,
      &p.PsiTableReads, &p.MappedPoints, &p.DeferredRays };
    for (int k = 0; k < kCounts; ++k)
    {
      *out[k] = Median(this->Values[k]);
    }
    p.Measured = !this->Values[0].empty();
    return p;
  }
};

vtkSmartPointer<vtkImageData> GrabFrame(vtkRenderWindow* window)
{
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->ShouldRerenderOff();
  grab->Update();
  auto frame = vtkSmartPointer<vtkImageData>::New();
  frame->DeepCopy(grab->GetOutput());
  return frame;
}

std::string GLErrorName(GLenum e)
{
  const char* name = "unknown";
  switch (e)
  {
    case GL_INVALID_ENUM:
      name = "GL_INVALID_ENUM";
      break;
    case GL_INVALID_VALUE:
      name = "GL_INVALID_VALUE";
      break;
    case GL_INVALID_OPERATION:
      name = "GL_INVALID_OPERATION";
      break;
    case GL_INVALID_FRAMEBUFFER_OPERATION:
      name = "GL_INVALID_FRAMEBUFFER_OPERATION";
      break;
    case GL_OUT_OF_MEMORY:
      name = "GL_OUT_OF_MEMORY";
      break;
    case GL_STACK_OVERFLOW:
      name = "GL_STACK_OVERFLOW";
      break;
    case GL_STACK_UNDERFLOW:
      name = "GL_STACK_UNDERFLOW";
      break;
  }
  char code[16];
  std::snprintf(code, sizeof(code), "0x%04x", static_cast<unsigned>(e));
  return std::string(name) + " (" + code + ")";
}

// The OpenGL errors raised since the last call, named, "" if none. The mappers'
// own checks are compiled out of release builds, so the program asks after its frames.
std::string TakeGLErrors(vtkRenderWindow* window, const char* when)
{
  window->MakeCurrent();
  std::string errors;
  // A context that is lost reports forever; a few say enough.
  for (int i = 0; i < 8; ++i)
  {
    const GLenum e = glGetError();
    if (e == GL_NO_ERROR)
    {
      break;
    }
    errors += (errors.empty() ? "" : ", ") + GLErrorName(e);
  }
  return errors.empty() ? errors : errors + " after " + when;
}

// "OpenGL renderer string: ..." of the window's capabilities.
std::string RendererString(vtkRenderWindow* window)
{
  const char* text = window->ReportCapabilities();
  std::istringstream lines(text ? text : "");
  for (std::string line; std::getline(lines, line);)
  {
    const size_t at = line.find("renderer string:");
    if (at != std::string::npos)
    {
      const size_t start = line.find_first_not_of(' ', at + 16);
      return start == std::string::npos ? std::string() : line.substr(start);
    }
  }
  return "unknown";
}

// The first frame against the CPU reference of the same view, over the same background.
void CompareWithReference(const Scene& scene, const Options& o, RenderResult& result)
{
  const RenderResult reference = RenderReference(scene, o);
  vtkNew<vtkPremultipliedOverBackground> over;
  over->SetInputData(reference.Image);
  over->SetBackground(o.Background);
  over->Update();
  vtkNew<vtkHexVolumeImageComparison> compare;
  compare->SetNumberOfComponents(3);
  compare->Compare(result.Frame, over->GetOutput());
  result.Compared = true;
  result.RMSE = compare->GetRMSE();
  result.MaximumError = compare->GetMaximumAbsoluteError();
}

/// Render with a mapper (a vtkHexVolumeMapper method, or one of VTK's) in an offscreen
/// window; the image is the first frame's framebuffer (8-bit, over the background).
/// Time per frame: the median of --frames re-renders, along the camera path if asked.
RenderResult RenderMapper(const Scene& scene, const Options& o, vtkHexVolumeRenderOutputWindow* messages)
{
  vtkSmartPointer<vtkHexVolumeMapper> ours;
  vtkSmartPointer<vtkAbstractVolumeMapper> mapper;
  vtkVolumeProperty* property = scene.Property;
  hexvolume::VtkMapper vtkMapper;
  if (hexvolume::IsVtkMethod(o.Method))
  {
    vtkMapper = hexvolume::MakeVtkMapper(o.Method, scene, o);
    mapper = vtkMapper.Mapper;
    property = vtkMapper.Property;
  }
  else
  {
    ours = MakeHexVolumeMapper(scene, o);
    mapper = ours;
  }
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);
  vtkNew<vtkRenderer> renderer;
  renderer->AddVolume(volume);
  renderer->SetBackground(o.Background[0], o.Background[1], o.Background[2]);
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->DeepCopy(scene.Camera);
  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  // No multisampling, as in the benchmark: a volume gains nothing from it, and the
  // projected tetrahedra would pay for it (twice the time here).
  window->SetMultiSamples(0);
  window->SetSize(o.Width, o.Height);
  window->AddRenderer(renderer);
  const hexvolume::WindowDisplay display(window);

  RenderResult result;
  double start = vtkTimerLog::GetUniversalTime();
  window->Render();
  result.FirstFrame = vtkTimerLog::GetUniversalTime() - start;
  if (messages->HasError())
  {
    vtkMeshRayCastMapper* mesh = ours ? vtkMeshRayCastMapper::SafeDownCast(ours->GetActiveMapper()) : nullptr;
    result.MeshRefused = mesh && mesh->GetLastMeshRefused();
    return result;
  }
  result.Frame = GrabFrame(window);
  result.GLErrors = TakeGLErrors(window, "the first frame");
  result.Renderer = RendererString(window);
  std::vector<double> times;
  ProfileFrames profile;
  if (o.UpdateRate > 0.0)
  {
    // What an interactor does while the camera moves: the first frame (compiles,
    // uploads) was a still one, the timed ones are allotted 1 / rate seconds. One more
    // still frame first, untimed: the mapper's cost estimate skips a frame that
    // compiled, and the first interactive frame needs one.
    window->Render();
    window->SetDesiredUpdateRate(o.UpdateRate);
  }
  for (int i = 0; i < o.Frames; ++i)
  {
    if (o.CameraPath)
    {
      camera->Azimuth(360.0 / o.Frames);
    }
    camera->Modified();
    start = vtkTimerLog::GetUniversalTime();
    window->Render();
    times.push_back(vtkTimerLog::GetUniversalTime() - start);
    // The mesh mapper the frame was drawn with (the method's, or its fallback).
    vtkMeshRayCastMapper* mesh = ours ? vtkMeshRayCastMapper::SafeDownCast(ours->GetActiveMapper()) : nullptr;
    if (o.Profile && mesh && mesh->GetProfile())
    {
      profile.Add(mesh);
    }
  }
  if (result.GLErrors.empty())
  {
    result.GLErrors = TakeGLErrors(window, "the timed frames");
  }
  result.Frames = o.Frames;
  result.TimePerFrame = Median(times);
  result.Profile = profile.Medians();
  if (ours)
  {
    result.LostRays = ours->GetLastNumberOfLostRays();
    result.BytesPerCell = ours->GetUploadedBytesPerCell();
    result.ImageSampleDistance = ours->GetLastImageSampleDistance();
  }
  if (o.CompareReference)
  {
    CompareWithReference(scene, o, result);
  }
  return result;
}
}

hexvolume::RenderResult hexvolume::Render(
  const Scene& scene, const Options& o, vtkHexVolumeRenderOutputWindow* messages)
{
  RenderResult result =
    IsReferenceMethod(o.Method) ? RenderReference(scene, o) : RenderMapper(scene, o, messages);
  const std::string error = messages->TakeError();
  if (error.empty() && (result.Image || result.Frame))
  {
    return result;
  }
  const std::string line = "rendering failed: " + (error.empty() ? std::string("no image") : error);
  // Asked only now, so that a good input costs nothing more: bad data (no
  // hexahedron, an array of the wrong size) or a mesh larger than this GPU takes is an
  // input error, anything else a failure.
  if (result.MeshRefused || !IsRenderable(scene))
  {
    throw InputError(line);
  }
  throw RenderError(line);
}
