#include "vtkHexVolumeMapper.h"

#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkHexVolumeRayCastPasses.h"
#include "vtkHexVolumeScalarReduction.h"
#include "vtkHexahedraToTetrahedra.h"
#include "vtkHexahedralRayCastMapper.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderWindow.h" // For vtkHexVolumeRayCastPasses
#include "vtkRegularGridRayCastMapper.h"
#include "vtkRenderer.h"
#include "vtkResampleToImage.h"
#include "vtkTetrahedralRayCastMapper.h"
#include "vtkTimerLog.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeMapper.h" // For the blend modes

#include <algorithm>
#include <cstring>
#include <string>

namespace
{
enum Family
{
  HEXAHEDRAL,
  TETRAHEDRAL,
  REGULAR
};

enum Preprocessing
{
  NONE,
  SPLIT_5,
  SPLIT_6,
  RESAMPLE
};

struct MethodInfo
{
  int Method;
  const char* Name;
  Family Mapper;
  Preprocessing Preprocess;
  int Setting; // the mapper's integration method or classification
  const char* Description;
  const char* Label;
};

#define HEXVOLUME_METHOD(method, name, mapper, preprocess, setting, description, label)                          \
  { vtkHexVolumeMapper::method, name, mapper, preprocess, setting, description, label },
constexpr MethodInfo kMethods[] = {
#include "vtkHexVolumeMethods.def"
};
#undef HEXVOLUME_METHOD
constexpr int kNumberOfMethods = static_cast<int>(sizeof(kMethods) / sizeof(kMethods[0]));

// The table is in enum order: a method's entry is kMethods[method].
constexpr bool InEnumOrder(int i = 0)
{
  return i == kNumberOfMethods || (kMethods[i].Method == i && InEnumOrder(i + 1));
}
static_assert(InEnumOrder(), "vtkHexVolumeMethods.def must list the methods in the order of the Methods enum");
static_assert(kNumberOfMethods == vtkHexVolumeMapper::REGULAR_PREINTEGRATED + 1,
  "vtkHexVolumeMethods.def must list every method of the Methods enum");

// A forwarded message without the "ERROR: In file, line N / class (address): " lead.
std::string StripLocation(const std::string& message)
{
  const size_t at = message.find("): ");
  std::string text = at == std::string::npos ? message : message.substr(at + 3);
  while (!text.empty() && (text.back() == '\n' || text.back() == ' '))
  {
    text.pop_back();
  }
  return text;
}

const MethodInfo* Info(int method)
{
  return method >= 0 && method < kNumberOfMethods ? &kMethods[method] : nullptr;
}

// The blend modes HexVolume renders, in the order (and with the values) of
// vtkVolumeMapper's enum.
constexpr const char* kBlendModeNames[] = { "composite", "maximum", "minimum", "average", "additive",
  "isosurface" };
static_assert(sizeof(kBlendModeNames) / sizeof(kBlendModeNames[0]) == vtkVolumeMapper::ISOSURFACE_BLEND + 1,
  "one name for each blend mode of vtkVolumeMapper's enum up to ISOSURFACE_BLEND");

bool SupportsBlendMode(const MethodInfo& m, int mode)
{
  return m.Mapper == HEXAHEDRAL ? vtkHexahedralRayCastMapper::IsSupportedBlendMode(mode)
                                : mode == vtkVolumeMapper::COMPOSITE_BLEND;
}

// "blend mode 'maximum' (1)", or "blend mode 6" for a value that is no mode named here.
std::string BlendModeText(int mode)
{
  const char* name = vtkHexVolumeMapper::GetBlendModeName(mode);
  return name ? "blend mode '" + std::string(name) + "' (" + std::to_string(mode) + ")"
              : "blend mode " + std::to_string(mode);
}
}

