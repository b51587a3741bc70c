/**
 * @class   vtkHexVolumeRayCastPasses
 * @brief   The two GPU passes shared by HexVolume's mesh ray casters (internal).
 *
 * vtkHexahedralRayCastMapper and vtkTetrahedralRayCastMapper both cast rays through an
 * unstructured mesh in two passes:
 * 1. boundary pass: the boundary faces are drawn (one point each, expanded by a
 *    geometry shader, or triangles), and the fragment shader appends every crossing of
 *    the pixel's ray with the mesh boundary to a per-pixel list (shader storage buffer,
 *    heads in an r32ui image, an atomic counter);
 * 2. resolve pass: per pixel the ray is walked through the mesh from its crossings and
 *    integrated, stopping at the depth of opaque geometry, and composited over what is
 *    already drawn (premultiplied "over"). Either one triangle covering the viewport
 *    (a fragment resolve: the tetrahedral mapper), or resumable compute dispatches (the
 *    hexahedral mapper: each invocation takes at most kStepsPerDispatch steps and
 *    suspends its ray; later dispatches resume the suspended rays until none is left;
 *    then one triangle composites the finished rays), so that no invocation runs long
 *    enough for a loop limiter or a GPU watchdog to cut it off.
 *
 * This class owns the GL objects of that machinery (storage buffers, the head image,
 * the depth copy, one linked program per shader variant) and runs the passes; the
 * mappers own their mesh data and shaders. The binding points, counter indices and
 * the GLSL version are defined here once and reach the shaders as `#define`s
 * (CommonDefinitions()): no number is written twice.
 *
 * GL lifetime follows VTK: SetContext() registers a resource-free callback with the
 * window, so a window finalised (or deleted) first releases the mapper's objects with
 * its context pushed; ReleaseContext() does the same from the mapper's side.
 */
#ifndef vtkHexVolumeRayCastPasses_h
#define vtkHexVolumeRayCastPasses_h

#include "vtkSmartPointer.h" // For the depth objects
#include "vtkWeakPointer.h"  // For the context

#include <algorithm>  // For std::max
#include <array>      // For the counters
#include <cstddef>    // For size_t
#include <functional> // For the uniform callback
#include <map>        // For the program cache
#include <memory>     // For the resource callback
#include <string>     // For the sources
#include <vector>     // For the mesh arrays

class vtkOpenGLFramebufferObject;
class vtkOpenGLRenderWindow;
class vtkRenderWindow;
class vtkRenderer;
class vtkShaderProgram;
class vtkTextureObject;
class vtkVolume;
class vtkWindow;

class vtkHexVolumeRayCastPasses
{
public:
  /// Shader storage binding points shared by the passes. A mapper's mesh arrays
  /// (UploadMeshArray) take the bindings from NumberOfBindings on, one per storage block.
  enum Binding
  {
    TransferFunctionBinding = 0,
    PsiBinding,
    FragmentsBinding,
    CountersBinding,
    TableBinding,         // a table built from the transfer function (control points, ...)
    RayStateBinding,      // resumable resolve: the suspended rays' state,
    ActiveRaysInBinding,  // the rays a dispatch resumes,
    ActiveRaysOutBinding, // and those it suspends
    NumberOfBindings
  };

  /// Mesh arrays a mapper may have (points, cells, neighbours, boundary, scalars, ...).
  static constexpr int kMaxMeshArrays = 6;
  /// Shared blocks a pass's shaders declare besides the mesh arrays (a std430 block
  /// counts against its stage's GL_MAX_*_SHADER_STORAGE_BLOCKS whether it is read or
  /// not): the compute resolve all of the above, the fragment resolve and the boundary
  /// pass all but the three ray-state buffers. What is left of a stage's limit is what
  /// the mesh arrays it declares may take.
  static constexpr int kComputeResolveSharedBlocks = NumberOfBindings;
  static constexpr int kFragmentStageSharedBlocks = NumberOfBindings - 3;

  /// The stages a mapper's passes run in: a compute resolve (else a fragment one), and
  /// a boundary pass that reads the mesh in a geometry shader (else in a vertex shader).
  struct Stages
  {
    bool ComputeResolve;
    bool GeometryBoundary;
  };

