#include "vtkRegularGridRayCastMapper.h"

#include "vtkDataArray.h"
#include "vtkHexVolumeMapper.h" // For the blend modes' names
#include "vtkHexVolumeRayCastPasses.h"
#include "vtkHexahedralRayCastResolveVS.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkLinearizedTransferFunction.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkPartialPreIntegrationTable.h"
#include "vtkPointData.h"
#include "vtkPreIntegrationTable3D.h"
#include "vtkRegularGridRayCastFS.h"
#include "vtkRenderer.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"
#include "vtkTimerLog.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtk_glew.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace
{
using Passes = vtkHexVolumeRayCastPasses;
// The interval index is this mapper's table built from the transfer function.
constexpr int TransferFunctionBinding = Passes::TransferFunctionBinding;
constexpr int PsiBinding = Passes::PsiBinding;
constexpr int IntervalIndexBinding = Passes::TableBinding;

// The texel of a point outside the mesh. Its weight in a trilinear sample is a product
// of three filter weights, each 0 or at least about 3e-8 (a float texture coordinate's
// resolution; hardware with 8-bit weights: 1/256), so a positive share is below -1e13
// while the inside part is within [0, 1]; eight times it is still a finite float, so
// the filter cannot overflow.
constexpr float kOutsideTexel = -1e36f;

// Bins of the normalised scalar range [0, 1] in the index that finds a sample's
// transfer-function interval (a power of two: s * bins is exact in float).
constexpr int kIntervalIndexSize = 4096;

// For bin b, the interval of the nodes (in the shader's float scalars, 5 floats a node)
// that contains b / bins: upper_bound - 1, as the shader's binary search would find.
// Every s in the bin lies at or after it, so a forward scan from there ends at the
// interval of s itself.
std::vector<int> IntervalIndex(const std::vector<float>& nodes)
{
  std::vector<float> scalars(nodes.size() / 5);
  for (size_t i = 0; i < scalars.size(); ++i)
  {
    scalars[i] = nodes[5 * i];
  }
  std::vector<int> index(kIntervalIndexSize);
  for (int b = 0; b < kIntervalIndexSize; ++b)
  {
    const float s = static_cast<float>(b) / static_cast<float>(kIntervalIndexSize);
    index[b] = static_cast<int>(std::upper_bound(scalars.begin(), scalars.end(), s) - scalars.begin()) - 1;
  }
  return index;
}

std::string ExpandShader(const char* source)
{
  return vtkHexVolumeRayCastPasses::ExpandShader(source);
}
}

class vtkRegularGridRayCastMapper::Internals
{
public:
  explicit Internals(vtkRegularGridRayCastMapper* self)
    : Passes([self](vtkWindow* window) { self->ReleaseGraphicsResources(window); })
  {
  }

  vtkNew<vtkLinearizedTransferFunction> TransferFunction;
  vtkPartialPreIntegrationTable* Psi = vtkPartialPreIntegrationTable::GetDefault();
  vtkNew<vtkPreIntegrationTable3D> Table;
  vtkHexVolumeRayCastPasses Passes;
  vtkHexVolumeRayCastPasses::Shaders Shaders{ "", "", "", ExpandShader(vtkHexahedralRayCastResolveVS),
    ExpandShader(vtkRegularGridRayCastFS), "" };
  // The grid and the 3D table as 3D textures, sampled with the hardware's trilinear filter.
  vtkSmartPointer<vtkTextureObject> GridTexture;
  vtkSmartPointer<vtkTextureObject> TableTexture;
  vtkImageData* Image = nullptr;
  vtkDataArray* Array = nullptr;
  vtkMTimeType ArrayTime = 0;
  vtkMTimeType MaskTime = 0;
  int Component = -1;
  double ScalarRange[2] = { 0, 1 };
  // The grid and the nodes reach the GPU as (s - ScalarOrigin) * ScalarScale.
  double ScalarOrigin = 0.0;
  double ScalarScale = 1.0;
  vtkVolumeProperty* Property = nullptr;
  vtkMTimeType PropertyTime = 0;
  vtkMTimeType TransferFunctionUploadTime = 0;
  vtkMTimeType TableUploadTime = 0;
  double TableLength = -1.0;
  bool ScalarsValid = false;
  std::string SupportMessage;
  // The blend mode last refused with an error (not again until it changes).
  bool BlendModeRefused = false;
  int RefusedBlendMode = 0;
  bool ShadeWarned = false; // the property's Shade on, said once