class vtkHexVolumeMapper::Internals
{
public:
  vtkNew<vtkHexahedralRayCastMapper> Hexahedral;
  vtkNew<vtkHexahedraToTetrahedra> Split;
  vtkNew<vtkTetrahedralRayCastMapper> Tetrahedral;
  vtkNew<vtkHexVolumeScalarReduction> Reduce;
  vtkNew<vtkResampleToImage> Resample;
  vtkNew<vtkRegularGridRayCastMapper> Regular;
  vtkIdType InputCells = 0;
  std::string SupportMessage;
  // Errors and warnings of the preprocessing filters, reported as this mapper's.
  vtkNew<vtkCallbackCommand> Forward;
  std::string FilterError;
  std::string FilterWarning;
  int WarnedFallback = -1; // the method whose fallback was last reported
  // The method and blend mode whose refusal was last reported (reported again only
  // when either changes, or after a frame was drawn).
  bool ReportedBlendMode = false;
  int ReportedBlendMethod = -1;
  int ReportedBlendValue = 0;

  vtkAbstractVolumeMapper* MapperOf(const MethodInfo& m)
  {
    switch (m.Mapper)
    {
      case TETRAHEDRAL:
        return this->Tetrahedral;
      case REGULAR:
        return this->Regular;
      default:
        return this->Hexahedral;
    }
  }

  bool Supports(const MethodInfo& m, vtkRenderWindow* window, vtkVolumeProperty* property)
  {
    switch (m.Mapper)
    {
      case TETRAHEDRAL:
        return this->Supports(this->Tetrahedral.Get(), window, property);
      case REGULAR:
        return this->Supports(this->Regular.Get(), window, property);
      default:
        return this->Supports(this->Hexahedral.Get(), window, property);
    }
  }

  template <typename Mapper>
  bool Supports(Mapper* mapper, vtkRenderWindow* window, vtkVolumeProperty* property)
  {
    if (mapper->IsRenderSupported(window, property))
    {
      return true;
    }
    this->SupportMessage = mapper->GetSupportMessage();
    return false;
  }
};

vtkStandardNewMacro(vtkHexVolumeMapper);

vtkHexVolumeMapper::vtkHexVolumeMapper()
  : Impl(new Internals)
{
  // An observed filter's messages are not printed (vtkErrorMacro): they are this mapper's to report.
  Internals* impl = this->Impl.get();
  impl->Forward->SetClientData(impl);
  impl->Forward->SetCallback([](vtkObject*, unsigned long event, void* client, void* text) {
    auto* self = static_cast<Internals*>(client);
    (event == vtkCommand::ErrorEvent ? self->FilterError : self->FilterWarning) =
      text ? static_cast<const char*>(text) : "";
  });
  impl->Reduce->AddObserver(vtkCommand::ErrorEvent, impl->Forward);
  impl->Reduce->AddObserver(vtkCommand::WarningEvent, impl->Forward);
}

vtkHexVolumeMapper::~vtkHexVolumeMapper() = default;

int vtkHexVolumeMapper::GetNumberOfMethods()
{
  return kNumberOfMethods;
}

const char* vtkHexVolumeMapper::GetMethodName(int method)
{
  const MethodInfo* m = Info(method);
  return m ? m->Name : nullptr;
}

const char* vtkHexVolumeMapper::GetMethodLabel(int method)
{
  const MethodInfo* m = Info(method);
  return m ? m->Label : nullptr;
}

const char* vtkHexVolumeMapper::GetMethodDescription(int method)
{
  const MethodInfo* m = Info(method);
  return m ? m->Description : nullptr;
}

int vtkHexVolumeMapper::GetMethodFromName(const char* name)
{
  for (const MethodInfo& m : kMethods)
  {
    if (name && std::strcmp(name, m.Name) == 0)
    {
      return m.Method;
    }
  }
  return -1;
}

bool vtkHexVolumeMapper::IsBlendModeSupported(int method, int blendMode)
{
  const MethodInfo* m = Info(method);
  return m && SupportsBlendMode(*m, blendMode);
}

const char* vtkHexVolumeMapper::GetBlendModeName(int blendMode)
{
  constexpr int n = static_cast<int>(sizeof(kBlendModeNames) / sizeof(kBlendModeNames[0]));
  return blendMode >= 0 && blendMode < n ? kBlendModeNames[blendMode] : nullptr;
}