  /// The OpenGL version every pass needs (shader storage buffers, image atomics).
  static constexpr int kRequiredMajorVersion = 4;
  static constexpr int kRequiredMinorVersion = 3;

  enum Counter
  {
    Crossings = 0,
    LostRays,
    TruncatedPixels,
    StepLimitHits,
    CellSegments,
    SuspendedRays, // rays the last dispatch of a resumable resolve left to the next
    DeferredRays,  // rays the first variant left to the full one (SetFirstDispatchDefinitions):
                   // the last dispatch's on the GPU, the frame's after Render()
    RescuedSteps,  // walk steps that found their exit only with the relaxed test
    WalkedRays,    // rays that walked a cell in their first dispatch
    FullVariantRays, // rays with a segment in it that needed what only a full variant compiles
    // Counted only by a shader variant compiled with HV_PROFILE (SetProfile); zero
    // otherwise. Each invocation sums them locally and adds them once at its end.
    IntegratedPieces,      // (sub-)pieces integrated: rule applications, pre-integrations
    PatchTests,            // ray/bilinear-patch tests of the walk (faces tried for an exit)
    TransferFunctionReads, // floats read from the transfer-function nodes by the integration
    PsiTableReads,         // floats read from the psi table (4 per lookup)
    MappedPoints,          // ray points mapped back into a curved cell (error control's true path)
    CoveredPixels,         // pixels whose ray has at least one boundary crossing
    NumberOfCounters
  };

  /// The passes timed by SetProfile(true).
  enum Pass
  {
    BoundaryPass = 0,
    ResolvePass, // every compute dispatch of a resumable resolve, or the fragment resolve
    CompositePass, // the draw of a resumable resolve's finished rays (none otherwise)
    NumberOfPasses
  };

  /**
   * A mapper's shader sources, expanded once (ExpandShader), without `#version`. With
   * a ResolveCS the resolve pass is resumable compute dispatches (see Render()), and
   * ResolveVS/ResolveFS are not used.
   */
  struct Shaders
  {
    std::string BoundaryVS, BoundaryGS, BoundaryFS, ResolveVS, ResolveFS, ResolveCS;
  };

  /// The bytes of state a resumable resolve keeps per ray (RayStateBinding).
  static constexpr int kRayStateBytes = 80;
  /// Steps (cells walked, crossings looked at) one invocation of a resumable resolve
  /// takes before it suspends its ray. llvmpipe ends every loop of an invocation once
  /// its loops together have run 65535 iterations; a step runs a few dozen (the node
  /// crossings and Newton iterations of its integration, a list scan), so 64 steps
  /// stay far below that, and well within any GPU watchdog.
  static constexpr int kStepsPerDispatch = 64;
  /// Edge of a resumable resolve's work group (square tiles of rays; resumed rays are
  /// dispatched kWorkGroupEdge^2 to a group), #defined for the shader as HV_WORK_GROUP_EDGE.
  static constexpr int kWorkGroupEdge = 16;

  /**
   * A shader source with the declarations every pass shares substituted in
   * (//VTK::RayCastListCommon::Dec, //VTK::HexVolumeNumerics::Dec), and the mapper's
   * own (`tag` replaced by `common`) when given.
   */
  static std::string ExpandShader(const char* source, const char* tag = nullptr, const char* common = nullptr);

  /// "#define NAME VALUE\n".
  static std::string Define(const char* name, long long value);
  static std::string Define(const char* name, const std::string& value);
  /**
   * The `#version` line and the definitions every pass shares (binding points, counter
   * indices): the start of every program. A mapper appends its own definitions (its
   * bindings, flag bits, compiled features) and passes them to Render().
   */
  static std::string CommonDefinitions();

  /**
   * Whether `window` can run the passes (an OpenGL window with OpenGL 4.3 or later);
   * false with `error` set otherwise. Queries the window's context (pushed and
   * popped) when it is initialised; an uninitialised window is given the benefit of
   * the doubt, and Render() checks again.
   */
  static bool IsSupported(vtkRenderWindow* window, std::string& error);

