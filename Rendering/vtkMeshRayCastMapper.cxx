#include "vtkMeshRayCastMapper.h"

#include "vtkCellArray.h"
#include "vtkDataArray.h"
#include "vtkHexVolumeRayCastPasses.h"
#include "vtkLinearizedTransferFunction.h"
#include "vtkNew.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkPartialPreIntegrationTable.h"
#include "vtkPoints.h"
#include "vtkRenderer.h"
#include "vtkShaderProgram.h"
#include "vtkTimerLog.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeMapper.h" // For the blend modes
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>

using Passes = vtkHexVolumeRayCastPasses;

class vtkMeshRayCastMapper::Internals
{
public:
  explicit Internals(vtkMeshRayCastMapper* self)
    : GL([self](vtkWindow* window) { self->ReleaseGraphicsResources(window); })
  {
  }

  vtkNew<vtkLinearizedTransferFunction> TransferFunction;
  vtkPartialPreIntegrationTable* Psi = vtkPartialPreIntegrationTable::GetDefault();
  Passes GL;
  Passes::Shaders Shaders;
  std::string SupportMessage;

  // What the uploaded data was made from.
  vtkUnstructuredGrid* Grid = nullptr;
  vtkMTimeType GeometryTime = 0;
  vtkIdType GeometryCap = 0; // MaximumBufferSize the geometry was checked against
  bool GeometryTextures = true; // UseBufferTextures the geometry was uploaded with
  vtkDataArray* Array = nullptr;
  vtkMTimeType ArrayTime = 0;
  int Association = -1;
  int Component = -2;
  vtkVolumeProperty* Property = nullptr;
  vtkMTimeType PropertyTime = 0;
  vtkMTimeType TransferFunctionUploadTime = 0;
  double ScalarOrigin = 0.0;
  double ScalarScale = 1.0;
  bool GeometryValid = false;
  bool ScalarsValid = false;
  bool PsiUploaded = false;
  bool TablesValid = false;
  // Estimated seconds of a frame at image sample distance 1, from the last measured
  // frame (its passes' time times its distance squared: the resolve, which dominates,
  // scales with the number of rays); 0 until one is measured.
  double FullResolutionCost = 0.0;
  // The blend mode last refused with an error (not again until it changes).
  bool BlendModeRefused = false;
  int RefusedBlendMode = 0;
  bool ShadeWarned = false; // the property's Shade on (this class does not shade), said once

  // Everything goes up again (a new context, or the old one released).
  void Invalidate()
  {
    this->GeometryValid = this->ScalarsValid = this->PsiUploaded = this->TablesValid = false;
    this->TransferFunctionUploadTime = 0;
  }
};

vtkMeshRayCastMapper::vtkMeshRayCastMapper()
  : Base(new Internals(this))
{
}

vtkMeshRayCastMapper::~vtkMeshRayCastMapper()
{
  this->Base->GL.ReleaseContext();
}

void vtkMeshRayCastMapper::SetShaderSources(const std::string& boundaryVS, const std::string& boundaryGS,
  const std::string& boundaryFS, const std::string& resolveVS, const std::string& resolveFS,
  const std::string& resolveCS)
{
  this->Base->Shaders = Passes::Shaders{ boundaryVS, boundaryGS, boundaryFS, resolveVS, resolveFS, resolveCS };
}

vtkHexVolumeRayCastPasses& vtkMeshRayCastMapper::GetPasses()
{
  return this->Base->GL;
}

vtkLinearizedTransferFunction* vtkMeshRayCastMapper::GetTransferFunction()
{
  return this->Base->TransferFunction;
}

int vtkMeshRayCastMapper::GetNumberOfShaderVariants() const
{
  return this->Base->GL.GetNumberOfPrograms();
}

int vtkMeshRayCastMapper::IsRenderSupported(vtkRenderWindow* window, vtkVolumeProperty*)
{
  this->Base->SupportMessage.clear();
  return this->Base->GL.CheckSupport(window, this->Base->SupportMessage) ? 1 : 0;
}

const char* vtkMeshRayCastMapper::GetSupportMessage() const
{
  return this->Base->SupportMessage.c_str();
}

double vtkMeshRayCastMapper::GetUploadedBytesPerCell() const
{
  return this->NumberOfCells > 0 ? double(this->UploadedBytes) / double(this->NumberOfCells) : 0.0;
}

