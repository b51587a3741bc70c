#include "vtkHexVolumeRayCastPasses.h"

#include "vtkAbstractMapper.h" // For VTK_GET_ARRAY_BY_NAME
#include "vtkCamera.h"
#include "vtkHexVolumeNumericsGLSL.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkOpenGLError.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkHexahedralRayCastResolveVS.h"
#include "vtkObjectFactory.h"
#include "vtkRayCastCompositeFS.h"
#include "vtkRayCastListCommon.h"
#include "vtkRayCastResumeCommon.h"
#include "vtkRayCastStorageCommon.h"
#include "vtkRenderer.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"
#include "vtkTextureUnitManager.h"
#include "vtkVolume.h"
#include "vtk_glew.h"

#if __has_include("vtkOpenGLResourceFreeCallback.h")
#include "vtkOpenGLResourceFreeCallback.h"
#else
// Debian's paraview-dev does not install VTK 9.2's vtkOpenGLResourceFreeCallback.h.
// vtkOpenGLRenderWindow keeps a set of these and calls Release() on each when it
// releases its graphics resources (finalised, remapped or deleted); this is that
// interface, as VTK 9.2 declares it.
class vtkGenericOpenGLResourceFreeCallback
{
public:
  vtkGenericOpenGLResourceFreeCallback() = default;
  virtual ~vtkGenericOpenGLResourceFreeCallback() = default;
  virtual void Release() = 0;
  virtual void RegisterGraphicsResources(vtkOpenGLRenderWindow* rw) = 0;
  bool IsReleasing() { return this->Releasing; }

protected:
  vtkOpenGLRenderWindow* VTKWindow = nullptr;
  bool Releasing = false;
};
#endif

#include <algorithm>
#include <sstream>

namespace
{
// (Re)make `texture` an immutable width x height image of `format` when its size changed.
void ResizeImage(GLuint& texture, int size[2], int width, int height, GLenum format)
{
  if (texture && size[0] == width && size[1] == height)
  {
    return;
  }
  if (texture)
  {
    glDeleteTextures(1, &texture);
  }
  glGenTextures(1, &texture);
  glBindTexture(GL_TEXTURE_2D, texture);
  glTexStorage2D(GL_TEXTURE_2D, 1, format, width, height);
  glBindTexture(GL_TEXTURE_2D, 0);
  size[0] = width;
  size[1] = height;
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

vtkHexVolumeRayCastPasses::Camera::Camera(vtkRenderer* ren, vtkVolume* vol, const double center[3])
{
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
  this->ModelToNDC = ColumnMajor(modelToNDC);
  this->NDCToModel = ColumnMajor(ndcToModel);
  for (int row = 0; row < 3; ++row)
  {
    for (int col = 0; col < 3; ++col)
    {
      this->ModelToWorldLinear[col * 3 + row] = static_cast<float>(modelToWorld->GetElement(row, col));
    }
  }
}

void vtkHexVolumeRayCastPasses::Camera::SetUniforms(vtkShaderProgram* program)
{
  program->SetUniformMatrix4x4("ModelToNDC", this->ModelToNDC.data());
  program->SetUniformMatrix4x4("NDCToModel", this->NDCToModel.data());
  program->SetUniformMatrix3x3("ModelToWorldLinear", this->ModelToWorldLinear.data());
}

// Calls the mapper's release handler with the window's context pushed, whoever
// asks: the window (finalised or deleted first) or the mapper.
// A compute program behind vtkShaderProgram's uniform interface: VTK 9.2's shader
// classes have no compute stage, so the program is compiled and linked here, and the
// mappers set its uniforms as they do for their other passes. Not in the window's
// shader cache: Release() deletes it.
class vtkHexVolumeRayCastPasses::ComputeProgram : public vtkShaderProgram
{
public:
  static ComputeProgram* New() { VTK_STANDARD_NEW_BODY(ComputeProgram); }
  vtkTypeMacro(ComputeProgram, vtkShaderProgram);

  /// Compile and link a complete compute shader; false, with the log in `error`.
  bool Build(const std::string& source, std::string& error)
  {
    GLuint shader = glCreateShader(GL_COMPUTE_SHADER);
    const char* text = source.c_str();
    glShaderSource(shader, 1, &text, nullptr);
    glCompileShader(shader);
    GLint ok = 0;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok)
    {
      error = "the resolve compute shader did not compile: " + Log(shader, false);
      glDeleteShader(shader);
      return false;
    }
    GLuint program = glCreateProgram();
    glAttachShader(program, shader);
    glLinkProgram(program);
    glDeleteShader(shader); // goes with the program
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok)
    {
      error = "the resolve compute shader did not link: " + Log(program, true);
      glDeleteProgram(program);
      return false;
    }
    this->Handle = static_cast<int>(program);
    this->Linked = true;
    return true;
  }

  /// Make it the current program (vtkShaderProgram's own Bind/Release are protected:
  /// the shader cache binds the others).
  void Use() { this->Bind(); }
  void Unuse() { this->Release(); }

  /// Delete the program (its context current), or forget it (its context is gone).
  void Free(bool contextCurrent)
  {
    if (contextCurrent && this->Handle)
    {
      glDeleteProgram(static_cast<GLuint>(this->Handle));
    }
    this->Handle = 0;
    this->Linked = false;
  }

protected:
  ComputeProgram() = default;
  ~ComputeProgram() override = default;

private:
  static std::string Log(GLuint object, bool program)
  {
    GLint length = 0;
    program ? glGetProgramiv(object, GL_INFO_LOG_LENGTH, &length) : glGetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<size_t>(std::max(length, 1)), '\0');
    program ? glGetProgramInfoLog(object, length, nullptr, &log[0]) : glGetShaderInfoLog(object, length, nullptr, &log[0]);
    return log.substr(0, std::min<size_t>(log.find('\0'), 4000));
  }

  ComputeProgram(const ComputeProgram&) = delete;
  void operator=(const ComputeProgram&) = delete;
};

class vtkHexVolumeRayCastPasses::ResourceCallback : public vtkGenericOpenGLResourceFreeCallback
{
public:
  explicit ResourceCallback(std::function<void(vtkWindow*)> handler)
    : Handler(std::move(handler))
  {
  }

  ~ResourceCallback() override
  {
    if (this->VTKWindow)
    {
      this->VTKWindow->UnregisterGraphicsResources(this);
    }
  }

  void RegisterGraphicsResources(vtkOpenGLRenderWindow* window) override
  {
    if (this->VTKWindow == window)
    {
      return;
    }
    this->Release();
    this->VTKWindow = window;
    if (window)
    {
      window->RegisterGraphicsResources(this);
    }
  }

  void Release() override
  {
    if (!this->VTKWindow || this->Releasing)
    {
      return;
    }
    this->Releasing = true;
    vtkOpenGLRenderWindow* window = this->VTKWindow;
    window->PushContext();
    this->Handler(window);
    window->UnregisterGraphicsResources(this);
    window->PopContext();
    this->VTKWindow = nullptr;
    this->Releasing = false;
  }