  /// The error every mapper gives when vtkAbstractMapper::GetScalars finds nothing,
  /// naming the array asked for by name.
  static std::string NoScalarsMessage(int arrayAccessMode, const char* arrayName);

  /**
   * The camera for the shaders, computed in double: centred model coordinates (model
   * coordinates minus `center`, which keeps float precision for meshes far from the
   * origin) to NDC and back, and the linear part of model to world (lengths).
   */
  struct Camera
  {
    std::array<float, 16> ModelToNDC;
    std::array<float, 16> NDCToModel;
    std::array<float, 9> ModelToWorldLinear;
    Camera(vtkRenderer* ren, vtkVolume* vol, const double center[3]);
    void SetUniforms(vtkShaderProgram* program);
  };

  /**
   * `release` is called (with the context current) when the GL objects must go: the
   * window is finalised, or ReleaseContext() is called. It should call Release() and
   * forget what the mapper uploaded.
   */
  explicit vtkHexVolumeRayCastPasses(std::function<void(vtkWindow*)> release);
  ~vtkHexVolumeRayCastPasses();
  vtkHexVolumeRayCastPasses(const vtkHexVolumeRayCastPasses&) = delete;
  vtkHexVolumeRayCastPasses& operator=(const vtkHexVolumeRayCastPasses&) = delete;

  /**
   * Make the renderer's window the context of the GL objects (releasing those of
   * another one). Returns false, with `error` set, if it is no OpenGL window or lacks
   * OpenGL 4.3.
   */
  bool SetContext(vtkRenderer* ren, std::string& error);
  vtkOpenGLRenderWindow* GetContext() const { return this->Context; }
  /// Release through the window's resource callback (context pushed and popped);
  /// nothing to do without a context.
  void ReleaseContext();
  /// True while the resource callback is releasing (the `release` handler runs).
  bool IsReleasing() const;
  /**
   * For a mapper's ReleaseGraphicsResources(window): whether it should free its GL
   * objects now (then call Release()). A release not started by the callback is routed
   * through it (context pushed; the handler calls back), and then there is nothing
   * left to do here; a window other than the context is not this mapper's.
   */
  bool ReleaseRequested(vtkWindow* window);
  /// IsSupported, answered from the context's check when `window` is the context.
  bool CheckSupport(vtkRenderWindow* window, std::string& error) const;
  /// Largest shader storage buffer this context allows (bytes; 0 if unknown).
  long long GetMaxStorageBlockSize() const { return this->MaxStorageBlockSize; }

