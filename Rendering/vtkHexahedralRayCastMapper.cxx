#include "vtkHexahedralRayCastMapper.h"

#include "vtkCamera.h"
#include "vtkCellArray.h"
#include "vtkDataArray.h"
#include "vtkHexVolumeNumerics.h"
#include "vtkHexahedralMesh.h"
#include "vtkLinearizedTransferFunction.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLError.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkPartialPreIntegrationTable.h"
#include "vtkPoints.h"
#include "vtkRenderer.h"
#include "vtkShaderProgram.h"
#include "vtkSmartPointer.h"
#include "vtkTextureObject.h"
#include "vtkTimerLog.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkWeakPointer.h"
#include "vtk_glew.h"

#include "vtkHexVolumeNumericsGLSL.h"
#include "vtkHexahedralRayCastBoundaryFS.h"
#include "vtkHexahedralRayCastBoundaryGS.h"
#include "vtkHexahedralRayCastBoundaryVS.h"
#include "vtkHexahedralRayCastCommon.h"
#include "vtkHexahedralRayCastResolveFS.h"
#include "vtkHexahedralRayCastResolveVS.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace hvn = vtkHexVolumeNumerics;

namespace
{
// Shader storage binding points (vtkHexahedralRayCastCommon.glsl).
enum Binding
{
  PointsBinding = 0,
  CellsBinding,
  NeighborsBinding,
  ScalarsBinding,
  TransferFunctionBinding,
  PsiBinding,
  BoundaryBinding,
  FragmentsBinding,
  CountersBinding,
  NumberOfBindings
};

enum Counter
{
  CrossingsCounter = 0,
  LostRaysCounter,
  TruncatedCounter,
  StepLimitCounter,
  NumberOfCounters
};

constexpr uint32_t kInvertedBit = 0x80000000u;
constexpr uint32_t kDegenerateBit = 0x40000000u;
constexpr vtkIdType kMaxPoints = 0x40000000; // ids share 32 bits with the flags

std::string ExpandShader(const char* source)
{
  std::string s = source;
  vtkShaderProgram::Substitute(s, "//VTK::HexahedralRayCastCommon::Dec", vtkHexahedralRayCastCommon);
  vtkShaderProgram::Substitute(s, "//VTK::HexVolumeNumerics::Dec", vtkHexVolumeNumericsGLSL);
  return s;
}

// Column-major float copy of a vtkMatrix4x4 (VTK matrices are row-major).
std::array<float, 16> ColumnMajor(vtkMatrix4x4* m)
{
  std::array<float, 16> out;
  for (int row = 0; row < 4; ++row)
  {
    for (int col = 0; col < 4; ++col)
    {
      out[col * 4 + row] = static_cast<float>(m->GetElement(row, col));
    }
  }
  return out;
}
}

class vtkHexahedralRayCastMapper::Internals
{
public:
  vtkNew<vtkHexahedralMesh> Mesh;
  vtkNew<vtkLinearizedTransferFunction> TransferFunction;
  vtkNew<vtkPartialPreIntegrationTable> Psi;

  // What the uploaded data was made from.
  vtkUnstructuredGrid* Grid = nullptr;
  vtkMTimeType GeometryTime = 0;
  vtkDataArray* Array = nullptr;
  vtkMTimeType ArrayTime = 0;
  int Association = -1;
  int Component = -2;
  vtkMTimeType PropertyTime = 0;
  vtkVolumeProperty* Property = nullptr;
  vtkMTimeType TransferFunctionUploadTime = 0;

  // GL objects, valid for Context (weak: a deleted window takes its objects with it).
  vtkWeakPointer<vtkOpenGLRenderWindow> Context;
  GLuint Buffers[NumberOfBindings] = {};
  size_t BufferBytes[NumberOfBindings] = {};
  GLuint HeadTexture = 0;
  int HeadSize[2] = { 0, 0 };
  GLuint VertexArray = 0;
  vtkSmartPointer<vtkTextureObject> DepthTexture;
  vtkSmartPointer<vtkTextureObject> DepthColorTexture;
  vtkSmartPointer<vtkOpenGLFramebufferObject> DepthFramebuffer;
  int DepthSize[2] = { 0, 0 };
  GLint MaxStorageBlockSize = 0;
  vtkIdType FragmentCapacity = 0;
  vtkIdType NumberOfBoundaryFaces = 0;
  bool Supported = false;
  bool GeometryValid = false;
  bool ScalarsValid = false;
  bool PsiUploaded = false;