  bool Busy() const { return this->Releasing; }

private:
  std::function<void(vtkWindow*)> Handler;
};

vtkHexVolumeRayCastPasses::vtkHexVolumeRayCastPasses(std::function<void(vtkWindow*)> release)
  : Callback(new ResourceCallback(std::move(release)))
{
}

vtkHexVolumeRayCastPasses::~vtkHexVolumeRayCastPasses()
{
  // Owners call ReleaseContext() first; this is for one that did not (its handler may
  // be gone by now, so the objects are released here, with the context pushed).
  if (this->Context)
  {
    vtkOpenGLRenderWindow* window = this->Context;
    window->PushContext();
    this->Release();
    window->PopContext();
  }
}

void vtkHexVolumeRayCastPasses::ReleaseContext()
{
  this->Callback->Release();
}

bool vtkHexVolumeRayCastPasses::IsReleasing() const
{
  return this->Callback && this->Callback->Busy();
}

bool vtkHexVolumeRayCastPasses::ReleaseRequested(vtkWindow* window)
{
  if (window && this->Context != window)
  {
    return false;
  }
  if (!this->IsReleasing() && this->Context)
  {
    this->ReleaseContext(); // the handler comes back through ReleaseRequested, releasing
    return this->Context != nullptr; // only if no callback was registered
  }
  return true;
}

bool vtkHexVolumeRayCastPasses::CheckSupport(vtkRenderWindow* window, std::string& error) const
{
  if (window && window == this->Context.Get())
  {
    error = this->SupportError;
    return this->Supported;
  }
  return IsSupported(window, error);
}

bool vtkHexVolumeRayCastPasses::IsSupported(vtkRenderWindow* window, std::string& error)
{
  auto* ogl = vtkOpenGLRenderWindow::SafeDownCast(window);
  if (!ogl)
  {
    error = "an OpenGL render window is needed.";
    return false;
  }
  if (ogl->GetContextCreationTime() == 0)
  {
    return true;
  }
  ogl->PushContext();
  GLint major = 0, minor = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  ogl->PopContext();
  if (major > kRequiredMajorVersion || (major == kRequiredMajorVersion && minor >= kRequiredMinorVersion))
  {
    return true;
  }
  error = "OpenGL " + std::to_string(kRequiredMajorVersion) + "." + std::to_string(kRequiredMinorVersion) +
    " is needed (shader storage buffers, image atomics); this context has " + std::to_string(major) + "." +
    std::to_string(minor) + ".";
  return false;
}

std::string vtkHexVolumeRayCastPasses::Define(const char* name, long long value)
{
  return std::string("#define ") + name + " " + std::to_string(value) + "\n";
}

std::string vtkHexVolumeRayCastPasses::Define(const char* name, const std::string& value)
{
  return std::string("#define ") + name + " " + value + "\n";
}

std::string vtkHexVolumeRayCastPasses::CommonDefinitions()
{
  std::string s = "#version " + std::to_string(100 * kRequiredMajorVersion + 10 * kRequiredMinorVersion) + " core\n";
  s += Define("HV_TRANSFER_FUNCTION_BINDING", TransferFunctionBinding);
  s += Define("HV_PSI_BINDING", PsiBinding);
  s += Define("HV_FRAGMENTS_BINDING", FragmentsBinding);
  s += Define("HV_COUNTERS_BINDING", CountersBinding);
  s += Define("HV_TABLE_BINDING", TableBinding);
  s += Define("HV_COUNTER_CROSSINGS", Crossings);
  s += Define("HV_COUNTER_LOST_RAYS", LostRays);
  s += Define("HV_COUNTER_TRUNCATED_PIXELS", TruncatedPixels);
  s += Define("HV_COUNTER_STEP_LIMIT_HITS", StepLimitHits);
  s += Define("HV_COUNTER_RESCUED_STEPS", RescuedSteps);
  s += Define("HV_COUNTER_CELL_SEGMENTS", CellSegments);
  s += Define("HV_COUNTER_SUSPENDED_RAYS", SuspendedRays);
  s += Define("HV_COUNTER_DEFERRED_RAYS", DeferredRays);
  s += Define("HV_COUNTER_WALKED_RAYS", WalkedRays);
  s += Define("HV_COUNTER_FULL_VARIANT_RAYS", FullVariantRays);
  s += Define("HV_WORK_GROUP_EDGE", kWorkGroupEdge);
  s += Define("HV_COUNTER_INTEGRATED_PIECES", IntegratedPieces);
  s += Define("HV_COUNTER_PATCH_TESTS", PatchTests);
  s += Define("HV_COUNTER_TRANSFER_FUNCTION_READS", TransferFunctionReads);
  s += Define("HV_COUNTER_PSI_TABLE_READS", PsiTableReads);
  s += Define("HV_COUNTER_MAPPED_POINTS", MappedPoints);
  s += Define("HV_COUNTER_COVERED_PIXELS", CoveredPixels);
  s += Define("HV_RAY_STATE_BINDING", RayStateBinding);
  s += Define("HV_ACTIVE_RAYS_IN_BINDING", ActiveRaysInBinding);
  s += Define("HV_ACTIVE_RAYS_OUT_BINDING", ActiveRaysOutBinding);
  return s;
}

bool vtkHexVolumeRayCastPasses::SetContext(vtkRenderer* ren, std::string& error)
{
  auto* window = vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow());
  if (!window)
  {
    error = "an OpenGL render window is needed.";
    return false;
  }
  if (this->Context != window)
  {
    // The objects of the previous window go with its context pushed (the callback).
    this->Callback->Release();
    this->Release();
    this->Context = window;
    this->Callback->RegisterGraphicsResources(window);
    this->SupportError.clear();
    this->Supported = IsSupported(window, this->SupportError);
    GLint64 maxBlock = 0, maxTexels = 0;
    GLint bindings = 0, computeBlocks = 0, fragmentBlocks = 0, vertexBlocks = 0, geometryBlocks = 0;
    GLint dedicatedKiB = 0;
    if (this->Supported)
    {
      glGetInteger64v(GL_MAX_SHADER_STORAGE_BLOCK_SIZE, &maxBlock);
      glGetInteger64v(GL_MAX_TEXTURE_BUFFER_SIZE, &maxTexels);
      glGetIntegerv(GL_MAX_SHADER_STORAGE_BUFFER_BINDINGS, &bindings);
      glGetIntegerv(GL_MAX_COMPUTE_SHADER_STORAGE_BLOCKS, &computeBlocks);
      glGetIntegerv(GL_MAX_FRAGMENT_SHADER_STORAGE_BLOCKS, &fragmentBlocks);
      glGetIntegerv(GL_MAX_VERTEX_SHADER_STORAGE_BLOCKS, &vertexBlocks);
      glGetIntegerv(GL_MAX_GEOMETRY_SHADER_STORAGE_BLOCKS, &geometryBlocks);
      // OpenGL has no query for the memory of the GPU; NVIDIA's extension says it, and
      // elsewhere an allocation that does not fit says GL_OUT_OF_MEMORY.
      if (glewIsSupported("GL_NVX_gpu_memory_info"))
      {
        glGetIntegerv(GL_GPU_MEMORY_INFO_DEDICATED_VIDMEM_NVX, &dedicatedKiB);
      }
    }
    this->MaxStorageBlockSize = maxBlock;
    this->MaxTextureBufferSize = maxTexels;
    this->MaxStorageBindings = bindings;
    this->MaxComputeStorageBlocks = computeBlocks;
    this->MaxFragmentStorageBlocks = fragmentBlocks;
    this->MaxVertexStorageBlocks = vertexBlocks;
    this->MaxGeometryStorageBlocks = geometryBlocks;
    this->DedicatedMemory = 1024LL * dedicatedKiB;
  }
  if (!this->Supported)
  {
    error = this->SupportError;
  }
  return this->Supported;
}