  /**
   * Upload mesh array `array` (0 .. kMaxMeshArrays - 1): `records` records of
   * `recordBytes` bytes, a record being what a shader reads together (a point, a cell's
   * ids). The resolve's shaders declare the arrays with `inResolve`, the boundary
   * pass's those with `inBoundary` (a mapper's shaders leave the others out, e.g. with
   * HV_RESOLVE_PASS), and only those count against the pass's block limit. An array
   * within the storage-block limit (this OpenGL's GL_MAX_SHADER_STORAGE_BLOCK_SIZE,
   * and `cap` bytes when cap > 0) is one block, as before; a larger one is split into
   * blocks of as many whole records as fit, bound at consecutive binding points. The arrays' blocks are bound in the order of the
   * arrays from NumberOfBindings on; MeshArrayDefinitions() tells a shader where.
   * Refused (false, every mesh array released, `error` naming the sizes) when the
   * blocks a pass declares would be more than its stages allow
   * (GL_MAX_*_SHADER_STORAGE_BLOCKS, less the shared blocks), when all of them would
   * need more binding points than the context has, or when the GPU cannot allocate them.
   */
  bool UploadMeshArray(int array, const char* name, const void* data, size_t records, size_t recordBytes,
    bool inResolve, bool inBoundary, long long cap, Stages stages, std::string& error);
  /**
   * Read mesh array `array` in the shaders through a buffer texture, the sampler
   * uniform `sampler`, texels of `internalFormat` (`texelBytes` each) over the array's
   * storage buffer (no copy): on llvmpipe a texel fetch costs a third of the
   * storage-buffer loads of the same data (docs/hexahedral-ray-casting.md, section 10).
   * Only an array of one block within GL_MAX_TEXTURE_BUFFER_SIZE texels gets one
   * (false otherwise: the shaders read the storage block); MeshArrayDefinitions() says
   * which (HV_<name>_TEXTURE). Call after UploadMeshArray.
   */
  bool SetMeshArrayTexture(int array, const char* sampler, unsigned int internalFormat, size_t texelBytes);
  /// Whether SetMeshArrayTexture and TablesFitTextures may say yes at all (default
  /// true; false: every array and table is read from storage, for comparison).
  void SetUseBufferTextures(bool use) { this->UseBufferTextures = use; }
  /// Whether the transfer function's nodes (TransferFunctionBinding), the psi table
  /// (PsiBinding) and the table (TableBinding), as uploaded, fit buffer textures
  /// (GL_MAX_TEXTURE_BUFFER_SIZE words): then a shader may read them through the
  /// samplers TFNodesTexture, PsiTableTexture (r32f) and VisibleCellsTexture (r32ui),
  /// which BindBuffers binds where a program uses them.
  bool TablesFitTextures() const;
  /// Release every mesh array (a mapper about to upload a new mesh).
  void ReleaseMeshArrays();
  /// Release mesh array `array` only (one a mapper no longer needs: its blocks, and
  /// the binding points after it, change).
  void ReleaseMeshArray(int array);
  /// "#define HV_<name>_BINDING first binding, _BLOCKS block count, _RECORDS records
  /// per block (0 for a single block, so that the mesh size makes no new variant)".
  std::string MeshArrayDefinitions(int array, const char* name) const;
  int GetMeshArrayBlocks(int array) const { return static_cast<int>(this->MeshArrays[array].Buffers.size()); }
  /// Storage blocks of all mesh arrays, the bytes they hold and the largest block.
  int GetNumberOfMeshBlocks() const;
  size_t GetMeshBytes() const;
  size_t GetLargestMeshBlock() const;
  bool HasMeshArrays() const { return this->GetNumberOfMeshBlocks() > 0; }
  /// Changes whenever a mesh array's block count or block size changes: the binding
  /// points and block sizes of the shaders, hence their variant.
  unsigned long GetMeshLayoutVersion() const { return this->MeshLayoutVersion; }
  /// Storage blocks the mesh arrays the resolve declares may take (`resolve`), or
  /// those the boundary pass declares.
  int GetMeshBlockBudget(bool resolve, Stages stages) const;

  /// Upload `bytes` bytes to the storage buffer of a binding (any but the fragments
  /// and the counters, which are the passes' own).
  void Upload(int binding, const void* data, size_t bytes);
  size_t GetBytes(int binding) const { return this->BufferBytes[binding]; }
  bool HasBuffer(int binding) const { return this->Buffers[binding] != 0; }