  std::string BoundaryVS = ExpandShader(vtkHexahedralRayCastBoundaryVS);
  std::string BoundaryGS = ExpandShader(vtkHexahedralRayCastBoundaryGS);
  std::string BoundaryFS = ExpandShader(vtkHexahedralRayCastBoundaryFS);
  std::string ResolveVS = ExpandShader(vtkHexahedralRayCastResolveVS);
  std::string ResolveFS = ExpandShader(vtkHexahedralRayCastResolveFS);

  // Upload `bytes` bytes to the storage buffer of `binding`.
  void Upload(Binding binding, const void* data, size_t bytes)
  {
    if (!this->Buffers[binding])
    {
      glGenBuffers(1, &this->Buffers[binding]);
    }
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, this->Buffers[binding]);
    // An empty buffer cannot be bound; keep at least one word.
    const size_t size = std::max<size_t>(bytes, 4);
    glBufferData(GL_SHADER_STORAGE_BUFFER, static_cast<GLsizeiptr>(size), nullptr, GL_STATIC_DRAW);
    if (data && bytes > 0)
    {
      glBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, static_cast<GLsizeiptr>(bytes), data);
    }
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
    this->BufferBytes[binding] = size;
  }

  void BindBuffers()
  {
    for (int b = 0; b < NumberOfBindings; ++b)
    {
      glBindBufferBase(GL_SHADER_STORAGE_BUFFER, b, this->Buffers[b]);
    }
    glBindImageTexture(0, this->HeadTexture, 0, GL_FALSE, 0, GL_READ_WRITE, GL_R32UI);
  }

  void UnbindBuffers()
  {
    for (int b = 0; b < NumberOfBindings; ++b)
    {
      glBindBufferBase(GL_SHADER_STORAGE_BUFFER, b, 0);
    }
    glBindImageTexture(0, 0, 0, GL_FALSE, 0, GL_READ_WRITE, GL_R32UI);
  }

  void ReleaseDepth()
  {
    if (this->DepthFramebuffer)
    {
      this->DepthFramebuffer->ReleaseGraphicsResources(this->Context);
    }
    for (vtkTextureObject* t : { this->DepthTexture.Get(), this->DepthColorTexture.Get() })
    {
      if (t)
      {
        t->ReleaseGraphicsResources(this->Context);
      }
    }
    this->DepthSize[0] = this->DepthSize[1] = 0;
  }

  /**
   * Copy the depth of what is already drawn (opaque geometry) into DepthTexture.
   * A blit, as vtkOpenGLGPUVolumeRayCastMapper does: it resolves a multisampled
   * framebuffer, which glCopyTexSubImage2D refuses. A depth blit needs identical
   * formats, so the texture takes the format of the framebuffer being drawn.
   */
  void CaptureDepth(vtkOpenGLRenderWindow* renWin, int x0, int y0, int width, int height)
  {
    vtkOpenGLState* state = renWin->GetState();
    if (this->DepthSize[0] != width || this->DepthSize[1] != height)
    {
      this->ReleaseDepth();
      this->DepthTexture = vtkSmartPointer<vtkTextureObject>::New();
      this->DepthTexture->SetContext(renWin);
      this->DepthTexture->SetWrapS(vtkTextureObject::ClampToEdge);
      this->DepthTexture->SetWrapT(vtkTextureObject::ClampToEdge);
      this->DepthTexture->SetMinificationFilter(vtkTextureObject::Nearest);
      this->DepthTexture->SetMagnificationFilter(vtkTextureObject::Nearest);
      GLint type = GL_NONE, bits = 0, stencil = GL_NONE;
      glGetFramebufferAttachmentParameteriv(
        GL_READ_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_FRAMEBUFFER_ATTACHMENT_COMPONENT_TYPE, &type);
      glGetFramebufferAttachmentParameteriv(
        GL_READ_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_FRAMEBUFFER_ATTACHMENT_DEPTH_SIZE, &bits);
      glGetFramebufferAttachmentParameteriv(
        GL_READ_FRAMEBUFFER, GL_STENCIL_ATTACHMENT, GL_FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE, &stencil);
      if (stencil != GL_NONE)
      {
        this->DepthTexture->AllocateDepthStencil(width, height);
      }
      else
      {
        const int format = type == GL_FLOAT ? vtkTextureObject::Float32
          : bits >= 32                     ? vtkTextureObject::Fixed32
          : bits >= 24                     ? vtkTextureObject::Fixed24
                                           : vtkTextureObject::Fixed16;
        this->DepthTexture->AllocateDepth(width, height, format);
      }
      this->DepthColorTexture = vtkSmartPointer<vtkTextureObject>::New();
      this->DepthColorTexture->SetContext(renWin);
      this->DepthColorTexture->Allocate2D(width, height, 4, VTK_UNSIGNED_CHAR);
      this->DepthFramebuffer = vtkSmartPointer<vtkOpenGLFramebufferObject>::New();
      this->DepthFramebuffer->SetContext(renWin);
      state->PushDrawFramebufferBinding();
      this->DepthFramebuffer->Bind(GL_DRAW_FRAMEBUFFER);
      this->DepthFramebuffer->AddDepthAttachment(this->DepthTexture);
      this->DepthFramebuffer->AddColorAttachment(0, this->DepthColorTexture);
      state->PopDrawFramebufferBinding();
      this->DepthSize[0] = width;
      this->DepthSize[1] = height;
    }
    state->PushDrawFramebufferBinding();
    this->DepthFramebuffer->Bind(GL_DRAW_FRAMEBUFFER);
    state->vtkglBlitFramebuffer(
      x0, y0, x0 + width, y0 + height, 0, 0, width, height, GL_DEPTH_BUFFER_BIT, GL_NEAREST);
    state->PopDrawFramebufferBinding();
  }

  void Release()
  {
    if (this->Context)
    {
      this->Context->MakeCurrent();
      for (GLuint& b : this->Buffers)
      {
        if (b)
        {
          glDeleteBuffers(1, &b);
          b = 0;
        }
      }
      if (this->HeadTexture)
      {
        glDeleteTextures(1, &this->HeadTexture);
        this->HeadTexture = 0;
      }
      if (this->VertexArray)
      {
        glDeleteVertexArrays(1, &this->VertexArray);
        this->VertexArray = 0;
      }
      this->ReleaseDepth();
    }
    this->DepthTexture = nullptr;
    this->DepthColorTexture = nullptr;
    this->DepthFramebuffer = nullptr;
    std::fill(std::begin(this->BufferBytes), std::end(this->BufferBytes), 0);
    this->HeadSize[0] = this->HeadSize[1] = 0;
    this->DepthSize[0] = this->DepthSize[1] = 0;
    this->FragmentCapacity = 0;
    this->GeometryValid = false;
    this->ScalarsValid = false;
    this->PsiUploaded = false;
    this->TransferFunctionUploadTime = 0;
    this->Context = nullptr;
  }
};