// (Re)allocate `buffer` with `bytes` bytes (at least one word: an empty buffer cannot
// be bound) and fill it from `data` when given; false when the GL ran out of memory.
bool vtkHexVolumeRayCastPasses::AllocateBuffer(GLuint& buffer, const void* data, size_t bytes)
{
  if (!buffer)
  {
    glGenBuffers(1, &buffer);
  }
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, buffer);
  const size_t size = std::max<size_t>(bytes, 4);
  glBufferData(GL_SHADER_STORAGE_BUFFER, static_cast<GLsizeiptr>(size), nullptr, GL_STATIC_DRAW);
  bool outOfMemory = false;
  for (GLenum e = glGetError(); e != GL_NO_ERROR; e = glGetError())
  {
    outOfMemory = outOfMemory || e == GL_OUT_OF_MEMORY;
  }
  if (data && bytes > 0 && !outOfMemory)
  {
    glBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, static_cast<GLsizeiptr>(bytes), data);
  }
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
  return !outOfMemory;
}

void vtkHexVolumeRayCastPasses::UploadBuffer(int binding, const void* data, size_t bytes)
{
  AllocateBuffer(this->Buffers[binding], data, bytes);
  this->BufferBytes[binding] = std::max<size_t>(bytes, 4);
}

int vtkHexVolumeRayCastPasses::GetMeshBlockBudget(bool resolve, Stages stages) const
{
  int budget = 0;
  if (resolve)
  {
    budget = stages.ComputeResolve ? this->MaxComputeStorageBlocks - kComputeResolveSharedBlocks
                                   : this->MaxFragmentStorageBlocks - kFragmentStageSharedBlocks;
  }
  else
  {
    budget = std::min(this->MaxFragmentStorageBlocks,
               stages.GeometryBoundary ? this->MaxGeometryStorageBlocks : this->MaxVertexStorageBlocks) -
      kFragmentStageSharedBlocks;
  }
  return std::max(0, budget);
}

int vtkHexVolumeRayCastPasses::GetNumberOfMeshBlocks() const
{
  int blocks = 0;
  for (const MeshArray& a : this->MeshArrays)
  {
    blocks += static_cast<int>(a.Buffers.size());
  }
  return blocks;
}

size_t vtkHexVolumeRayCastPasses::GetMeshBytes() const
{
  size_t bytes = 0;
  for (const MeshArray& a : this->MeshArrays)
  {
    for (size_t b : a.BlockBytes)
    {
      bytes += b;
    }
  }
  return bytes;
}

size_t vtkHexVolumeRayCastPasses::GetLargestMeshBlock() const
{
  size_t largest = 0;
  for (const MeshArray& a : this->MeshArrays)
  {
    for (size_t b : a.BlockBytes)
    {
      largest = std::max(largest, b);
    }
  }
  return largest;
}

void vtkHexVolumeRayCastPasses::ReleaseMeshArrays()
{
  for (int i = 0; i < kMaxMeshArrays; ++i)
  {
    this->ReleaseMeshArray(i);
  }
}

void vtkHexVolumeRayCastPasses::ReleaseMeshArray(int array)
{
  MeshArray& a = this->MeshArrays[array];
  if (this->Context && !a.Buffers.empty())
  {
    glDeleteBuffers(static_cast<GLsizei>(a.Buffers.size()), a.Buffers.data());
  }
  this->DeleteView(a.View);
  if (!a.Buffers.empty())
  {
    ++this->MeshLayoutVersion;
  }
  a = MeshArray();
}

long long vtkHexVolumeRayCastPasses::StorageBlockLimit(long long cap) const
{
  const long long limit = this->MaxStorageBlockSize;
  return cap > 0 && (limit <= 0 || cap < limit) ? cap : limit;
}