int vtkHexVolumeMapper::GetBlendModeFromName(const char* name)
{
  for (int mode = 0; GetBlendModeName(mode); ++mode)
  {
    if (name && std::strcmp(name, GetBlendModeName(mode)) == 0)
    {
      return mode;
    }
  }
  return -1;
}

vtkHexahedralRayCastMapper* vtkHexVolumeMapper::GetHexahedralMapper()
{
  return this->Impl->Hexahedral;
}

vtkTetrahedralRayCastMapper* vtkHexVolumeMapper::GetTetrahedralMapper()
{
  return this->Impl->Tetrahedral;
}

vtkRegularGridRayCastMapper* vtkHexVolumeMapper::GetRegularGridMapper()
{
  return this->Impl->Regular;
}

vtkAbstractVolumeMapper* vtkHexVolumeMapper::GetActiveMapper()
{
  return this->Impl->MapperOf(kMethods[this->Method]);
}

vtkIdType vtkHexVolumeMapper::GetLastNumberOfLostRays()
{
  switch (kMethods[this->Method].Mapper)
  {
    case TETRAHEDRAL:
      return this->Impl->Tetrahedral->GetLastNumberOfLostRays();
    case REGULAR:
      return 0; // a ray through a box cannot lose its way
    default:
      return this->Impl->Hexahedral->GetLastNumberOfLostRays();
  }
}

void vtkHexVolumeMapper::GetUploadCounts(int counts[3])
{
  switch (kMethods[this->Method].Mapper)
  {
    case REGULAR:
      counts[0] = 0;
      counts[1] = this->Impl->Regular->GetScalarUploadCount();
      counts[2] = this->Impl->Regular->GetTransferFunctionUploadCount();
      break;
    default:
    {
      vtkMeshRayCastMapper* m = kMethods[this->Method].Mapper == TETRAHEDRAL
        ? static_cast<vtkMeshRayCastMapper*>(this->Impl->Tetrahedral)
        : static_cast<vtkMeshRayCastMapper*>(this->Impl->Hexahedral);
      counts[0] = m->GetGeometryUploadCount();
      counts[1] = m->GetScalarUploadCount();
      counts[2] = m->GetTransferFunctionUploadCount();
    }
  }
}

double vtkHexVolumeMapper::GetUploadedBytesPerCell()
{
  switch (kMethods[this->Method].Mapper)
  {
    case TETRAHEDRAL:
      return this->Impl->Tetrahedral->GetUploadedBytesPerOriginalCell();
    case REGULAR:
      return static_cast<double>(this->Impl->Regular->GetUploadedBytes()) /
        static_cast<double>(std::max<vtkIdType>(this->Impl->InputCells, 1));
    default:
      return this->Impl->Hexahedral->GetUploadedBytesPerCell();
  }
}

int vtkHexVolumeMapper::IsRenderSupported(vtkRenderWindow* window, vtkVolumeProperty* property)
{
  this->Impl->SupportMessage.clear();
  return this->Impl->Supports(kMethods[this->Method], window, property) ? 1 : 0;
}

const char* vtkHexVolumeMapper::GetSupportMessage()
{
  return this->Impl->SupportMessage.c_str();
}

void vtkHexVolumeMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  const double start = vtkTimerLog::GetUniversalTime();
  Internals& impl = *this->Impl;
  this->LastRenderedMethod = -1;
  auto* grid = vtkUnstructuredGrid::SafeDownCast(this->GetInput());
  if (!grid)
  {
    vtkErrorMacro("vtkHexVolumeMapper needs a vtkUnstructuredGrid input.");
    return;
  }
  impl.InputCells = grid->GetNumberOfCells();

  // The method to draw with: the chosen one, or the first the window can run.
  const MethodInfo* method = &kMethods[this->Method];
  impl.SupportMessage.clear();
  if (!impl.Supports(*method, ren->GetRenderWindow(), vol->GetProperty()))
  {
    const std::string why = impl.SupportMessage;
    method = nullptr;
    for (const MethodInfo& m : kMethods)
    {
      if (impl.Supports(m, ren->GetRenderWindow(), vol->GetProperty()))
      {
        method = &m;
        break;
      }
    }
    if (!method)
    {
      vtkErrorMacro("No HexVolume method can render in this window: " << why);
      return;
    }
    if (impl.WarnedFallback != this->Method)
    {
      vtkWarningMacro("Method '" << kMethods[this->Method].Name << "' cannot render in this window (" << why
                                 << "); rendering with '" << method->Name << "'.");
      impl.WarnedFallback = this->Method;
    }
  }

  // A blend mode the method does not render: nothing drawn, one error per change.
  if (!SupportsBlendMode(*method, this->BlendMode))
  {
    if (!impl.ReportedBlendMode || impl.ReportedBlendMethod != method->Method ||
      impl.ReportedBlendValue != this->BlendMode)
    {
      if (!vtkHexahedralRayCastMapper::IsSupportedBlendMode(this->BlendMode))
      {
        vtkErrorMacro(<< BlendModeText(this->BlendMode)
                      << " is not a blend mode HexVolume renders (composite, maximum, minimum, average, "
                         "additive, isosurface).");
      }
      else
      {
        vtkErrorMacro(<< BlendModeText(this->BlendMode) << " is not supported by method '" << method->Name
                      << "'; use the hexahedral methods (quadrature, adaptive).");
      }
      impl.ReportedBlendMode = true;
      impl.ReportedBlendMethod = method->Method;
      impl.ReportedBlendValue = this->BlendMode;
    }
    this->LastRenderTime = vtkTimerLog::GetUniversalTime() - start;
    return;
  }
  impl.ReportedBlendMode = false;

  vtkAbstractVolumeMapper* active = impl.MapperOf(*method);
  active->SetScalarMode(this->ScalarMode);
  if (this->ArrayAccessMode == VTK_GET_ARRAY_BY_NAME)
  {
    active->SelectScalarArray(this->ArrayName);
  }
  else
  {
    active->SelectScalarArray(this->ArrayId);
  }
  switch (method->Mapper)
  {
    case HEXAHEDRAL:
    {
      vtkHexahedralRayCastMapper* m = impl.Hexahedral;
      m->SetInputData(grid);
      m->SetIntegrationMethod(method->Setting);
      m->SetQuadratureOrder(this->QuadratureOrder);
      m->SetErrorTolerance(this->ErrorTolerance);
      m->SetBlendMode(this->BlendMode);
      m->SetAverageIPScalarRange(this->AverageIPScalarRange);
      m->SetEarlyRayTerminationOpacity(this->EarlyRayTerminationOpacity);
      m->SetImageSampleDistance(this->ImageSampleDistance);
      m->SetMinimumImageSampleDistance(this->MinimumImageSampleDistance);
      m->SetMaximumImageSampleDistance(this->MaximumImageSampleDistance);
      m->SetAutoAdjustSampleDistances(this->AutoAdjustSampleDistances);
      m->SetMaximumBufferSize(this->MaximumBufferSize);
      m->SetScalarComponent(this->ScalarComponent);
      break;
    }
    case TETRAHEDRAL:
    {
      impl.Split->SetInputData(grid);
      impl.Split->SetSplitMode(
        method->Preprocess == SPLIT_5 ? vtkHexahedraToTetrahedra::FIVE : vtkHexahedraToTetrahedra::SIX);
      impl.Split->Update();
      vtkTetrahedralRayCastMapper* m = impl.Tetrahedral;
      m->SetInputData(impl.Split->GetOutput());
      m->SetEarlyRayTerminationOpacity(this->EarlyRayTerminationOpacity);
      m->SetImageSampleDistance(this->ImageSampleDistance);
      m->SetMinimumImageSampleDistance(this->MinimumImageSampleDistance);
      m->SetMaximumImageSampleDistance(this->MaximumImageSampleDistance);
      m->SetAutoAdjustSampleDistances(this->AutoAdjustSampleDistances);
      m->SetMaximumBufferSize(this->MaximumBufferSize);
      m->SetScalarComponent(this->ScalarComponent);
      break;
    }
    case REGULAR:
    {
      // The values the hexahedral methods render, as one named array, resampled as point data.
      vtkHexVolumeScalarReduction* reduce = impl.Reduce;
      reduce->SetInputData(grid);
      reduce->SetScalarMode(this->ScalarMode);
      if (this->ArrayAccessMode == VTK_GET_ARRAY_BY_NAME)
      {
        reduce->SelectScalarArray(this->ArrayName);
      }
      else
      {
        reduce->SelectScalarArray(this->ArrayId);
      }
      reduce->SetScalarComponent(this->ScalarComponent);
      impl.FilterError.clear();
      impl.FilterWarning.clear();
      reduce->Update();
      if (!impl.FilterWarning.empty())
      {
        vtkWarningMacro(<< StripLocation(impl.FilterWarning));
      }
      if (!*reduce->GetOutputArrayName())
      {
        vtkErrorMacro(<< StripLocation(impl.FilterError));
        return;
      }
      impl.Resample->SetInputConnection(reduce->GetOutputPort());
      impl.Resample->SetSamplingDimensions(this->SampleDimensions);
      impl.Resample->Update();
      vtkRegularGridRayCastMapper* m = impl.Regular;
      m->SetInputData(impl.Resample->GetOutput());
      m->SetClassification(method->Setting);
      const double* spacing = impl.Resample->GetOutput()->GetSpacing();
      const double h = std::min(spacing[0], std::min(spacing[1], spacing[2]));
      const double preferred = method->Setting == vtkRegularGridRayCastMapper::POST ? 0.5 * h : h;
      m->SetSampleDistance(this->SampleDistance > 0.0 ? this->SampleDistance : preferred);
      m->SetEarlyRayTerminationOpacity(this->EarlyRayTerminationOpacity);
      m->SetScalarComponent(-1);
      m->SetScalarModeToUsePointFieldData();
      m->SelectScalarArray(reduce->GetOutputArrayName());
      break;
    }
  }
  active->Render(ren, vol);
  this->LastRenderedMethod = method->Method;
  this->LastRenderTime = vtkTimerLog::GetUniversalTime() - start;
}