  /**
   * Run both passes in the renderer's viewport. `boundaryVertices` vertices are drawn in
   * the boundary pass as `boundaryMode` (GL_POINTS with a geometry shader, or
   * GL_TRIANGLES); without a boundary fragment shader there is no boundary pass (a
   * mapper that needs no crossing lists). The programs are `definitions` (starting
   * with CommonDefinitions()) followed by the sources; one linked program pair is kept
   * per distinct `definitions` (a shader variant), so a frame compiles, substitutes and
   * hashes nothing once its variant has been seen. `setUniforms` is called for each
   * program; the depth of what is drawn is captured first when `useDepth`. Returns
   * false, with `error` set, on a shader that does not compile.
   */
  bool Render(vtkRenderer* ren, const Shaders& shaders, const std::string& definitions, unsigned int boundaryMode,
    long long boundaryVertices, bool useDepth, const std::function<void(vtkShaderProgram*)>& setUniforms,
    std::string& error);
  /**
   * Image sample distance of the resumable resolve (default 1): rays are cast every
   * `spacing` pixels in x and y (through the pixel s * k + s / 2 of sample k, whose
   * crossing list is that ray's) into a corner of the result image, and the composite
   * pass interpolates them bilinearly to the viewport. Nothing is reallocated when it
   * changes (the full-resolution buffers hold the coarse grid). At 1 the resolve is the
   * per-pixel one. A fragment resolve ignores it (one ray per pixel).
   */
  void SetSampleSpacing(int spacing) { this->SampleSpacing = std::max(1, spacing); }
  /**
   * Largest storage block the resumable resolve's ray states may take, in bytes, below
   * this OpenGL's limit (0, the default: that limit alone). A viewport whose rays'
   * states exceed it is resolved in bands of rows, each band's rays in one block
   * (vtkMeshRayCastMapper::MaximumRayStateBufferSize).
   */
  void SetRayStateCap(long long bytes) { this->RayStateCap = std::max<long long>(0, bytes); }
  /**
   * Definitions of a lighter variant of the resumable resolve for the rays' first
   * dispatches (empty, the default: Render()'s program only). Where that variant meets
   * work only the full one (Render()'s definitions) compiles, it defers the ray at that
   * step (DeferRay, vtkRayCastResumeCommon.glsl) instead of suspending it; once the light
   * variant is done with a band, the full one resumes the deferred rays. On llvmpipe,
   * code a shader has costs every lane whether or not any takes it, so rays that never
   * need the rare code never pay for it. Both variants must store the same ray state.
   */
  void SetFirstDispatchDefinitions(const std::string& definitions) { this->FirstDispatchDefinitions = definitions; }
  const std::string& GetFirstDispatchDefinitions() const { return this->FirstDispatchDefinitions; }
  int GetSampleSpacing() const { return this->SampleSpacing; }
  /// Programs linked so far (one per shader variant seen since the context was set).
  int GetNumberOfPrograms() const { return static_cast<int>(this->Programs.size()); }
  /// Dispatches of the resumable resolve in the last Render() (0 without one), and
  /// the bands of rows the viewport was resolved in.
  int GetNumberOfDispatches() const { return this->Dispatches; }
  int GetNumberOfBands() const { return this->Bands; }

  /**
   * Profile the frames (default off): each pass is timed with a GL_TIME_ELAPSED
   * query, the pass finished (glFinish) before the query ends and the previous work
   * before it begins, and the queries read back at the end of Render(): stalls, which
   * is why it is optional.
   * The profile counters are counted by the mapper's HV_PROFILE shader variant, which
   * the mapper asks for with its definitions; this only times.
   */
  void SetProfile(bool profile) { this->Profile = profile; }
  bool GetProfile() const { return this->Profile; }
  /// GPU seconds of each pass of the last Render() (0 when not profiled, or not run).
  double GetPassTime(int pass) const { return this->PassTimes[pass]; }

  /// Counters read back after the last Render().
  const std::array<unsigned int, NumberOfCounters>& GetCounters() const { return this->Counters; }
  /// Zero the counters, for a frame that draws nothing (a transparent volume).
  void ClearCounters()
  {
    this->Counters.fill(0u);
    this->PassTimes.fill(0.0);
    this->Dispatches = this->Bands = 0;
  }
  /// Fragment capacity of the crossing list (grows with the need).
  long long GetFragmentCapacity() const { return this->FragmentCapacity; }

  /// Release every GL object (the context must be current: call it from the
  /// `release` handler, or use ReleaseContext()).
  void Release();

private:
  class ResourceCallback;
  class ComputeProgram;
  struct ProgramPair
  {
    vtkShaderProgram* Boundary = nullptr;
    vtkShaderProgram* Resolve = nullptr;
    bool Compute = false; // Resolve is a ComputeProgram, this object's (not the cache's)
  };
  /// The largest storage block allowed: this OpenGL's, or `cap` bytes where smaller
  /// (cap > 0); 0 where neither is known.
  long long StorageBlockLimit(long long cap) const;
  bool ReadyPrograms(const Shaders& shaders, const std::string& definitions, ProgramPair*& programs,
    std::string& error, bool resolveOnly = false);