bool vtkHexVolumeRayCastPasses::UploadMeshArray(int array, const char* name, const void* data, size_t records,
  size_t recordBytes, bool inResolve, bool inBoundary, long long cap, Stages stages, std::string& error)
{
  const long long bytes = static_cast<long long>(records * recordBytes);
  const long long limit = this->StorageBlockLimit(cap);
  // One block when it fits, as before; otherwise as many records per block as fit, a
  // constant of the shader variant (its division compiles to a multiplication).
  size_t blocks = 1;
  size_t perBlock = 0; // a single block: none needed (its shaders index it directly)
  if (limit > 0 && bytes > limit)
  {
    const long long fit = limit / static_cast<long long>(recordBytes);
    if (fit < 1)
    {
      error = std::string("The mesh's ") + name + " are " + std::to_string(recordBytes) +
        "-byte records, and storage blocks are limited to " + std::to_string(limit) + " bytes" +
        (cap > 0 && limit == cap ? " (MaximumBufferSize)." : " by this OpenGL.");
      this->ReleaseMeshArrays();
      return false;
    }
    perBlock = static_cast<size_t>(std::min<long long>(fit, 0x7fffffff));
    blocks = (records + perBlock - 1) / perBlock;
  }
  // The blocks each pass would declare (those of the arrays in it), and the binding
  // points of all, against the stages' limits.
  MeshArray& a = this->MeshArrays[array];
  const int sharedResolve = stages.ComputeResolve ? kComputeResolveSharedBlocks : kFragmentStageSharedBlocks;
  const std::string shared = " shared ones it declares";
  struct Limit
  {
    int Pass; // 0: resolve, 1: boundary, 2: binding points
    int Budget;
    std::string What;
  };
  const Limit limits[] = {
    { 0, this->GetMeshBlockBudget(true, stages),
      (stages.ComputeResolve ? "GL_MAX_COMPUTE_SHADER_STORAGE_BLOCKS " + std::to_string(this->MaxComputeStorageBlocks)
                             : "GL_MAX_FRAGMENT_SHADER_STORAGE_BLOCKS " + std::to_string(this->MaxFragmentStorageBlocks)) +
        " less the " + std::to_string(sharedResolve) + shared },
    { 1, this->GetMeshBlockBudget(false, stages),
      "GL_MAX_FRAGMENT_SHADER_STORAGE_BLOCKS " + std::to_string(this->MaxFragmentStorageBlocks) + " and " +
        (stages.GeometryBoundary ? "GL_MAX_GEOMETRY_SHADER_STORAGE_BLOCKS " + std::to_string(this->MaxGeometryStorageBlocks)
                                 : "GL_MAX_VERTEX_SHADER_STORAGE_BLOCKS " + std::to_string(this->MaxVertexStorageBlocks)) +
        " less the " + std::to_string(kFragmentStageSharedBlocks) + shared },
    { 2, this->MaxStorageBindings - static_cast<int>(NumberOfBindings),
      "GL_MAX_SHADER_STORAGE_BUFFER_BINDINGS " + std::to_string(this->MaxStorageBindings) + " less the " +
        std::to_string(static_cast<int>(NumberOfBindings)) + " shared ones" },
  };
  const char* passNames[] = { "resolve pass", "boundary pass", "passes" };
  for (const Limit& l : limits)
  {
    if ((l.Pass == 0 && !inResolve) || (l.Pass == 1 && !inBoundary))
    {
      continue;
    }
    long long needed = static_cast<long long>(blocks);
    for (int i = 0; i < kMaxMeshArrays; ++i)
    {
      const MeshArray& other = this->MeshArrays[i];
      if (i != array && (l.Pass == 2 || (l.Pass == 0 && other.InResolve) || (l.Pass == 1 && other.InBoundary)))
      {
        needed += static_cast<long long>(other.Buffers.size());
      }
    }
    if (needed > l.Budget)
    {
      error = std::string("The mesh needs ") + std::to_string(needed) + " storage blocks of at most " +
        std::to_string(limit) + " bytes in the " + passNames[l.Pass] + " (its " + name + " take " +
        std::to_string(bytes) + " bytes, in " + std::to_string(blocks) + "); this OpenGL lets it bind " +
        std::to_string(std::max(l.Budget, 0)) + " (" + l.What + ")" +
        (cap > 0 && limit == cap ? "; MaximumBufferSize is " + std::to_string(cap) + "." : ".");
      this->ReleaseMeshArrays();
      return false;
    }
  }
  long long total = static_cast<long long>(this->GetMeshBytes()) + bytes; // this array's old blocks go
  for (size_t b : a.BlockBytes)
  {
    total -= static_cast<long long>(b);
  }
  if (this->DedicatedMemory > 0 && total > this->DedicatedMemory)
  {
    error = "The mesh needs " + std::to_string(total) + " bytes of GPU memory; this GPU has " +
      std::to_string(this->DedicatedMemory) + ".";
    this->ReleaseMeshArrays();
    return false;
  }
  if (blocks != a.Buffers.size() || perBlock != a.RecordsPerBlock)
  {
    ++this->MeshLayoutVersion; // other binding points or block sizes: another variant
    if (this->Context && !a.Buffers.empty())
    {
      glDeleteBuffers(static_cast<GLsizei>(a.Buffers.size()), a.Buffers.data());
    }
    this->DeleteView(a.View);
    a.Buffers.assign(blocks, 0u);
    a.BlockBytes.assign(blocks, 0);
    a.RecordsPerBlock = perBlock;
  }
  a.InResolve = inResolve;
  a.InBoundary = inBoundary;
  for (size_t k = 0; k < blocks; ++k)
  {
    const size_t first = k * perBlock;
    const size_t n = blocks > 1 ? std::min(perBlock, records - first) : records;
    const char* from = data ? static_cast<const char*>(data) + first * recordBytes : nullptr;
    if (!AllocateBuffer(a.Buffers[k], from, n * recordBytes))
    {
      error = "The GPU could not allocate a " + std::to_string(n * recordBytes) + "-byte storage block of the mesh's " +
        name + " (GL_OUT_OF_MEMORY): the mesh needs at least " + std::to_string(total) + " bytes of GPU memory.";
      this->ReleaseMeshArrays();
      return false;
    }
    a.BlockBytes[k] = std::max<size_t>(n * recordBytes, 4);
  }
  return true;
}

std::string vtkHexVolumeRayCastPasses::MeshArrayDefinitions(int array, const char* name) const
{
  int first = NumberOfBindings;
  for (int i = 0; i < array; ++i)
  {
    first += static_cast<int>(this->MeshArrays[i].Buffers.size());
  }
  const MeshArray& a = this->MeshArrays[array];
  const std::string prefix = std::string("HV_") + name;
  return Define((prefix + "_BINDING").c_str(), first) + Define((prefix + "_TEXTURE").c_str(), a.View.Texture ? 1 : 0) +
    Define((prefix + "_BLOCKS").c_str(), static_cast<long long>(std::max<size_t>(a.Buffers.size(), 1))) +
    Define((prefix + "_RECORDS").c_str(), static_cast<long long>(a.RecordsPerBlock));
}

void vtkHexVolumeRayCastPasses::Upload(int binding, const void* data, size_t bytes)
{
  if (binding >= 0 && binding < NumberOfBindings && binding != FragmentsBinding && binding != CountersBinding)
  {
    this->UploadBuffer(binding, data, bytes);
  }
}

bool vtkHexVolumeRayCastPasses::SetMeshArrayTexture(
  int array, const char* sampler, unsigned int internalFormat, size_t texelBytes)
{
  MeshArray& a = this->MeshArrays[array];
  const bool fits = this->UseBufferTextures && this->Context && a.Buffers.size() == 1 && texelBytes > 0 &&
    static_cast<long long>(a.BlockBytes[0] / texelBytes) <= this->MaxTextureBufferSize;
  if (fits != (a.View.Texture != 0))
  {
    ++this->MeshLayoutVersion; // the shaders read the array the other way
  }
  if (!fits)
  {
    this->DeleteView(a.View);
    return false;
  }
  if (!a.View.Texture)
  {
    glGenTextures(1, &a.View.Texture);
  }
  a.View.Format = internalFormat;
  a.View.Sampler = sampler;
  return true;
}

bool vtkHexVolumeRayCastPasses::TablesFitTextures() const
{
  if (!this->UseBufferTextures)
  {
    return false;
  }
  for (int binding : { TransferFunctionBinding, PsiBinding, TableBinding })
  {
    if (static_cast<long long>(this->BufferBytes[binding] / sizeof(float)) > this->MaxTextureBufferSize)
    {
      return false;
    }
  }
  return true;
}