void vtkHexVolumeMapper::ReleaseGraphicsResources(vtkWindow* window)
{
  this->Impl->Hexahedral->ReleaseGraphicsResources(window);
  this->Impl->Tetrahedral->ReleaseGraphicsResources(window);
  this->Impl->Regular->ReleaseGraphicsResources(window);
}

void vtkHexVolumeMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Method: " << kMethods[this->Method].Name << "\n";
  os << indent << "QuadratureOrder: " << this->QuadratureOrder << "\n";
  os << indent << "ErrorTolerance: " << this->ErrorTolerance << "\n";
  // BlendMode: the superclass's "Blend Mode".
  os << indent << "AverageIPScalarRange: " << this->AverageIPScalarRange[0] << " " << this->AverageIPScalarRange[1]
     << "\n";
  os << indent << "SampleDimensions: " << this->SampleDimensions[0] << " " << this->SampleDimensions[1] << " "
     << this->SampleDimensions[2] << "\n";
  os << indent << "SampleDistance: " << this->SampleDistance << "\n";
  os << indent << "EarlyRayTerminationOpacity: " << this->EarlyRayTerminationOpacity << "\n";
  os << indent << "MaximumBufferSize: " << this->MaximumBufferSize << "\n";
  os << indent << "ScalarComponent: " << this->ScalarComponent << "\n";
  os << indent << "ImageSampleDistance: " << this->ImageSampleDistance << "\n";
  os << indent << "MinimumImageSampleDistance: " << this->MinimumImageSampleDistance << "\n";
  os << indent << "MaximumImageSampleDistance: " << this->MaximumImageSampleDistance << "\n";
  os << indent << "AutoAdjustSampleDistances: " << this->AutoAdjustSampleDistances << "\n";
}

int vtkHexVolumeMapper::GetLastImageSampleDistance()
{
  auto* mesh = vtkMeshRayCastMapper::SafeDownCast(this->GetActiveMapper());
  return mesh ? mesh->GetLastImageSampleDistance() : 1;
}