  bool ResolveResumable(ComputeProgram* resolve, ComputeProgram* first, int width, int height,
    const std::function<void(vtkShaderProgram*)>& prepare, std::string& error);
  void ReadCounters();
  void BeginPass(int pass);
  void EndPass();
  void ReadPassTimes();
  void CaptureDepth(int x0, int y0, int width, int height);
  void ReleaseDepth();
  void BindBuffers(vtkShaderProgram* program);
  void UnbindBuffers();
  // A buffer texture over a storage buffer (the same memory), bound to a texture unit
  // of the window's while the passes run.
  struct BufferView
  {
    unsigned int Texture = 0;
    unsigned int Format = 0;
    std::string Sampler;
    int Unit = -1;
  };
  void BindView(BufferView& view, unsigned int buffer, vtkShaderProgram* program);
  void UnbindView(BufferView& view);
  void DeleteView(BufferView& view);
  void UploadBuffer(int binding, const void* data, size_t bytes);
  static bool AllocateBuffer(unsigned int& buffer, const void* data, size_t bytes);

  struct MeshArray
  {
    std::vector<unsigned int> Buffers; // one per storage block
    std::vector<size_t> BlockBytes;
    size_t RecordsPerBlock = 0; // 0: a single block
    bool InResolve = false;
    bool InBoundary = false;
    BufferView View; // over the single block (SetMeshArrayTexture)
  };

  vtkWeakPointer<vtkOpenGLRenderWindow> Context;
  std::unique_ptr<ResourceCallback> Callback;
  std::map<std::string, ProgramPair> Programs; // owned by the window's shader cache
  unsigned int Buffers[NumberOfBindings] = {};
  size_t BufferBytes[NumberOfBindings] = {};
  BufferView TableViews[3]; // the transfer function's, the psi table's, the table's
  MeshArray MeshArrays[kMaxMeshArrays];
  unsigned long MeshLayoutVersion = 0;
  unsigned int HeadTexture = 0;
  int HeadSize[2] = { 0, 0 };
  std::string FirstDispatchDefinitions;
  bool UseBufferTextures = true;
  unsigned int DeferredRaysBuffer = 0; // the band's deferred rays, gathered for the full variant
  size_t DeferredRaysBytes = 0;
  unsigned int FrameDeferredRays = 0;
  unsigned int ResultTexture = 0; // resumable resolve: the finished rays, rgba32f
  int ResultSize[2] = { 0, 0 };
  vtkShaderProgram* Composite = nullptr; // owned by the window's shader cache
  int SampleSpacing = 1;
  long long RayStateCap = 0;
  int Dispatches = 0;
  int Bands = 0;
  unsigned int VertexArray = 0;
  vtkSmartPointer<vtkTextureObject> DepthTexture;
  vtkSmartPointer<vtkTextureObject> DepthColorTexture;
  vtkSmartPointer<vtkOpenGLFramebufferObject> DepthFramebuffer;
  int DepthSize[2] = { 0, 0 };
  long long MaxStorageBlockSize = 0;
  long long MaxTextureBufferSize = 0; // GL_MAX_TEXTURE_BUFFER_SIZE, texels
  int MaxStorageBindings = 0;       // GL_MAX_SHADER_STORAGE_BUFFER_BINDINGS
  int MaxComputeStorageBlocks = 0;  // GL_MAX_COMPUTE_SHADER_STORAGE_BLOCKS
  int MaxFragmentStorageBlocks = 0; // GL_MAX_FRAGMENT_SHADER_STORAGE_BLOCKS
  int MaxVertexStorageBlocks = 0;   // GL_MAX_VERTEX_SHADER_STORAGE_BLOCKS
  int MaxGeometryStorageBlocks = 0; // GL_MAX_GEOMETRY_SHADER_STORAGE_BLOCKS
  long long DedicatedMemory = 0;    // bytes, where the driver says (GL_NVX_gpu_memory_info)
  long long FragmentCapacity = 0;
  bool Supported = false;
  std::string SupportError;
  std::array<unsigned int, NumberOfCounters> Counters{};
  bool Profile = false;
  unsigned int Queries[NumberOfPasses] = {}; // GL_TIME_ELAPSED, made on the first profiled frame
  bool QueryIssued[NumberOfPasses] = {};
  std::array<double, NumberOfPasses> PassTimes{};
};

#endif
// VTK-HeaderTest-Exclude: vtkHexVolumeRayCastPasses.h