void vtkHexVolumeRayCastPasses::BindView(BufferView& view, unsigned int buffer, vtkShaderProgram* program)
{
  if (!view.Texture || !buffer || !program->IsUniformUsed(view.Sampler.c_str()))
  {
    return;
  }
  if (view.Unit < 0)
  {
    view.Unit = this->Context->GetTextureUnitManager()->Allocate();
    if (view.Unit < 0)
    {
      vtkGenericWarningMacro("No texture unit is left for " << view.Sampler << "; the image is wrong.");
      return;
    }
    // Attached here, on its own unit, so that no other unit's binding changes; again on
    // every frame, as the buffer may have been reallocated since.
    this->Context->GetState()->vtkglActiveTexture(GL_TEXTURE0 + view.Unit);
    glBindTexture(GL_TEXTURE_BUFFER, view.Texture);
    glTexBuffer(GL_TEXTURE_BUFFER, view.Format, buffer);
  }
  program->SetUniformi(view.Sampler.c_str(), view.Unit);
}

void vtkHexVolumeRayCastPasses::UnbindView(BufferView& view)
{
  if (view.Unit >= 0)
  {
    this->Context->GetState()->vtkglActiveTexture(GL_TEXTURE0 + view.Unit);
    glBindTexture(GL_TEXTURE_BUFFER, 0);
    this->Context->GetTextureUnitManager()->Free(view.Unit);
    view.Unit = -1;
  }
}

void vtkHexVolumeRayCastPasses::DeleteView(BufferView& view)
{
  if (this->Context && view.Texture)
  {
    glDeleteTextures(1, &view.Texture);
  }
  view = BufferView();
}

void vtkHexVolumeRayCastPasses::BindBuffers(vtkShaderProgram* program)
{
  for (int b = 0; b < NumberOfBindings; ++b)
  {
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, b, this->Buffers[b]);
  }
  GLuint binding = NumberOfBindings;
  for (const MeshArray& a : this->MeshArrays)
  {
    for (GLuint buffer : a.Buffers)
    {
      glBindBufferBase(GL_SHADER_STORAGE_BUFFER, binding++, buffer);
    }
  }
  glBindImageTexture(0, this->HeadTexture, 0, GL_FALSE, 0, GL_READ_WRITE, GL_R32UI);
  for (MeshArray& a : this->MeshArrays)
  {
    this->BindView(a.View, a.Buffers.size() == 1 ? a.Buffers[0] : 0u, program);
  }
  // The views the hexahedral resolve reads (HV_TABLE_TEXTURES); the other shaders
  // declare none of these samplers and read the storage buffers.
  const int tables[] = { TransferFunctionBinding, PsiBinding, TableBinding };
  const char* samplers[] = { "TFNodesTexture", "PsiTableTexture", "VisibleCellsTexture" };
  const GLenum formats[] = { GL_R32F, GL_R32F, GL_R32UI };
  for (int k = 0; k < 3; ++k)
  {
    BufferView& view = this->TableViews[k];
    if (!view.Texture && this->Buffers[tables[k]])
    {
      glGenTextures(1, &view.Texture);
      view.Format = formats[k];
      view.Sampler = samplers[k];
    }
    this->BindView(view, this->Buffers[tables[k]], program);
  }
}

void vtkHexVolumeRayCastPasses::UnbindBuffers()
{
  for (MeshArray& a : this->MeshArrays)
  {
    this->UnbindView(a.View);
  }
  for (BufferView& view : this->TableViews)
  {
    this->UnbindView(view);
  }
  const int bindings = NumberOfBindings + this->GetNumberOfMeshBlocks();
  for (int b = 0; b < bindings; ++b)
  {
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, b, 0);
  }
  glBindImageTexture(0, 0, 0, GL_FALSE, 0, GL_READ_WRITE, GL_R32UI);
}

void vtkHexVolumeRayCastPasses::ReleaseDepth()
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