  void Invalidate()
  {
    this->ScalarsValid = false;
    this->TransferFunctionUploadTime = 0;
    this->TableUploadTime = 0;
  }

  // New texture objects for the passes' context (the old ones free their names in
  // their own context); nothing is allocated until the first upload.
  void ResetTextures()
  {
    for (vtkSmartPointer<vtkTextureObject>* texture : { &this->GridTexture, &this->TableTexture })
    {
      *texture = vtkSmartPointer<vtkTextureObject>::New();
      (*texture)->SetContext(this->Passes.GetContext());
      (*texture)->SetWrapS(vtkTextureObject::ClampToEdge);
      (*texture)->SetWrapT(vtkTextureObject::ClampToEdge);
      (*texture)->SetWrapR(vtkTextureObject::ClampToEdge);
      (*texture)->SetMinificationFilter(vtkTextureObject::Linear);
      (*texture)->SetMagnificationFilter(vtkTextureObject::Linear);
    }
  }

  void ReleaseTextures(vtkWindow* window)
  {
    for (vtkTextureObject* texture : { this->GridTexture.Get(), this->TableTexture.Get() })
    {
      if (texture)
      {
        texture->ReleaseGraphicsResources(window);
      }
    }
    this->GridTexture = nullptr;
    this->TableTexture = nullptr;
  }
};

vtkStandardNewMacro(vtkRegularGridRayCastMapper);

vtkRegularGridRayCastMapper::vtkRegularGridRayCastMapper()
  : Impl(new Internals(this))
{
  this->Impl->Table->SetLengthResolution(16);
}

vtkRegularGridRayCastMapper::~vtkRegularGridRayCastMapper()
{
  this->Impl->Passes.ReleaseContext();
}

vtkPreIntegrationTable3D* vtkRegularGridRayCastMapper::GetPreIntegrationTable()
{
  return this->Impl->Table;
}

int vtkRegularGridRayCastMapper::IsRenderSupported(vtkRenderWindow* window, vtkVolumeProperty*)
{
  this->Impl->SupportMessage.clear();
  return this->Impl->Passes.CheckSupport(window, this->Impl->SupportMessage) ? 1 : 0;
}

const char* vtkRegularGridRayCastMapper::GetSupportMessage() const
{
  return this->Impl->SupportMessage.c_str();
}

int vtkRegularGridRayCastMapper::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  return 1;
}

void vtkRegularGridRayCastMapper::ReleaseGraphicsResources(vtkWindow* window)
{
  vtkHexVolumeRayCastPasses& passes = this->Impl->Passes;
  if (passes.ReleaseRequested(window))
  {
    this->Impl->ReleaseTextures(passes.GetContext());
    passes.Release();
    this->Impl->Invalidate();
  }
}

void vtkRegularGridRayCastMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  const double start = vtkTimerLog::GetUniversalTime();
  Internals& impl = *this->Impl;
  // Composite only: the ray march has no other blend mode (the hexahedral mapper has them).
  if (this->BlendMode != COMPOSITE_BLEND)
  {
    if (!impl.BlendModeRefused || impl.RefusedBlendMode != this->BlendMode)
    {
      const char* name = vtkHexVolumeMapper::GetBlendModeName(this->BlendMode);
      vtkErrorMacro("Blend mode " << (name ? "'" + std::string(name) + "' (" : std::string()) << this->BlendMode
                                  << (name ? ")" : "")
                                  << " is not supported by vtkRegularGridRayCastMapper, which renders composite "
                                     "only; use vtkHexahedralRayCastMapper (vtkHexVolumeMapper's hexahedral "
                                     "methods).");
      impl.BlendModeRefused = true;
      impl.RefusedBlendMode = this->BlendMode;
    }
    this->LastRenderTime = vtkTimerLog::GetUniversalTime() - start;
    return;
  }
  impl.BlendModeRefused = false;
  // Unshaded only: said once per time shading is turned on, then drawn unshaded.
  const bool shade = vol->GetProperty() && vol->GetProperty()->GetShade(0) != 0;
  if (shade && !impl.ShadeWarned)
  {
    vtkWarningMacro("Shading is not supported by vtkRegularGridRayCastMapper: drawn unshaded (the hexahedral "
                    "methods shade).");
  }
  impl.ShadeWarned = shade;
  std::string error;
  if (!impl.Passes.SetContext(ren, error))
  {
    impl.Invalidate();
    vtkErrorMacro(<< error);
    return;
  }
  if (!impl.GridTexture || impl.GridTexture->GetContext() != impl.Passes.GetContext())
  {
    impl.ResetTextures();
    impl.Invalidate();
  }
  if (!impl.Passes.HasBuffer(TransferFunctionBinding))
  {
    impl.Invalidate();
  }
  auto* image = vtkImageData::SafeDownCast(this->GetInput());
  vtkVolumeProperty* property = vol->GetProperty();
  int dims[3] = { 0, 0, 0 };
  if (image)
  {
    image->GetDimensions(dims);
  }
  if (!image || dims[0] < 2 || dims[1] < 2 || dims[2] < 2)
  {
    vtkErrorMacro("The input must be a vtkImageData of at least 2 x 2 x 2 points.");
    return;
  }
  if (!property)
  {
    vtkErrorMacro("The volume has no property.");
    return;
  }
  int cellFlag = 0;
  vtkDataArray* array = vtkAbstractMapper::GetScalars(
    image, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
  if (!array || cellFlag != 0)
  {
    vtkErrorMacro("The input needs point scalars.");
    return;
  }

  // 1. The grid: scalars relative to the data range and the inside flag of
  // vtkResampleToImage (its vtkValidPointMask); non-finite scalars count as outside.
  vtkDataArray* mask = image->GetPointData()->GetArray("vtkValidPointMask");
  const vtkMTimeType maskTime = mask ? mask->GetMTime() : 0;
  if (!impl.ScalarsValid || impl.Image != image || impl.Array != array || impl.ArrayTime != array->GetMTime() ||
    impl.MaskTime != maskTime || impl.Component != this->ScalarComponent)
  {
    const int components = array->GetNumberOfComponents();
    if (this->ScalarComponent >= components)
    {
      vtkErrorMacro("ScalarComponent " << this->ScalarComponent << " of an array with " << components
                                       << " components.");
      return;
    }
    GLint maxSize = 0;
    glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &maxSize);
    if (maxSize > 0 && std::max(dims[0], std::max(dims[1], dims[2])) > maxSize)
    {
      vtkErrorMacro("The grid has " << dims[0] << " x " << dims[1] << " x " << dims[2]
                                    << " points; this OpenGL allows 3D textures of at most " << maxSize
                                    << " a side.");
      return;
    }
    const vtkIdType n = array->GetNumberOfTuples();
    std::vector<double> values(static_cast<size_t>(n));
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (vtkIdType i = 0; i < n; ++i)
    {
      double v = 0.0;
      if (components == 1 || this->ScalarComponent >= 0)
      {
        v = array->GetComponent(i, std::max(this->ScalarComponent, 0));
      }
      else
      {
        for (int c = 0; c < components; ++c)
        {
          v += array->GetComponent(i, c) * array->GetComponent(i, c);
        }
        v = std::sqrt(v);
      }
      if ((mask && mask->GetComponent(i, 0) == 0) || !std::isfinite(v))
      {
        v = std::numeric_limits<double>::quiet_NaN();
      }
      values[i] = v;
      if (std::isfinite(v))
      {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
    // In double, so that a narrow range far from zero (width 1e-6 at 1) keeps its
    // resolution in the texture; the nodes follow. A constant field gets a range
    // wide enough to be one at its magnitude (the table needs a non-empty one).
    const double origin = lo <= hi ? lo : 0.0;
    double width = lo < hi ? hi - lo : 0.0;
    if (!std::isfinite(1.0 / width))
    {
      width = std::max(1.0, std::abs(origin));
    }
    const double scale = 1.0 / width;
    impl.ScalarRange[0] = origin;
    impl.ScalarRange[1] = origin + width;
    if (origin != impl.ScalarOrigin || scale != impl.ScalarScale)
    {
      impl.ScalarOrigin = origin;
      impl.ScalarScale = scale;
      impl.TransferFunctionUploadTime = 0;
    }
    // Outside points hold kOutsideTexel: any positive filter weight on one drives the
    // filtered value far below the [0, 1] of inside samples, so a sample touching the
    // outside is recognised without a second channel or fetch.
    std::vector<float> texels(static_cast<size_t>(n));
    for (vtkIdType i = 0; i < n; ++i)
    {
      texels[i] = std::isfinite(values[i])
        ? static_cast<float>(std::min(std::max((values[i] - origin) * scale, 0.0), 1.0))
        : kOutsideTexel;
    }
    vtkTextureObject* texture = impl.GridTexture;
    texture->SetInternalFormat(GL_R32F);
    texture->SetFormat(GL_RED);
    texture->SetDataType(GL_FLOAT);
    if (!texture->Create3DFromRaw(static_cast<unsigned int>(dims[0]), static_cast<unsigned int>(dims[1]),
          static_cast<unsigned int>(dims[2]), 1, VTK_FLOAT, texels.data()))
    {
      vtkErrorMacro("The grid's 3D texture could not be created.");
      return;
    }
    impl.Image = image;
    impl.Array = array;
    impl.ArrayTime = array->GetMTime();
    impl.MaskTime = maskTime;
    impl.Component = this->ScalarComponent;
    impl.ScalarsValid = true;
    impl.TableUploadTime = 0; // the table's scalar range follows the data
    ++this->ScalarUploadCount;
  }
  this->UploadedBytes = static_cast<vtkIdType>(impl.GridTexture->GetWidth()) * impl.GridTexture->GetHeight() *
    impl.GridTexture->GetDepth() * sizeof(float);

  // 2. Transfer function, and the 3D table when pre-integrating.
  if (impl.Property != property || impl.PropertyTime != property->GetMTime())
  {
    if (!impl.TransferFunction->Build(property, 0))
    {
      return;
    }
    impl.Property = property;
    impl.PropertyTime = property->GetMTime();
  }
  if (impl.TransferFunctionUploadTime < impl.TransferFunction->GetMTime())
  {
    const std::vector<float> nodes = impl.TransferFunction->GetShaderTable(impl.ScalarOrigin, impl.ScalarScale);
    impl.Passes.Upload(TransferFunctionBinding, nodes.data(), nodes.size() * sizeof(float));
    const std::vector<int> index = IntervalIndex(nodes);
    impl.Passes.Upload(IntervalIndexBinding, index.data(), index.size() * sizeof(int));
    impl.TransferFunctionUploadTime = impl.TransferFunction->GetMTime();
    ++this->TransferFunctionUploadCount;
  }
  if (!impl.Passes.HasBuffer(PsiBinding))
  {
    // The shared numerics declare the psi table; this shader never reads it.
    impl.Passes.Upload(PsiBinding, nullptr, 0);
  }
  const double* spacing = image->GetSpacing();
  const double step = this->SampleDistance > 0.0
    ? this->SampleDistance
    : 0.5 * std::min(std::abs(spacing[0]), std::min(std::abs(spacing[1]), std::abs(spacing[2])));
  if (this->Classification == PREINTEGRATED)
  {
    impl.Table->SetScalarRange(impl.ScalarRange);
    impl.Table->SetMaximumLength(step);
    const vtkIdType updated = impl.Table->Build(impl.TransferFunction, impl.Psi);
    if (updated > 0)
    {
      ++this->TableBuildCount;
      this->LastTableBuildTime = impl.Table->GetLastBuildTime();
    }
    if (updated > 0 || impl.TableUploadTime < impl.Table->GetMTime())
    {
      const int ns = impl.Table->GetScalarResolution(), nl = impl.Table->GetLengthResolution();
      vtkTextureObject* texture = impl.TableTexture;
      texture->SetInternalFormat(GL_RGBA32F);
      texture->SetFormat(GL_RGBA);
      texture->SetDataType(GL_FLOAT);
      if (!texture->Create3DFromRaw(static_cast<unsigned int>(ns), static_cast<unsigned int>(ns),
            static_cast<unsigned int>(nl), 4, VTK_FLOAT, const_cast<float*>(impl.Table->GetTable().data())))
      {
        vtkErrorMacro("The pre-integration table's 3D texture could not be created.");
        return;
      }
      impl.TableUploadTime = impl.Table->GetMTime();
    }
  }
  if (impl.TransferFunction->IsTransparent())
  {
    this->LastRenderTime = vtkTimerLog::GetUniversalTime() - start;
    return;
  }

  // 3. One pass over the viewport.
  double bounds[6];
  image->GetBounds(bounds);
  const double center[3] = { 0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]),
    0.5 * (bounds[4] + bounds[5]) };
  vtkHexVolumeRayCastPasses::Camera camera(ren, vol, center);
  const double* origin = image->GetOrigin();
  const float gridOrigin[3] = { static_cast<float>(origin[0] - center[0]), static_cast<float>(origin[1] - center[1]),
    static_cast<float>(origin[2] - center[2]) };
  const float gridSpacing[3] = { static_cast<float>(spacing[0]), static_cast<float>(spacing[1]),
    static_cast<float>(spacing[2]) };
  const bool preintegrated = this->Classification == PREINTEGRATED;
  auto setUniforms = [&](vtkShaderProgram* program) {
    camera.SetUniforms(program);
    program->SetUniformi("NumberOfNodes", impl.TransferFunction->GetNumberOfNodes());
    program->SetUniformi("PsiTableSize", impl.Psi->GetSize());
    // vtkShaderProgram has no SetUniform3i.
    glUniform3i(glGetUniformLocation(static_cast<GLuint>(program->GetHandle()), "Dimensions"), dims[0], dims[1], dims[2]);
    program->SetUniform3f("GridOrigin", gridOrigin);
    program->SetUniform3f("GridSpacing", gridSpacing);
    program->SetUniformf("SampleDistance", static_cast<float>(step));
    program->SetUniformi("PreIntegrated", preintegrated ? 1 : 0);
    program->SetUniformi("IntervalIndexSize", kIntervalIndexSize);
    const int resolution[2] = { impl.Table->GetScalarResolution(), impl.Table->GetLengthResolution() };
    program->SetUniform2i("TableResolution", resolution);
    program->SetUniformf("TableMaximumLength", static_cast<float>(step));
    program->SetUniformf("MinimumTransmittance", static_cast<float>(1.0 - this->EarlyRayTerminationOpacity));
    impl.GridTexture->Activate();
    program->SetUniformi("GridTexture", impl.GridTexture->GetTextureUnit());
    // The sampler needs a unit with a 3D texture even when the table is not read.
    vtkTextureObject* table = preintegrated && impl.TableTexture->GetHandle() ? impl.TableTexture : impl.GridTexture;
    if (table != impl.GridTexture)
    {
      table->Activate();
    }
    program->SetUniformi("TableTexture", table->GetTextureUnit());
  };
  const bool rendered = impl.Passes.Render(ren, impl.Shaders, vtkHexVolumeRayCastPasses::CommonDefinitions(),
    GL_POINTS, 0, this->UseDepthBuffer, setUniforms, error);
  impl.GridTexture->Deactivate();
  impl.TableTexture->Deactivate();
  if (!rendered)
  {
    vtkErrorMacro(<< error);
    return;
  }
  this->LastRenderTime = vtkTimerLog::GetUniversalTime() - start;
}

void vtkRegularGridRayCastMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Classification: " << (this->Classification == POST ? "Post" : "PreIntegrated") << "\n";
  os << indent << "SampleDistance: " << this->SampleDistance << "\n";
  os << indent << "EarlyRayTerminationOpacity: " << this->EarlyRayTerminationOpacity << "\n";
  os << indent << "UseDepthBuffer: " << this->UseDepthBuffer << "\n";
  os << indent << "ScalarComponent: " << this->ScalarComponent << "\n";
}