bool vtkMeshRayCastMapper::UploadMeshArray(
  int array, const char* name, const void* data, size_t records, size_t recordBytes, bool inResolve, bool inBoundary)
{
  std::string error;
  const Passes::Stages stages{ !this->Base->Shaders.ResolveCS.empty(), !this->Base->Shaders.BoundaryGS.empty() };
  if (this->Base->GL.UploadMeshArray(
        array, name, data, records, recordBytes, inResolve, inBoundary, this->MaximumBufferSize, stages, error))
  {
    return true;
  }
  this->LastMeshRefused = true;
  vtkErrorMacro(<< error);
  return false;
}

std::string vtkMeshRayCastMapper::MeshArrayDefinitions(int array, const char* name) const
{
  return this->Base->GL.MeshArrayDefinitions(array, name);
}

unsigned long vtkMeshRayCastMapper::GetMeshLayoutVersion() const
{
  return this->Base->GL.GetMeshLayoutVersion();
}

void vtkMeshRayCastMapper::SetScalarRange(double lo, double hi)
{
  Internals& b = *this->Base;
  const double origin = lo <= hi ? lo : 0.0;
  const double scale = hi > lo ? 1.0 / (hi - lo) : 1.0;
  if (origin != b.ScalarOrigin || scale != b.ScalarScale)
  {
    b.ScalarOrigin = origin;
    b.ScalarScale = scale;
    b.TransferFunctionUploadTime = 0; // the nodes follow the scalars
  }
}

float vtkMeshRayCastMapper::MapScalar(double s) const
{
  return static_cast<float>((s - this->Base->ScalarOrigin) * this->Base->ScalarScale);
}

double vtkMeshRayCastMapper::GetScalarOrigin() const
{
  return this->Base->ScalarOrigin;
}

double vtkMeshRayCastMapper::GetScalarScale() const
{
  return this->Base->ScalarScale;
}

void vtkMeshRayCastMapper::UploadTables(vtkLinearizedTransferFunction*) {}

void vtkMeshRayCastMapper::InvalidateTables()
{
  this->Base->TablesValid = false;
}

void vtkMeshRayCastMapper::ReleaseGraphicsResources(vtkWindow* window)
{
  Internals& b = *this->Base;
  if (b.GL.ReleaseRequested(window))
  {
    b.GL.Release();
    b.Invalidate();
  }
}

// Context, input, and every upload the frame needs; false when nothing is drawn.
bool vtkMeshRayCastMapper::PrepareBlendMode(vtkRenderer*, vtkVolume* vol)
{
  // Unshaded only: said once per time shading is turned on, then drawn unshaded.
  const bool shade = vol->GetProperty()->GetShade(0) != 0;
  if (shade && !this->Base->ShadeWarned)
  {
    vtkWarningMacro("Shading is not supported by " << this->GetClassName()
                                                   << ": drawn unshaded (the hexahedral methods shade).");
  }
  this->Base->ShadeWarned = shade;
  return true;
}