// A blit, as vtkOpenGLGPUVolumeRayCastMapper does: it resolves a multisampled
// framebuffer, which glCopyTexSubImage2D refuses. A depth blit needs identical
// formats, so the texture takes the format of the framebuffer being drawn.
void vtkHexVolumeRayCastPasses::CaptureDepth(int x0, int y0, int width, int height)
{
  vtkOpenGLState* state = this->Context->GetState();
  if (this->DepthSize[0] != width || this->DepthSize[1] != height)
  {
    this->ReleaseDepth();
    this->DepthTexture = vtkSmartPointer<vtkTextureObject>::New();
    this->DepthTexture->SetContext(this->Context);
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
    this->DepthColorTexture->SetContext(this->Context);
    this->DepthColorTexture->Allocate2D(width, height, 4, VTK_UNSIGNED_CHAR);
    this->DepthFramebuffer = vtkSmartPointer<vtkOpenGLFramebufferObject>::New();
    this->DepthFramebuffer->SetContext(this->Context);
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
  state->vtkglBlitFramebuffer(x0, y0, x0 + width, y0 + height, 0, 0, width, height, GL_DEPTH_BUFFER_BIT, GL_NEAREST);
  state->PopDrawFramebufferBinding();
}

bool vtkHexVolumeRayCastPasses::ReadyPrograms(
  const Shaders& shaders, const std::string& definitions, ProgramPair*& programs, std::string& error, bool resolveOnly)
{
  vtkOpenGLShaderCache* cache = this->Context->GetShaderCache();
  auto found = this->Programs.find(definitions);
  if (found == this->Programs.end())
  {
    // A variant not seen on this context: compose, compile and link it once.
    auto compose = [&definitions](const std::string& source) {
      return source.empty() ? source : definitions + source;
    };
    ProgramPair pair;
    if (!shaders.BoundaryFS.empty() && !resolveOnly)
    {
      pair.Boundary = cache->ReadyShaderProgram(compose(shaders.BoundaryVS).c_str(),
        compose(shaders.BoundaryFS).c_str(), compose(shaders.BoundaryGS).c_str());
      if (!pair.Boundary)
      {
        error = "the boundary-pass shaders did not compile";
        return false;
      }
    }
    if (!shaders.ResolveCS.empty())
    {
      ComputeProgram* compute = ComputeProgram::New();
      if (!compute->Build(compose(shaders.ResolveCS), error))
      {
        compute->Delete();
        return false;
      }
      pair.Resolve = compute;
      pair.Compute = true;
    }
    else
    {
      pair.Resolve =
        cache->ReadyShaderProgram(compose(shaders.ResolveVS).c_str(), compose(shaders.ResolveFS).c_str(), "");
    }
    if (!pair.Resolve)
    {
      error = "the resolve-pass shaders did not compile";
      return false;
    }
    found = this->Programs.emplace(definitions, pair).first;
  }
  programs = &found->second;
  return true;
}

bool vtkHexVolumeRayCastPasses::Render(vtkRenderer* ren, const Shaders& shaders, const std::string& definitions,
  unsigned int boundaryMode, long long boundaryVertices, bool useDepth,
  const std::function<void(vtkShaderProgram*)>& setUniforms, std::string& error)
{
  vtkOpenGLRenderWindow* renWin = this->Context;
  std::fill(std::begin(this->QueryIssued), std::end(this->QueryIssued), false);
  this->PassTimes.fill(0.0);
  int width = 0, height = 0, x0 = 0, y0 = 0;
  ren->GetTiledSizeAndOrigin(&width, &height, &x0, &y0);
  if (width < 1 || height < 1)
  {
    return true;
  }
  const bool lists = !shaders.BoundaryFS.empty();
  ProgramPair* programs = nullptr;
  if (!this->ReadyPrograms(shaders, definitions, programs, error))
  {
    return false;
  }
  ProgramPair* firstPrograms = nullptr;
  if (!this->FirstDispatchDefinitions.empty() && !shaders.ResolveCS.empty() &&
    !this->ReadyPrograms(shaders, this->FirstDispatchDefinitions, firstPrograms, error, true))
  {
    return false;
  }
  if (lists)
  {
    ResizeImage(this->HeadTexture, this->HeadSize, width, height, GL_R32UI);
  }
  // The resumable resolve's result image (made here, before any texture unit is given
  // to the depth copy: a raw bind below would unbind it behind vtkOpenGLState's back).
  if (!shaders.ResolveCS.empty())
  {
    ResizeImage(this->ResultTexture, this->ResultSize, width, height, GL_RGBA32F);
  }
  const long long wanted = std::max<long long>(4LL * width * height, 1 << 16);
  if (lists && this->FragmentCapacity < wanted)
  {
    this->FragmentCapacity = wanted;
    this->UploadBuffer(FragmentsBinding, nullptr, static_cast<size_t>(this->FragmentCapacity) * 3 * sizeof(GLuint));
  }
  if (!this->Buffers[CountersBinding])
  {
    this->UploadBuffer(CountersBinding, nullptr, NumberOfCounters * sizeof(GLuint));
  }
  if (!this->VertexArray)
  {
    glGenVertexArrays(1, &this->VertexArray);
  }
  if (useDepth)
  {
    this->CaptureDepth(x0, y0, width, height);
  }
  const float viewport[4] = { float(x0), float(y0), float(width), float(height) };
  auto prepare = [&](vtkShaderProgram* program) {
    program->SetUniform4f("Viewport", viewport);
    program->SetUniformi("FragmentCapacity", static_cast<int>(std::min<long long>(this->FragmentCapacity, 0x7fffffff)));
    setUniforms(program);
  };

  vtkOpenGLState* state = renWin->GetState();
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

  // Boundary pass (none for a mapper without one); repeated once with a larger list
  // if it overflowed. Profiled, its time includes the retry and the counter read.
  if (lists)
  {
    this->BeginPass(BoundaryPass);
  }
  for (int attempt = 0; attempt < 2 && lists; ++attempt)
  {
    const GLuint zeros[NumberOfCounters] = {};
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, this->Buffers[CountersBinding]);
    glBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, sizeof(zeros), zeros);
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
    const GLuint zero = 0;
    glClearTexImage(this->HeadTexture, 0, GL_RED_INTEGER, GL_UNSIGNED_INT, &zero);
    vtkShaderProgram* boundary = renWin->GetShaderCache()->ReadyShaderProgram(programs->Boundary);
    if (!boundary)
    {
      this->EndPass();
      error = "the boundary-pass shaders did not compile";
      return false;
    }
    prepare(boundary);
    this->BindBuffers(boundary);
    state->vtkglColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    state->vtkglDisable(GL_BLEND);
    // Fragments where the pixel centre is covered (the ray the shader intersects),
    // not where some multisample position is.
    state->vtkglDisable(GL_MULTISAMPLE);
    glBindVertexArray(this->VertexArray);
    glDrawArrays(boundaryMode, 0, static_cast<GLsizei>(boundaryVertices));
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT);
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, this->Buffers[CountersBinding]);
    glGetBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, sizeof(GLuint) * NumberOfCounters, this->Counters.data());
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
    if (this->Counters[Crossings] <= this->FragmentCapacity)
    {
      break;
    }
    this->FragmentCapacity = static_cast<long long>(this->Counters[Crossings]) * 5 / 4 + 1024;
    const long long most = this->MaxStorageBlockSize / (3 * static_cast<long long>(sizeof(GLuint)));
    if (most > 0 && this->FragmentCapacity > most)
    {
      this->FragmentCapacity = most; // some crossings will be dropped; the count says so
    }
    this->UploadBuffer(FragmentsBinding, nullptr, static_cast<size_t>(this->FragmentCapacity) * 3 * sizeof(GLuint));
  }
  if (lists)
  {
    this->EndPass();
  }

  // Resolve pass: walk, integrate, composite over what is already drawn.
  this->Dispatches = 0;
  this->Bands = 0;
  if (!shaders.ResolveCS.empty())
  {
    if (useDepth)
    {
      this->DepthTexture->Activate();
    }
    this->BeginPass(ResolvePass);
    const bool resolved = this->ResolveResumable(static_cast<ComputeProgram*>(programs->Resolve),
      firstPrograms ? static_cast<ComputeProgram*>(firstPrograms->Resolve) : nullptr, width, height,
      [&](vtkShaderProgram* program) {
        prepare(program);
        program->SetUniformi("UseDepthTexture", useDepth ? 1 : 0);
        if (useDepth)
        {
          program->SetUniformi("DepthTexture", this->DepthTexture->GetTextureUnit());
        }
      },
      error);
    this->EndPass();
    if (useDepth)
    {
      this->DepthTexture->Deactivate();
    }
    if (!resolved)
    {
      this->UnbindBuffers();
      return false;
    }
    state->vtkglColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    state->vtkglEnable(GL_BLEND);
    state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    vtkShaderProgram* composite = renWin->GetShaderCache()->ReadyShaderProgram(this->Composite);
    if (!composite)
    {
      error = "the composite-pass shaders did not compile";
      return false;
    }
    composite->SetUniform4f("Viewport", viewport);
    composite->SetUniformi("SampleSpacing", this->SampleSpacing);
    glBindImageTexture(1, this->ResultTexture, 0, GL_FALSE, 0, GL_READ_ONLY, GL_RGBA32F);
    glBindVertexArray(this->VertexArray);
    this->BeginPass(CompositePass);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    this->EndPass();
    glBindVertexArray(0);
    glBindImageTexture(1, 0, 0, GL_FALSE, 0, GL_READ_ONLY, GL_RGBA32F);
  }
  else
  {
    vtkShaderProgram* resolve = renWin->GetShaderCache()->ReadyShaderProgram(programs->Resolve);
    if (!resolve)
    {
      error = "the resolve-pass shaders did not compile";
      return false;
    }
    prepare(resolve);
    resolve->SetUniformi("UseDepthTexture", useDepth ? 1 : 0);
    if (useDepth)
    {
      this->DepthTexture->Activate();
      resolve->SetUniformi("DepthTexture", this->DepthTexture->GetTextureUnit());
    }
    this->BindBuffers(resolve);
    state->vtkglColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    state->vtkglEnable(GL_BLEND);
    state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    glBindVertexArray(this->VertexArray);
    this->BeginPass(ResolvePass);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    this->EndPass();
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT);
    glBindVertexArray(0);
    if (useDepth)
    {
      this->DepthTexture->Deactivate();
    }
  }
  this->ReadCounters();
  this->Counters[DeferredRays] = this->FrameDeferredRays; // the frame's, not its last dispatch's
  this->UnbindBuffers();
  this->ReadPassTimes();
  vtkOpenGLStaticCheckErrorMacro("failed after the ray-casting passes");
  return true;
}