vtkStandardNewMacro(vtkHexahedralRayCastMapper);

vtkHexahedralRayCastMapper::vtkHexahedralRayCastMapper()
  : Impl(new Internals)
{
}

vtkHexahedralRayCastMapper::~vtkHexahedralRayCastMapper()
{
  this->Impl->Release();
}

double vtkHexahedralRayCastMapper::GetUploadedBytesPerCell() const
{
  return this->NumberOfCells > 0 ? double(this->UploadedBytes) / double(this->NumberOfCells) : 0.0;
}

void vtkHexahedralRayCastMapper::ReleaseGraphicsResources(vtkWindow* window)
{
  if (!window || this->Impl->Context == window)
  {
    this->Impl->Release();
  }
}

void vtkHexahedralRayCastMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  const double start = vtkTimerLog::GetUniversalTime();
  Internals& impl = *this->Impl;
  auto* renWin = vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow());
  if (!renWin)
  {
    vtkErrorMacro("vtkHexahedralRayCastMapper needs an OpenGL render window.");
    return;
  }
  if (impl.Context != renWin)
  {
    impl.Release();
    impl.Context = renWin;
    GLint major = 0, minor = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    glGetIntegerv(GL_MINOR_VERSION, &minor);
    impl.Supported = major > 4 || (major == 4 && minor >= 3);
    glGetIntegerv(GL_MAX_SHADER_STORAGE_BLOCK_SIZE, &impl.MaxStorageBlockSize);
    if (!impl.Supported)
    {
      vtkErrorMacro("OpenGL 4.3 is needed (shader storage buffers, image atomics); this context has "
        << major << "." << minor << ".");
    }
  }
  if (!impl.Supported)
  {
    return;
  }

  auto* grid = vtkUnstructuredGrid::SafeDownCast(this->GetInput());
  vtkVolumeProperty* property = vol->GetProperty();
  if (!grid || grid->GetNumberOfCells() == 0)
  {
    vtkErrorMacro("No input, or an empty one: the mapper needs a vtkUnstructuredGrid of hexahedra.");
    return;
  }
  if (!property)
  {
    vtkErrorMacro("The volume has no property.");
    return;
  }

  // 1. Geometry and topology: only when the input's points or cells changed.
  const vtkMTimeType geometryTime = std::max(grid->GetPoints() ? grid->GetPoints()->GetMTime() : 0,
    grid->GetCells() ? grid->GetCells()->GetMTime() : 0);
  if (!impl.GeometryValid || impl.Grid != grid || impl.GeometryTime != geometryTime)
  {
    impl.GeometryValid = false;
    impl.ScalarsValid = false;
    impl.Grid = nullptr;
    if (!impl.Mesh->Build(grid))
    {
      return;
    }
    if (impl.Mesh->GetNumberOfPoints() >= kMaxPoints)
    {
      vtkErrorMacro("Meshes of " << impl.Mesh->GetNumberOfPoints() << " points are not supported (at most "
                                 << kMaxPoints << ").");
      return;
    }
    const vtkIdType numCells = impl.Mesh->GetNumberOfCells();
    const std::vector<double>& points = impl.Mesh->GetPoints();
    const std::vector<vtkIdType>& cellPoints = impl.Mesh->GetCellPoints();
    const std::vector<vtkIdType>& neighbors = impl.Mesh->GetFaceNeighbors();
    const std::vector<signed char>& orientation = impl.Mesh->GetOrientation();
    std::vector<float> pointData(points.begin(), points.end());
    std::vector<uint32_t> cellData(cellPoints.size());
    for (size_t i = 0; i < cellPoints.size(); ++i)
    {
      cellData[i] = static_cast<uint32_t>(cellPoints[i]);
    }
    for (vtkIdType c = 0; c < numCells; ++c)
    {
      cellData[8 * c] |= orientation[c] < 0 ? kInvertedBit : (orientation[c] == 0 ? kDegenerateBit : 0u);
    }
    // Neighbour and the face by which it is entered, found by matching point sets.
    std::vector<int32_t> neighborData(neighbors.size(), -1);
    std::vector<uint32_t> boundary;
    for (vtkIdType c = 0; c < numCells; ++c)
    {
      for (int f = 0; f < 6; ++f)
      {
        const vtkIdType n = neighbors[6 * c + f];
        if (n < 0)
        {
          if (orientation[c] != 0)
          {
            boundary.push_back(static_cast<uint32_t>(c << 3 | f));
          }
          continue;
        }
        std::array<vtkIdType, 4> mine, theirs;
        for (int k = 0; k < 4; ++k)
        {
          mine[k] = cellPoints[8 * c + hvn::kHexFaces[f][k]];
        }
        std::sort(mine.begin(), mine.end());
        for (int g = 0; g < 6; ++g)
        {
          for (int k = 0; k < 4; ++k)
          {
            theirs[k] = cellPoints[8 * n + hvn::kHexFaces[g][k]];
          }
          std::sort(theirs.begin(), theirs.end());
          if (theirs == mine)
          {
            neighborData[6 * c + f] = static_cast<int32_t>(n << 3 | g);
            break;
          }
        }
      }
    }
    const size_t largest = std::max(cellData.size() * 4, neighborData.size() * 4);
    if (impl.MaxStorageBlockSize > 0 && largest > static_cast<size_t>(impl.MaxStorageBlockSize))
    {
      vtkErrorMacro("The mesh needs a " << largest << "-byte shader storage buffer; this OpenGL "
                                        << "allows " << impl.MaxStorageBlockSize << " (" << numCells
                                        << " cells is too many for one pass).");
      return;
    }
    impl.Upload(PointsBinding, pointData.data(), pointData.size() * sizeof(float));
    impl.Upload(CellsBinding, cellData.data(), cellData.size() * sizeof(uint32_t));
    impl.Upload(NeighborsBinding, neighborData.data(), neighborData.size() * sizeof(int32_t));
    impl.Upload(BoundaryBinding, boundary.data(), boundary.size() * sizeof(uint32_t));
    impl.NumberOfBoundaryFaces = static_cast<vtkIdType>(boundary.size());
    impl.Grid = grid;
    impl.GeometryTime = geometryTime;
    impl.GeometryValid = true;
    this->NumberOfCells = numCells;
    ++this->GeometryUploadCount;
  }

  // 2. Scalars: only when the selected array (or its content) changed.
  int cellFlag = 0;
  vtkDataArray* array = vtkAbstractMapper::GetScalars(
    grid, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
  if (!array)
  {
    vtkErrorMacro("The input has no scalars to render"
      << (this->ArrayAccessMode == VTK_GET_ARRAY_BY_NAME && this->ArrayName
             ? std::string(" (no array named '") + this->ArrayName + "')"
             : std::string())
      << ".");
    return;
  }
  const int association =
    cellFlag == 1 ? vtkDataObject::FIELD_ASSOCIATION_CELLS : vtkDataObject::FIELD_ASSOCIATION_POINTS;
  if (!impl.ScalarsValid || impl.Array != array || impl.ArrayTime != array->GetMTime() ||
    impl.Association != association || impl.Component != this->ScalarComponent)
  {
    impl.ScalarsValid = false;
    if (!impl.Mesh->SetScalars(array, association, this->ScalarComponent))
    {
      return;
    }
    const std::vector<double>& scalars = impl.Mesh->GetScalars();
    std::vector<float> scalarData(scalars.begin(), scalars.end());
    impl.Upload(ScalarsBinding, scalarData.data(), scalarData.size() * sizeof(float));
    impl.Array = array;
    impl.ArrayTime = array->GetMTime();
    impl.Association = association;
    impl.Component = this->ScalarComponent;
    impl.ScalarsValid = true;
    ++this->ScalarUploadCount;
  }
  this->UploadedBytes = static_cast<vtkIdType>(impl.BufferBytes[PointsBinding] + impl.BufferBytes[CellsBinding] +
    impl.BufferBytes[NeighborsBinding] + impl.BufferBytes[ScalarsBinding] + impl.BufferBytes[BoundaryBinding]);

  // 3. Transfer function: rebuilt when the property changed, uploaded when the table did.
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
    const vtkLinearizedTransferFunction* tf = impl.TransferFunction;
    std::vector<float> nodes;
    for (int i = 0; i < tf->GetNumberOfNodes(); ++i)
    {
      double rgb[3];
      tf->GetNodeColor(i, rgb);
      for (double v : { tf->GetNodeScalar(i), tf->GetNodeExtinction(i), rgb[0], rgb[1], rgb[2] })
      {
        nodes.push_back(static_cast<float>(v));
      }
    }
    impl.Upload(TransferFunctionBinding, nodes.data(), nodes.size() * sizeof(float));
    impl.TransferFunctionUploadTime = impl.TransferFunction->GetMTime();
    ++this->TransferFunctionUploadCount;
  }
  if (!impl.PsiUploaded)
  {
    const size_t n = static_cast<size_t>(impl.Psi->GetSize());
    impl.Upload(PsiBinding, impl.Psi->GetTable(), n * n * sizeof(float));
    impl.PsiUploaded = true;
    ++this->PsiTableUploadCount;
  }
  if (impl.TransferFunction->IsTransparent())
  {
    this->LastRenderTime = vtkTimerLog::GetUniversalTime() - start;
    return; // nothing to draw
  }

  // 4. Per-frame buffers, sized for the viewport.
  int width = 0, height = 0, x0 = 0, y0 = 0;
  ren->GetTiledSizeAndOrigin(&width, &height, &x0, &y0);
  if (width < 1 || height < 1)
  {
    return;
  }
  if (impl.HeadSize[0] != width || impl.HeadSize[1] != height)
  {
    if (impl.HeadTexture)
    {
      glDeleteTextures(1, &impl.HeadTexture);
    }
    glGenTextures(1, &impl.HeadTexture);
    glBindTexture(GL_TEXTURE_2D, impl.HeadTexture);
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_R32UI, width, height);
    glBindTexture(GL_TEXTURE_2D, 0);
    impl.HeadSize[0] = width;
    impl.HeadSize[1] = height;
  }
  const vtkIdType wantedCapacity = std::max<vtkIdType>(4 * vtkIdType(width) * height, 1 << 16);
  if (impl.FragmentCapacity < wantedCapacity)
  {
    impl.FragmentCapacity = wantedCapacity;
    impl.Upload(FragmentsBinding, nullptr, static_cast<size_t>(impl.FragmentCapacity) * 3 * sizeof(uint32_t));
  }
  if (!impl.Buffers[CountersBinding])
  {
    impl.Upload(CountersBinding, nullptr, NumberOfCounters * sizeof(uint32_t));
  }
  if (!impl.VertexArray)
  {
    glGenVertexArrays(1, &impl.VertexArray);
  }
  vtkOpenGLState* state = renWin->GetState();
  if (this->UseDepthBuffer)
  {
    impl.CaptureDepth(renWin, x0, y0, width, height);
  }

  // 5. Matrices, in double: centred model coordinates -> NDC, and back.
  const double* center = impl.Mesh->GetCenter();
  vtkNew<vtkMatrix4x4> centerToModel;
  for (int c = 0; c < 3; ++c)
  {
    centerToModel->SetElement(c, 3, center[c]);
  }
  vtkNew<vtkMatrix4x4> modelToWorld;
  modelToWorld->DeepCopy(vol->GetMatrix());
  vtkMatrix4x4* worldToNDC =
    ren->GetActiveCamera()->GetCompositeProjectionTransformMatrix(ren->GetTiledAspectRatio(), -1, 1);
  vtkNew<vtkMatrix4x4> modelToNDC;
  vtkMatrix4x4::Multiply4x4(modelToWorld, centerToModel, modelToNDC);
  vtkMatrix4x4::Multiply4x4(worldToNDC, modelToNDC, modelToNDC);
  vtkNew<vtkMatrix4x4> ndcToModel;
  vtkMatrix4x4::Invert(modelToNDC, ndcToModel);
  std::array<float, 16> modelToNDCf = ColumnMajor(modelToNDC);
  std::array<float, 16> ndcToModelf = ColumnMajor(ndcToModel);
  float modelToWorldLinear[9];
  for (int row = 0; row < 3; ++row)
  {
    for (int col = 0; col < 3; ++col)
    {
      modelToWorldLinear[col * 3 + row] = static_cast<float>(modelToWorld->GetElement(row, col));
    }
  }
  const hvn::GaussLegendreRule& rule = hvn::GetGaussLegendreRule(this->QuadratureOrder);
  float glNodes[16] = {}, glWeights[16] = {};
  for (int i = 0; i < this->QuadratureOrder; ++i)
  {
    glNodes[i] = static_cast<float>(rule.Nodes[i]);
    glWeights[i] = static_cast<float>(rule.Weights[i]);
  }
  const float viewport[4] = { float(x0), float(y0), float(width), float(height) };
  const int maxSteps = static_cast<int>(std::min<vtkIdType>(8 * this->NumberOfCells + 64, 1 << 24));
  auto setCommonUniforms = [&](vtkShaderProgram* program) {
    program->SetUniformi("NumberOfNodes", impl.TransferFunction->GetNumberOfNodes());
    program->SetUniformi("IntegrationMethod", this->IntegrationMethod);
    program->SetUniformi("QuadratureOrder", this->QuadratureOrder);
    program->SetUniform1fv("QuadratureNodes", 16, glNodes);
    program->SetUniform1fv("QuadratureWeights", 16, glWeights);
    program->SetUniformi("PsiTableSize", impl.Psi->GetSize());
    program->SetUniformMatrix4x4("ModelToNDC", modelToNDCf.data());
    program->SetUniformMatrix4x4("NDCToModel", ndcToModelf.data());
    program->SetUniformMatrix3x3("ModelToWorldLinear", modelToWorldLinear);
    program->SetUniform4f("Viewport", viewport);
    program->SetUniformi("CellScalars", impl.Mesh->GetCellScalars() ? 1 : 0);
    program->SetUniformi("FragmentCapacity", static_cast<int>(std::min<vtkIdType>(impl.FragmentCapacity, 0x7fffffff)));
    program->SetUniformi("MaxSteps", maxSteps);
    program->SetUniformf("PatchSlack", 1e-4f);
  };

  vtkOpenGLState::ScopedglEnableDisable blendSaver(state, GL_BLEND);
  vtkOpenGLState::ScopedglEnableDisable depthTestSaver(state, GL_DEPTH_TEST);
  vtkOpenGLState::ScopedglEnableDisable cullSaver(state, GL_CULL_FACE);
  vtkOpenGLState::ScopedglEnableDisable multisampleSaver(state, GL_MULTISAMPLE);
  vtkOpenGLState::ScopedglBlendFuncSeparate blendFuncSaver(state);
  vtkOpenGLState::ScopedglDepthMask depthMaskSaver(state);
  vtkOpenGLState::ScopedglColorMask colorMaskSaver(state);
  state->vtkglDisable(GL_DEPTH_TEST);
  state->vtkglDisable(GL_CULL_FACE);
  state->vtkglDepthMask(GL_FALSE);

  // 6. Boundary pass: record every boundary crossing per pixel. Repeated once with a
  // larger list buffer if it overflowed.
  vtkShaderProgram* boundary = nullptr;
  uint32_t counters[NumberOfCounters] = {};
  for (int attempt = 0; attempt < 2; ++attempt)
  {
    const uint32_t zeros[NumberOfCounters] = {};
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, impl.Buffers[CountersBinding]);
    glBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, sizeof(zeros), zeros);
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
    const GLuint zero = 0;
    glClearTexImage(impl.HeadTexture, 0, GL_RED_INTEGER, GL_UNSIGNED_INT, &zero);
    boundary = renWin->GetShaderCache()->ReadyShaderProgram(
      impl.BoundaryVS.c_str(), impl.BoundaryFS.c_str(), impl.BoundaryGS.c_str());
    if (!boundary)
    {
      vtkErrorMacro("The boundary-pass shaders did not compile.");
      return;
    }
    setCommonUniforms(boundary);
    impl.BindBuffers();
    state->vtkglColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    state->vtkglDisable(GL_BLEND);
    // Fragments where the pixel centre is covered (the ray the shader intersects),
    // not where some multisample position is.
    state->vtkglDisable(GL_MULTISAMPLE);
    glBindVertexArray(impl.VertexArray);
    glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(impl.NumberOfBoundaryFaces));
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT |
      GL_BUFFER_UPDATE_BARRIER_BIT);
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, impl.Buffers[CountersBinding]);
    glGetBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, sizeof(counters), counters);
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
    if (counters[CrossingsCounter] <= impl.FragmentCapacity)
    {
      break;
    }
    impl.FragmentCapacity = static_cast<vtkIdType>(counters[CrossingsCounter]) * 5 / 4 + 1024;
    const size_t bytes = static_cast<size_t>(impl.FragmentCapacity) * 3 * sizeof(uint32_t);
    if (impl.MaxStorageBlockSize > 0 && bytes > static_cast<size_t>(impl.MaxStorageBlockSize))
    {
      impl.FragmentCapacity = impl.MaxStorageBlockSize / (3 * sizeof(uint32_t));
      vtkWarningMacro("More boundary crossings (" << counters[CrossingsCounter]
                                                  << ") than one storage buffer holds; some are dropped.");
    }
    impl.Upload(FragmentsBinding, nullptr, static_cast<size_t>(impl.FragmentCapacity) * 3 * sizeof(uint32_t));
  }

  // 7. Resolve pass: walk, integrate, composite over what is already drawn.
  vtkShaderProgram* resolve =
    renWin->GetShaderCache()->ReadyShaderProgram(impl.ResolveVS.c_str(), impl.ResolveFS.c_str(), "");
  if (!resolve)
  {
    vtkErrorMacro("The resolve-pass shaders did not compile.");
    return;
  }
  setCommonUniforms(resolve);
  resolve->SetUniformf("MinimumTransmittance", static_cast<float>(1.0 - this->EarlyRayTerminationOpacity));
  resolve->SetUniformi("UseDepthTexture", this->UseDepthBuffer ? 1 : 0);
  resolve->SetUniformf("CrossingTolerance", 2e-6f);
  if (this->UseDepthBuffer)
  {
    impl.DepthTexture->Activate();
    resolve->SetUniformi("DepthTexture", impl.DepthTexture->GetTextureUnit());
  }
  impl.BindBuffers();
  state->vtkglColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  state->vtkglEnable(GL_BLEND);
  state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glBindVertexArray(impl.VertexArray);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT);
  glBindVertexArray(0);
  if (this->UseDepthBuffer)
  {
    impl.DepthTexture->Deactivate();
  }
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, impl.Buffers[CountersBinding]);
  glGetBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, sizeof(counters), counters);
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
  impl.UnbindBuffers();
  vtkOpenGLCheckErrorMacro("failed after vtkHexahedralRayCastMapper::Render");

  this->LastNumberOfCrossings = counters[CrossingsCounter];
  this->LastNumberOfLostRays = counters[LostRaysCounter];
  this->LastNumberOfTruncatedPixels = counters[TruncatedCounter];
  this->LastNumberOfStepLimitHits = counters[StepLimitCounter];
  this->LastRenderTime = vtkTimerLog::GetUniversalTime() - start;
}

void vtkHexahedralRayCastMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "IntegrationMethod: " << (this->IntegrationMethod == QUADRATURE ? "Quadrature" : "AdaptiveLinear")
     << "\n";
  os << indent << "QuadratureOrder: " << this->QuadratureOrder << "\n";
  os << indent << "EarlyRayTerminationOpacity: " << this->EarlyRayTerminationOpacity << "\n";
  os << indent << "UseDepthBuffer: " << this->UseDepthBuffer << "\n";
  os << indent << "ScalarComponent: " << this->ScalarComponent << "\n";
  os << indent << "UploadedBytes: " << this->UploadedBytes << " (" << this->GetUploadedBytesPerCell()
     << " per cell)\n";
  os << indent << "GeometryUploadCount: " << this->GeometryUploadCount << "\n";
  os << indent << "ScalarUploadCount: " << this->ScalarUploadCount << "\n";
  os << indent << "TransferFunctionUploadCount: " << this->TransferFunctionUploadCount << "\n";
}