bool vtkMeshRayCastMapper::PrepareFrame(vtkRenderer* ren, vtkVolume* vol)
{
  Internals& b = *this->Base;
  std::string error;
  if (!b.GL.SetContext(ren, error))
  {
    b.Invalidate();
    vtkErrorMacro(<< error);
    return false;
  }
  if (!b.GL.HasMeshArrays())
  {
    b.Invalidate();
  }
  auto* grid = vtkUnstructuredGrid::SafeDownCast(this->GetInput());
  vtkVolumeProperty* property = vol->GetProperty();
  if (!grid || grid->GetNumberOfCells() == 0 || !grid->GetPoints())
  {
    vtkErrorMacro("No input, or an empty one: " << this->GetClassName() << " needs a vtkUnstructuredGrid with cells.");
    return false;
  }
  if (!property)
  {
    vtkErrorMacro("The volume has no property.");
    return false;
  }
  if (!this->PrepareBlendMode(ren, vol))
  {
    return false;
  }

  // 1. Geometry: only when the input's points or cells changed.
  const vtkMTimeType geometryTime =
    std::max(grid->GetPoints()->GetMTime(), grid->GetCells() ? grid->GetCells()->GetMTime() : 0);
  const bool textures = this->UseBufferTextures != 0;
  if (!b.GeometryValid || b.Grid != grid || b.GeometryTime != geometryTime || b.GeometryCap != this->MaximumBufferSize ||
    b.GeometryTextures != textures)
  {
    b.GeometryValid = b.ScalarsValid = false;
    b.GL.SetUseBufferTextures(textures);
    b.Grid = nullptr;
    this->LastMeshRefused = false;
    if (!this->UploadGeometry(grid))
    {
      return false;
    }
    b.Grid = grid;
    b.GeometryTime = geometryTime;
    b.GeometryCap = this->MaximumBufferSize;
    b.GeometryTextures = textures;
    b.GeometryValid = true;
    ++this->GeometryUploadCount;
  }

  // 2. Scalars: only when the selected array (or its content, or the component) changed.
  int cellFlag = 0;
  vtkDataArray* array = vtkAbstractMapper::GetScalars(
    grid, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
  if (!array)
  {
    vtkErrorMacro(<< Passes::NoScalarsMessage(this->ArrayAccessMode, this->ArrayName));
    return false;
  }
  const int association =
    cellFlag == 1 ? vtkDataObject::FIELD_ASSOCIATION_CELLS : vtkDataObject::FIELD_ASSOCIATION_POINTS;
  if (!b.ScalarsValid || b.Array != array || b.ArrayTime != array->GetMTime() || b.Association != association ||
    b.Component != this->ScalarComponent)
  {
    b.ScalarsValid = false;
    this->LastMeshRefused = false;
    if (this->ScalarComponent >= array->GetNumberOfComponents())
    {
      vtkErrorMacro("Component " << this->ScalarComponent << " of a " << array->GetNumberOfComponents()
                                 << "-component array.");
      return false;
    }
    if (!this->UploadScalars(array, association))
    {
      return false;
    }
    b.Array = array;
    b.ArrayTime = array->GetMTime();
    b.Association = association;
    b.Component = this->ScalarComponent;
    b.ScalarsValid = true;
    b.TablesValid = false; // the tables made from the scalars and the function
    ++this->ScalarUploadCount;
  }
  this->UploadedBytes = static_cast<vtkIdType>(b.GL.GetMeshBytes());
  this->NumberOfStorageBlocks = b.GL.GetNumberOfMeshBlocks();
  this->LargestStorageBlock = static_cast<vtkIdType>(b.GL.GetLargestMeshBlock());

  // 3. Transfer function: rebuilt when the property changed, uploaded when the table did.
  if (b.Property != property || b.PropertyTime != property->GetMTime())
  {
    if (!b.TransferFunction->Build(property, 0))
    {
      return false;
    }
    b.Property = property;
    b.PropertyTime = property->GetMTime();
  }
  if (b.TransferFunctionUploadTime < b.TransferFunction->GetMTime())
  {
    const std::vector<float> nodes = b.TransferFunction->GetShaderTable(b.ScalarOrigin, b.ScalarScale);
    b.GL.Upload(Passes::TransferFunctionBinding, nodes.data(), nodes.size() * sizeof(float));
    b.TransferFunctionUploadTime = b.TransferFunction->GetMTime();
    b.TablesValid = false;
    ++this->TransferFunctionUploadCount;
  }
  if (!b.TablesValid)
  {
    this->UploadTables(b.TransferFunction);
    b.TablesValid = true;
  }
  if (!b.PsiUploaded)
  {
    const size_t n = static_cast<size_t>(b.Psi->GetSize());
    b.GL.Upload(Passes::PsiBinding, b.Psi->GetTable(), n * n * sizeof(float));
    b.PsiUploaded = true;
    ++this->PsiTableUploadCount;
  }
  return true;
}

void vtkMeshRayCastMapper::ReportCounters(double start)
{
  const auto& counters = this->Base->GL.GetCounters();
  this->LastNumberOfCrossings = counters[Passes::Crossings];
  this->LastNumberOfLostRays = counters[Passes::LostRays];
  this->LastNumberOfTruncatedPixels = counters[Passes::TruncatedPixels];
  this->LastNumberOfStepLimitHits = counters[Passes::StepLimitHits];
  this->LastNumberOfRescuedSteps = counters[Passes::RescuedSteps];
  this->LastNumberOfCellSegments = counters[Passes::CellSegments];
  this->LastNumberOfIntegratedPieces = counters[Passes::IntegratedPieces];
  this->LastNumberOfPatchTests = counters[Passes::PatchTests];
  this->LastNumberOfTransferFunctionReads = counters[Passes::TransferFunctionReads];
  this->LastNumberOfPsiTableReads = counters[Passes::PsiTableReads];
  this->LastNumberOfMappedPoints = counters[Passes::MappedPoints];
  this->LastNumberOfCoveredPixels = counters[Passes::CoveredPixels];
  this->LastNumberOfDispatches = this->Base->GL.GetNumberOfDispatches();
  this->LastNumberOfDeferredRays = counters[Passes::DeferredRays];
  this->LastNumberOfBands = this->Base->GL.GetNumberOfBands();
  this->LastBoundaryPassTime = this->Base->GL.GetPassTime(Passes::BoundaryPass);
  this->LastResolvePassTime = this->Base->GL.GetPassTime(Passes::ResolvePass);
  this->LastCompositePassTime = this->Base->GL.GetPassTime(Passes::CompositePass);
  this->LastRenderTime = vtkTimerLog::GetUniversalTime() - start;
}

// The distance of this frame. With auto-adjustment, the smallest whole distance s
// whose estimated cost (full-resolution cost / s^2) fits the volume's allotted time,
// as VTK's mappers scale theirs by the square root of measured over allotted time;
// a still frame's allotment (VTK's still update rate gives thousands of seconds)
// exceeds the cost, and gets the minimum.
int vtkMeshRayCastMapper::ChooseImageSampleDistance(vtkVolume* vol) const
{
  if (this->Base->Shaders.ResolveCS.empty())
  {
    return 1; // a fragment resolve: one ray per pixel
  }
  if (!this->AutoAdjustSampleDistances)
  {
    return this->ImageSampleDistance;
  }
  const int lo = this->MinimumImageSampleDistance;
  const int hi = std::max(lo, this->MaximumImageSampleDistance);
  const double allotted = vol->GetAllocatedRenderTime();
  const double cost = this->Base->FullResolutionCost;
  if (allotted <= 0.0 || cost <= allotted)
  {
    return lo;
  }
  const double s = std::ceil(std::sqrt(cost / allotted));
  return static_cast<int>(std::min<double>(std::max<double>(s, lo), hi));
}

bool vtkMeshRayCastMapper::RendersBlendMode(int mode, std::string& why) const
{
  if (mode == vtkVolumeMapper::COMPOSITE_BLEND)
  {
    return true;
  }
  why = "Blend mode " + std::to_string(mode) + " is not supported by " + this->GetClassName() +
    ", which renders composite only; nothing is drawn (vtkHexahedralRayCastMapper, or vtkHexVolumeMapper's "
    "hexahedral methods, render the others).";
  return false;
}

void vtkMeshRayCastMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  const double start = vtkTimerLog::GetUniversalTime();
  Internals& b = *this->Base;
  std::string why;
  if (!this->RendersBlendMode(this->BlendMode, why))
  {
    if (!b.BlendModeRefused || b.RefusedBlendMode != this->BlendMode)
    {
      vtkErrorMacro(<< why);
      b.BlendModeRefused = true;
      b.RefusedBlendMode = this->BlendMode;
    }
    b.GL.ClearCounters(); // nothing drawn, and the counters say so
    this->ReportCounters(start);
    return;
  }
  b.BlendModeRefused = false;
  if (!this->PrepareFrame(ren, vol))
  {
    return;
  }
  if (b.TransferFunction->IsTransparent() && this->BlendModeNeedsOpacity())
  {
    b.GL.ClearCounters(); // nothing to draw, and the counters say so
    this->ReportCounters(start);
    return;
  }

  // The camera in double, relative to the mesh centre; the settings every mesh shares.
  Passes::Camera camera(ren, vol, this->GetMeshCenter());
  const int numberOfNodes = b.TransferFunction->GetNumberOfNodes();
  const int psiSize = b.Psi->GetSize();
  const int maxSteps = static_cast<int>(std::min<vtkIdType>(8 * this->NumberOfCells + 64, 1 << 24));
  const float minimumTransmittance = static_cast<float>(1.0 - this->EarlyRayTerminationOpacity);
  auto setUniforms = [&](vtkShaderProgram* program) {
    camera.SetUniforms(program);
    program->SetUniformi("NumberOfNodes", numberOfNodes);
    program->SetUniformi("PsiTableSize", psiSize);
    program->SetUniformi("MaxSteps", maxSteps);
    program->SetUniformf("MinimumTransmittance", minimumTransmittance);
    program->SetUniformf("CrossingTolerance", 2e-6f);
    this->SetShaderParameters(program);
  };
  std::string error;
  static const std::string common = Passes::CommonDefinitions();
  // The profile variant is a program of its own (another definitions string): the
  // ordinary one compiles no counting code.
  b.GL.SetProfile(this->Profile);
  const std::string profile = this->Profile ? Passes::Define("HV_PROFILE", 1) : std::string();
  const int spacing = this->ChooseImageSampleDistance(vol);
  b.GL.SetSampleSpacing(spacing);
  b.GL.SetRayStateCap(this->MaximumRayStateBufferSize);
  this->LastImageSampleDistance = spacing;
  const int programs = b.GL.GetNumberOfPrograms();
  const double passesStart = vtkTimerLog::GetUniversalTime();
  const std::string definitions = common + this->GetShaderDefinitions() + profile;
  const std::string first = this->GetFirstDispatchDefinitions();
  b.GL.SetFirstDispatchDefinitions(first.empty() ? first : common + first + profile);
  if (!b.GL.Render(ren, b.Shaders, definitions, this->GetBoundaryMode(), this->GetNumberOfBoundaryVertices(),
        this->UseDepthBuffer, setUniforms, error))
  {
    vtkErrorMacro(<< error);
    return;
  }
  // The passes' time (the counters read back at their end wait for the GPU), not
  // the uploads'; a frame that compiled a shader variant is no measure of a frame.
  if (b.GL.GetNumberOfPrograms() == programs)
  {
    b.FullResolutionCost = (vtkTimerLog::GetUniversalTime() - passesStart) * spacing * spacing;
  }
  this->ReportCounters(start);
}

void vtkMeshRayCastMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "EarlyRayTerminationOpacity: " << this->EarlyRayTerminationOpacity << "\n";
  os << indent << "MaximumBufferSize: " << this->MaximumBufferSize << "\n";
  os << indent << "MaximumRayStateBufferSize: " << this->MaximumRayStateBufferSize << "\n";
  os << indent << "UseBufferTextures: " << this->UseBufferTextures << "\n";
  os << indent << "UseDepthBuffer: " << this->UseDepthBuffer << "\n";
  os << indent << "ScalarComponent: " << this->ScalarComponent << "\n";
  os << indent << "Profile: " << this->Profile << "\n";
  os << indent << "ImageSampleDistance: " << this->ImageSampleDistance << "\n";
  os << indent << "MinimumImageSampleDistance: " << this->MinimumImageSampleDistance << "\n";
  os << indent << "MaximumImageSampleDistance: " << this->MaximumImageSampleDistance << "\n";
  os << indent << "AutoAdjustSampleDistances: " << this->AutoAdjustSampleDistances << "\n";
  os << indent << "LastImageSampleDistance: " << this->LastImageSampleDistance << "\n";
  os << indent << "NumberOfCells: " << this->NumberOfCells << "\n";
  os << indent << "UploadedBytes: " << this->UploadedBytes << " (" << this->GetUploadedBytesPerCell()
     << " per cell)\n";
  os << indent << "NumberOfStorageBlocks: " << this->NumberOfStorageBlocks << " (largest "
     << this->LargestStorageBlock << " bytes)\n";
  os << indent << "LastMeshRefused: " << this->LastMeshRefused << "\n";
  os << indent << "GeometryUploadCount: " << this->GeometryUploadCount << "\n";
  os << indent << "ScalarUploadCount: " << this->ScalarUploadCount << "\n";
  os << indent << "TransferFunctionUploadCount: " << this->TransferFunctionUploadCount << "\n";
  os << indent << "PsiTableUploadCount: " << this->PsiTableUploadCount << "\n";
  if (this->Profile)
  {
    os << indent << "LastBoundaryPassTime: " << this->LastBoundaryPassTime << "\n";
    os << indent << "LastResolvePassTime: " << this->LastResolvePassTime << "\n";
    os << indent << "LastCompositePassTime: " << this->LastCompositePassTime << "\n";
    os << indent << "LastNumberOfIntegratedPieces: " << this->LastNumberOfIntegratedPieces << "\n";
    os << indent << "LastNumberOfPatchTests: " << this->LastNumberOfPatchTests << "\n";
    os << indent << "LastNumberOfTransferFunctionReads: " << this->LastNumberOfTransferFunctionReads << "\n";
    os << indent << "LastNumberOfPsiTableReads: " << this->LastNumberOfPsiTableReads << "\n";
    os << indent << "LastNumberOfMappedPoints: " << this->LastNumberOfMappedPoints << "\n";
    os << indent << "LastNumberOfCoveredPixels: " << this->LastNumberOfCoveredPixels << "\n";
  }
  os << indent << "LastNumberOfDispatches: " << this->LastNumberOfDispatches << "\n";
  os << indent << "LastNumberOfDeferredRays: " << this->LastNumberOfDeferredRays << "\n";
}