// One GL_TIME_ELAPSED query per pass, only when profiling: finishing each pass and
// waiting for the results stalls the pipeline, which an ordinary frame must not do.
// Queries of this target cannot nest, so the passes are timed one after the other.
void vtkHexVolumeRayCastPasses::BeginPass(int pass)
{
  if (!this->Profile)
  {
    return;
  }
  if (!this->Queries[pass])
  {
    glGenQueries(1, &this->Queries[pass]);
  }
  // What came before (the scene's own draws, the depth copy) is not this pass's time.
  glFinish();
  glBeginQuery(GL_TIME_ELAPSED, this->Queries[pass]);
  this->QueryIssued[pass] = true;
}

void vtkHexVolumeRayCastPasses::EndPass()
{
  if (this->Profile)
  {
    // Finished inside the query: a renderer that defers the work to a flush (llvmpipe
    // rasterizes a draw only then) would otherwise end the query before the pass ran
    // (the composite draw measured 50 us instead of 0.6 ms at 512x512 there).
    glFinish();
    glEndQuery(GL_TIME_ELAPSED);
  }
}

// After the frame's last pass (the counters have been read, so the GPU is done or
// nearly): wait for each query issued this frame.
void vtkHexVolumeRayCastPasses::ReadPassTimes()
{
  for (int pass = 0; pass < NumberOfPasses; ++pass)
  {
    GLuint64 ns = 0;
    if (this->QueryIssued[pass])
    {
      glGetQueryObjectui64v(this->Queries[pass], GL_QUERY_RESULT, &ns);
    }
    this->PassTimes[pass] = 1e-9 * static_cast<double>(ns);
  }
}

void vtkHexVolumeRayCastPasses::ReadCounters()
{
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, this->Buffers[CountersBinding]);
  glGetBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, sizeof(GLuint) * NumberOfCounters, this->Counters.data());
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
}

// The resolve as compute dispatches, band by band of rows (a band's ray states fit one
// storage block). The first dispatch of a band starts every pixel's ray; each takes at
// most kStepsPerDispatch steps and suspends the rays it has not finished, which the
// next dispatch resumes, until none is left. With a first-dispatch variant (`first`,
// SetFirstDispatchDefinitions) that variant runs these dispatches, and the rays it
// defers are gathered and then resumed by `resolve` the same way. The finished rays are
// in ResultTexture.
bool vtkHexVolumeRayCastPasses::ResolveResumable(ComputeProgram* resolve, ComputeProgram* first, int width,
  int height, const std::function<void(vtkShaderProgram*)>& prepare, std::string& error)
{
  // The rays are those of the coarse grid of samples (one per pixel at spacing 1);
  // the state buffers, sized for full resolution, hold them all the same.
  const int spacing = this->SampleSpacing;
  width = (width + spacing - 1) / spacing;
  height = (height + spacing - 1) / spacing;
  const long long rowBytes = static_cast<long long>(kRayStateBytes) * width;
  long long rows = height;
  const long long limit = this->StorageBlockLimit(this->RayStateCap);
  if (limit > 0)
  {
    rows = std::max<long long>(1, std::min<long long>(height, limit / rowBytes));
  }
  const size_t rays = static_cast<size_t>(rows) * static_cast<size_t>(width);
  if (this->BufferBytes[RayStateBinding] < rays * kRayStateBytes)
  {
    this->UploadBuffer(RayStateBinding, nullptr, rays * kRayStateBytes);
    this->UploadBuffer(ActiveRaysInBinding, nullptr, rays * sizeof(GLuint));
    this->UploadBuffer(ActiveRaysOutBinding, nullptr, rays * sizeof(GLuint));
  }
  if (first && this->DeferredRaysBytes < rays * sizeof(GLuint))
  {
    if (!AllocateBuffer(this->DeferredRaysBuffer, nullptr, rays * sizeof(GLuint)))
    {
      error = "could not allocate the list of deferred rays";
      return false;
    }
    this->DeferredRaysBytes = rays * sizeof(GLuint);
  }
  if (!this->Composite)
  {
    const std::string common = CommonDefinitions();
    this->Composite = this->Context->GetShaderCache()->ReadyShaderProgram(
      (common + vtkHexahedralRayCastResolveVS).c_str(), (common + vtkRayCastCompositeFS).c_str(), "");
    if (!this->Composite)
    {
      error = "the composite-pass shaders did not compile";
      return false;
    }
  }

  // The window's shader cache must not take this program for the one it bound last.
  this->Context->GetShaderCache()->ReleaseCurrentShader();
  // Each program gets the frame's uniforms once; the one in use those of its band.
  ComputeProgram* current = nullptr;
  auto use = [&](ComputeProgram* program) {
    if (program == current)
    {
      return;
    }
    if (current)
    {
      current->Unuse();
    }
    current = program;
    program->Use();
    prepare(program);
    program->SetUniformi("StepsPerDispatch", kStepsPerDispatch);
    program->SetUniformi("SampleSpacing", spacing);
    program->SetUniformi("RayCapacity", static_cast<int>(rays));
    this->BindBuffers(program);
    glBindImageTexture(1, this->ResultTexture, 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA32F);
  };
  const GLuint zeros[2] = { 0, 0 };
  static_assert(DeferredRays == SuspendedRays + 1, "the two counters are reset and read together");
  const GLintptr suspendedOffset = SuspendedRays * sizeof(GLuint);
  GLuint deferred = 0; // the band's, listed in DeferredRaysBuffer
  unsigned int frameDeferred = 0;
  auto dispatch = [&](GLuint groupsX, GLuint groupsY) {
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, this->Buffers[CountersBinding]);
    glBufferSubData(GL_SHADER_STORAGE_BUFFER, suspendedOffset, sizeof(zeros), zeros);
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
    glDispatchCompute(groupsX, groupsY, 1);
    ++this->Dispatches;
    glMemoryBarrier(
      GL_SHADER_STORAGE_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT);
    GLuint counts[2] = { 0, 0 }; // suspended, deferred
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, this->Buffers[CountersBinding]);
    glGetBufferSubData(GL_SHADER_STORAGE_BUFFER, suspendedOffset, sizeof(counts), counts);
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
    if (counts[1] > 0)
    {
      // Listed from the end of ActiveRaysOut down (DeferRay): appended to the band's.
      glBindBuffer(GL_COPY_READ_BUFFER, this->Buffers[ActiveRaysOutBinding]);
      glBindBuffer(GL_COPY_WRITE_BUFFER, this->DeferredRaysBuffer);
      glCopyBufferSubData(GL_COPY_READ_BUFFER, GL_COPY_WRITE_BUFFER, (rays - counts[1]) * sizeof(GLuint),
        deferred * sizeof(GLuint), counts[1] * sizeof(GLuint));
      glBindBuffer(GL_COPY_READ_BUFFER, 0);
      glBindBuffer(GL_COPY_WRITE_BUFFER, 0);
      glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
      deferred += counts[1];
      frameDeferred += counts[1];
    }
    return counts[0];
  };
  const GLuint perGroup = kWorkGroupEdge * kWorkGroupEdge;
  // Every ray ends (its walks are bounded by MaxSteps, its crossings by the list), so
  // this bound is only a guard against a shader that would not.
  const int maxDispatches = 1 << 16;
  bool finished = true;
  // Dispatches of the program in use while the last left rays suspended.
  auto resume = [&](GLuint active) {
    current->SetUniformi("Resuming", 1);
    while (active > 0 && (finished = this->Dispatches < maxDispatches))
    {
      std::swap(this->Buffers[ActiveRaysInBinding], this->Buffers[ActiveRaysOutBinding]);
      glBindBufferBase(GL_SHADER_STORAGE_BUFFER, ActiveRaysInBinding, this->Buffers[ActiveRaysInBinding]);
      glBindBufferBase(GL_SHADER_STORAGE_BUFFER, ActiveRaysOutBinding, this->Buffers[ActiveRaysOutBinding]);
      current->SetUniformi("ActiveRays", static_cast<int>(active));
      active = dispatch((active + perGroup - 1) / perGroup, 1);
    }
  };
  for (long long firstRow = 0; firstRow < height && finished; firstRow += rows)
  {
    const int bandRows = static_cast<int>(std::min<long long>(rows, height - firstRow));
    const int band[2] = { static_cast<int>(firstRow), bandRows };
    use(first ? first : resolve);
    current->SetUniform2i("Band", band);
    current->SetUniformi("Resuming", 0);
    ++this->Bands;
    deferred = 0;
    resume(dispatch((width + kWorkGroupEdge - 1) / kWorkGroupEdge, (bandRows + kWorkGroupEdge - 1) / kWorkGroupEdge));
    if (deferred > 0 && finished)
    {
      // The deferred rays, resumed by the full variant from the list gathered.
      use(resolve);
      current->SetUniform2i("Band", band);
      current->SetUniformi("Resuming", 1);
      current->SetUniformi("ActiveRays", static_cast<int>(deferred));
      glBindBufferBase(GL_SHADER_STORAGE_BUFFER, ActiveRaysInBinding, this->DeferredRaysBuffer);
      resume(dispatch((deferred + perGroup - 1) / perGroup, 1));
      glBindBufferBase(GL_SHADER_STORAGE_BUFFER, ActiveRaysInBinding, this->Buffers[ActiveRaysInBinding]);
    }
  }
  this->FrameDeferredRays = frameDeferred;
  glBindImageTexture(1, 0, 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA32F);
  current->Unuse();
  if (!finished)
  {
    error = "the resolve pass stopped after " + std::to_string(maxDispatches) + " dispatches with rays left";
    return false;
  }
  return true;
}

void vtkHexVolumeRayCastPasses::Release()
{
  // Without a context (the window is gone) its objects went with it: forget the names.
  // The programs belong to the window's shader cache, which releases them itself,
  // but for the compute programs, which are this object's.
  for (auto& variant : this->Programs)
  {
    if (variant.second.Compute)
    {
      auto* compute = static_cast<ComputeProgram*>(variant.second.Resolve);
      compute->Free(this->Context != nullptr);
      compute->Delete();
    }
  }
  this->Programs.clear();
  this->Composite = nullptr;
  this->ReleaseMeshArrays();
  for (BufferView& view : this->TableViews)
  {
    this->DeleteView(view);
  }
  if (this->Context)
  {
    for (GLuint b : this->Buffers)
    {
      if (b)
      {
        glDeleteBuffers(1, &b);
      }
    }
    if (this->DeferredRaysBuffer)
    {
      glDeleteBuffers(1, &this->DeferredRaysBuffer);
    }
    for (GLuint texture : { this->HeadTexture, this->ResultTexture })
    {
      if (texture)
      {
        glDeleteTextures(1, &texture);
      }
    }
    if (this->VertexArray)
    {
      glDeleteVertexArrays(1, &this->VertexArray);
    }
    for (GLuint query : this->Queries)
    {
      if (query)
      {
        glDeleteQueries(1, &query);
      }
    }
    this->ReleaseDepth();
  }
  std::fill(std::begin(this->Queries), std::end(this->Queries), 0u);
  std::fill(std::begin(this->QueryIssued), std::end(this->QueryIssued), false);
  std::fill(std::begin(this->Buffers), std::end(this->Buffers), 0u);
  this->DeferredRaysBuffer = 0;
  this->DeferredRaysBytes = 0;
  this->HeadTexture = 0;
  this->ResultTexture = 0;
  this->ResultSize[0] = this->ResultSize[1] = 0;
  this->VertexArray = 0;
  this->DepthTexture = nullptr;
  this->DepthColorTexture = nullptr;
  this->DepthFramebuffer = nullptr;
  std::fill(std::begin(this->BufferBytes), std::end(this->BufferBytes), 0);
  this->HeadSize[0] = this->HeadSize[1] = 0;
  this->DepthSize[0] = this->DepthSize[1] = 0;
  this->FragmentCapacity = 0;
  this->Context = nullptr;
}

std::string vtkHexVolumeRayCastPasses::NoScalarsMessage(int arrayAccessMode, const char* arrayName)
{
  std::string message = "The input has no scalars to render";
  if (arrayAccessMode == VTK_GET_ARRAY_BY_NAME && arrayName)
  {
    message += std::string(" (no array named '") + arrayName + "')";
  }
  return message + ".";
}

std::string vtkHexVolumeRayCastPasses::ExpandShader(const char* source, const char* tag, const char* common)
{
  std::string s = source;
  if (tag && common)
  {
    vtkShaderProgram::Substitute(s, tag, common);
  }
  vtkShaderProgram::Substitute(s, "//VTK::RayCastStorageCommon::Dec", vtkRayCastStorageCommon);
  vtkShaderProgram::Substitute(s, "//VTK::RayCastListCommon::Dec", vtkRayCastListCommon);
  vtkShaderProgram::Substitute(s, "//VTK::RayCastResumeCommon::Dec", vtkRayCastResumeCommon);
  vtkShaderProgram::Substitute(s, "//VTK::HexVolumeNumerics::Dec", vtkHexVolumeNumericsGLSL);
  return s;
}
