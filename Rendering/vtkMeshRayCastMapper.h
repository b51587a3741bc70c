/**
 * @class   vtkMeshRayCastMapper
 * @brief   Abstract base of HexVolume's GPU ray casters of unstructured meshes.
 *
 * vtkHexahedralRayCastMapper and vtkTetrahedralRayCastMapper cast rays through an
 * unstructured mesh in the same two passes (vtkHexVolumeRayCastPasses: boundary
 * crossings per pixel, then walk and integrate) and differ in the cells they walk.
 * This class owns everything else, once: the frame as a template method (Render),
 * the GL resources and their lifetime (released with the window's context pushed,
 * also when the window is finalised first), the upload bookkeeping (geometry when the
 * input's points or cells change, scalars when the selected array or component
 * changes, the transfer-function and psi tables when the property changes; a camera
 * move uploads nothing), the scalar selection and its mapping to float relative to
 * the data range, the transfer-function table, the counters and the common settings.
 *
 * A subclass supplies the geometry and scalar uploads of its cells, its shaders and
 * their compiled variant (definitions), its uniforms and its boundary draw.
 *
 * Scalars reach the GPU as (s - origin) * scale with origin and scale from the range
 * of the values the cells use, computed in double, and the transfer-function nodes
 * go through the same map: a range of width 1e-6 at 1, or of width 1e12, keeps the
 * resolution of a range of width 1 in float.
 *
 * Needs OpenGL 4.3 (shader storage buffers, image atomics): IsRenderSupported() says
 * whether a window has it.
 */
#ifndef vtkMeshRayCastMapper_h
#define vtkMeshRayCastMapper_h

#include "HexVolumeModule.h" // For export macro
#include "vtkUnstructuredGridVolumeMapper.h"

#include <memory> // For the internals
#include <string> // For the shader definitions

class vtkDataArray;
class vtkHexVolumeRayCastPasses;
class vtkLinearizedTransferFunction;
class vtkRenderWindow;
class vtkShaderProgram;
class vtkUnstructuredGrid;
class vtkVolumeProperty;

class HEXVOLUME_EXPORT vtkMeshRayCastMapper : public vtkUnstructuredGridVolumeMapper
{
public:
  vtkTypeMacro(vtkMeshRayCastMapper, vtkUnstructuredGridVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Rays stop once their opacity reaches this value (default 0.999).
  vtkSetClampMacro(EarlyRayTerminationOpacity, double, 0.5, 1.0);
  vtkGetMacro(EarlyRayTerminationOpacity, double);
  ///@}

  ///@{
  /**
   * Largest shader storage block a mesh array may take, in bytes (default 0: OpenGL's
   * own limit, GL_MAX_SHADER_STORAGE_BLOCK_SIZE). A larger array (points, cells,
   * neighbours, scalars, ...) is split over several blocks, each bound at a binding
   * point of its own; the shaders read it through the same functions. A mesh is
   * refused, with an error naming the sizes, only when its blocks need more than the
   * resolve pass can bind (GL_MAX_COMPUTE_SHADER_STORAGE_BLOCKS or
   * GL_MAX_FRAGMENT_SHADER_STORAGE_BLOCKS, GL_MAX_SHADER_STORAGE_BUFFER_BINDINGS) or
   * more memory than the GPU has.
   */
  vtkSetClampMacro(MaximumBufferSize, vtkIdType, 0, VTK_ID_MAX);
  vtkGetMacro(MaximumBufferSize, vtkIdType);
  ///@}

  ///@{
  /**
   * Largest storage block a compute resolve's ray states may take, in bytes (default 0:
   * OpenGL's limit, GL_MAX_SHADER_STORAGE_BLOCK_SIZE). A viewport whose rays' states
   * (80 bytes a ray, at the image sample distance's grid) exceed it is resolved in bands
   * of rows that fit (GetLastNumberOfBands): the same image, with the resolve's ray
   * states and lists allocated for one band (they grow, never shrink). A fragment
   * resolve has no ray states.
   */
  vtkSetClampMacro(MaximumRayStateBufferSize, vtkIdType, 0, VTK_ID_MAX);
  vtkGetMacro(MaximumRayStateBufferSize, vtkIdType);
  ///@}

  ///@{
  /**
   * Read the mesh arrays and the tables through buffer textures over their storage
   * buffers where they fit (default on: on llvmpipe a texel fetch is about a third of
   * the cost of the storage loads; docs/hexahedral-ray-casting.md, section 10). Off: the
   * shaders read the storage buffers, as they do for an array split over several blocks
   * or past GL_MAX_TEXTURE_BUFFER_SIZE texels; the same image. Changing it uploads the
   * mesh again.
   */
  vtkSetMacro(UseBufferTextures, vtkTypeBool);
  vtkGetMacro(UseBufferTextures, vtkTypeBool);
  vtkBooleanMacro(UseBufferTextures, vtkTypeBool);
  ///@}

  ///@{
  /// Stop rays at the depth of opaque geometry already rendered (default on).
  vtkSetMacro(UseDepthBuffer, bool);
  vtkGetMacro(UseDepthBuffer, bool);
  vtkBooleanMacro(UseDepthBuffer, bool);
  ///@}

  ///@{
  /**
   * Profile the frames (default off): each pass is timed on the GPU (GL_TIME_ELAPSED
   * queries around passes finished with glFinish, waited for at the end of the frame:
   * stalls, hence off by default), and
   * the resolve runs a shader variant compiled with HV_PROFILE that also counts the
   * pieces integrated, the patch tests, the storage reads of the integration and the
   * covered pixels (GetLastBoundaryPassTime() ... GetLastNumberOfCoveredPixels()).
   * Without it no counting code is compiled, and the image is the same either way.
   */
  vtkSetMacro(Profile, bool);
  vtkGetMacro(Profile, bool);
  vtkBooleanMacro(Profile, bool);
  ///@}

  ///@{
  /// Component of a multi-component array; -1 (default) takes the magnitude.
  vtkSetClampMacro(ScalarComponent, int, -1, 1023);
  vtkGetMacro(ScalarComponent, int);
  ///@}

  ///@{
  /**
   * Image sample distance, as vtkGPUVolumeRayCastMapper's and
   * vtkUnstructuredGridVolumeRayCastMapper's (whole pixels here): rays are cast every
   * ImageSampleDistance pixels in x and y and the image is reconstructed to full size
   * by bilinear interpolation, which makes a frame cost about 1 / distance^2 of the
   * resolve. Default 1 (a ray per pixel). Used when AutoAdjustSampleDistances is off.
   * The hexahedral mapper's resumable resolve has it; the tetrahedral mapper's
   * fragment resolve ignores it (always one ray per pixel, LastImageSampleDistance 1).
   */
  vtkSetClampMacro(ImageSampleDistance, int, 1, 32);
  vtkGetMacro(ImageSampleDistance, int);
  ///@}

  ///@{
  /// Range of the distance chosen by AutoAdjustSampleDistances (defaults 1 and 10,
  /// VTK's): a still frame gets MinimumImageSampleDistance.
  vtkSetClampMacro(MinimumImageSampleDistance, int, 1, 32);
  vtkGetMacro(MinimumImageSampleDistance, int);
  vtkSetClampMacro(MaximumImageSampleDistance, int, 1, 32);
  vtkGetMacro(MaximumImageSampleDistance, int);
  ///@}

  ///@{
  /**
   * Choose the image sample distance per frame from the time the renderer allots the
   * volume (vtkVolume::GetAllocatedRenderTime(), from the window's desired update
   * rate) and the measured cost of the last frames (default on, as VTK's mappers):
   * the distance whose estimated cost fits the allotted time, within
   * [MinimumImageSampleDistance, MaximumImageSampleDistance]. A still frame (the
   * allotted time exceeds the estimated full-resolution cost, as with VTK's still
   * update rate) is rendered at MinimumImageSampleDistance; at 1 it is exactly the
   * image of a frame with this off and ImageSampleDistance 1.
   */
  vtkSetMacro(AutoAdjustSampleDistances, bool);
  vtkGetMacro(AutoAdjustSampleDistances, bool);
  vtkBooleanMacro(AutoAdjustSampleDistances, bool);
  ///@}

  /// The image sample distance the last frame was rendered at.
  vtkGetMacro(LastImageSampleDistance, int);

  /**
   * Whether this mapper can render in `window` (an OpenGL window with OpenGL 4.3);
   * the property is not restricted. Returns 1 or 0, as vtkGPUVolumeRayCastMapper's;
   * GetSupportMessage() says why not.
   */
  virtual int IsRenderSupported(vtkRenderWindow* window, vtkVolumeProperty* property);
  /// Why the last IsRenderSupported() said no (empty when it said yes).
  const char* GetSupportMessage() const;

  /// The frame: uploads what changed, then the two passes. Not for subclasses to change.
  void Render(vtkRenderer* ren, vtkVolume* vol) final;
  void ReleaseGraphicsResources(vtkWindow* window) override;

  ///@{
  /// How many times each kind of data was uploaded (or the psi table built).
  vtkGetMacro(GeometryUploadCount, int);
  vtkGetMacro(ScalarUploadCount, int);
  vtkGetMacro(TransferFunctionUploadCount, int);
  vtkGetMacro(PsiTableUploadCount, int);
  ///@}

  /// Bytes of mesh data resident on the GPU (the mesh and its scalars; not the tables).
  vtkGetMacro(UploadedBytes, vtkIdType);
  /// Shader storage blocks the mesh data takes (one per array unless split, see
  /// MaximumBufferSize), and the size of the largest, in bytes.
  vtkGetMacro(NumberOfStorageBlocks, int);
  vtkGetMacro(LargestStorageBlock, vtkIdType);
  /**
   * Whether the last upload refused the mesh as larger than this GPU (or
   * MaximumBufferSize) allows: more storage blocks or binding points than its stages
   * have, a record larger than a block, or more memory than it has (the error says
   * which). The input's size, not a fault of the renderer: hexvolume-render exits 2 for it.
   */
  vtkGetMacro(LastMeshRefused, bool);
  /// Cells in the uploaded mesh (hexahedra, or tetrahedra).
  vtkGetMacro(NumberOfCells, vtkIdType);
  /// UploadedBytes per cell.
  double GetUploadedBytesPerCell() const;

  ///@{
  /// Statistics of the last frame: boundary crossings recorded, rays that lost their
  /// way (no exit found; 0 on a valid mesh), pixels with more crossings than the
  /// resolve pass keeps, rays cut by the step limit, cell segments integrated (summed
  /// over all rays: the work of the frame), and the time Render() took.
  vtkGetMacro(LastNumberOfCrossings, vtkIdType);
  vtkGetMacro(LastNumberOfLostRays, vtkIdType);
  vtkGetMacro(LastNumberOfTruncatedPixels, vtkIdType);
  vtkGetMacro(LastNumberOfStepLimitHits, vtkIdType);
  /// Walk steps that found no exit with the exact test and found it with the relaxed
  /// one (patch slack 1e-2, no direction test): rays that would have been lost.
  vtkGetMacro(LastNumberOfRescuedSteps, vtkIdType);
  vtkGetMacro(LastNumberOfCellSegments, vtkIdType);
  vtkGetMacro(LastRenderTime, double);
  ///@}

  ///@{
  /**
   * Of the last frame, when Profile is on (0 otherwise): GPU seconds of the boundary
   * pass (crossing lists, with its retry if the list overflowed), of the resolve (all
   * its compute dispatches, or the fragment resolve) and of the composite draw of the
   * finished rays (a resumable resolve only; 0 for a fragment resolve, which
   * composites as it goes).
   */
  vtkGetMacro(LastBoundaryPassTime, double);
  vtkGetMacro(LastResolvePassTime, double);
  vtkGetMacro(LastCompositePassTime, double);
  ///@}

  ///@{
  /// Compute dispatches of the last frame's resumable resolve, and the bands of rows
  /// it was split in (0 for a fragment resolve); counted with or without Profile.
  /// DeferredRays: rays a lighter first variant of the resolve left to the full one
  /// (vtkHexahedralRayCastMapper: rays that meet a segment needing the true path or a
  /// quadrature piece its bound does not clear; 0 when the frame ran one variant).
  vtkGetMacro(LastNumberOfDispatches, int);
  vtkGetMacro(LastNumberOfBands, int);
  vtkGetMacro(LastNumberOfDeferredRays, vtkIdType);
  ///@}

  ///@{
  /**
   * Profile counters of the last frame (Profile on; 0 otherwise), summed over all rays.
   * IntegratedPieces: pieces integrated (a cell segment is cut into pieces at the
   * transfer function's nodes and the cubic's extrema; a piece cut further, into
   * quadrature sub-pieces or, under error control, into chords, counts each part).
   * PatchTests: ray/bilinear-patch
   * intersection tests of the walk's exit searches (6 per cell tried, the walk back to
   * a ray origin inside the mesh included). TransferFunctionReads
   * and PsiTableReads: floats the integration reads from the transfer-function node
   * table (5 per node loaded, 1 per node probed by a search) and from the psi table (4
   * per lookup). MappedPoints: points of the ray mapped back into a curved cell by
   * Newton (error control's true path, vtkHexahedralRayCastMapper::SetErrorTolerance;
   * 0 without it). CoveredPixels: pixels whose ray crosses the mesh boundary. Counted by
   * the hexahedral resolve; the tetrahedral one counts none of these (0). The GPU
   * counters are 32-bit: a frame of more than 2^32 reads would wrap.
   */
  vtkGetMacro(LastNumberOfIntegratedPieces, vtkIdType);
  vtkGetMacro(LastNumberOfPatchTests, vtkIdType);
  vtkGetMacro(LastNumberOfTransferFunctionReads, vtkIdType);
  vtkGetMacro(LastNumberOfPsiTableReads, vtkIdType);
  vtkGetMacro(LastNumberOfMappedPoints, vtkIdType);
  vtkGetMacro(LastNumberOfCoveredPixels, vtkIdType);
  ///@}

  /// Shader variants linked on the current window (one per distinct set of compiled
  /// features used so far).
  int GetNumberOfShaderVariants() const;

protected:
  vtkMeshRayCastMapper();
  ~vtkMeshRayCastMapper() override;

  ///@{
  /**
   * The subclass's part of the frame, called by Render() in this order.
   * UploadGeometry: build and upload the cells of `grid` (false, after an error
   * message, to draw nothing); it sets NumberOfCells, and gets `error` text from the
   * passes' buffer checks. UploadScalars: compute the values the cells use, in double,
   * call SetScalarRange() with their range, then upload them through MapScalar().
   * UploadTables: whatever the subclass derives from the transfer function and the
   * scalars (called when either changed; the node table itself is uploaded by this
   * class).
   */
  virtual bool UploadGeometry(vtkUnstructuredGrid* grid) = 0;
  virtual bool UploadScalars(vtkDataArray* array, int association) = 0;
  virtual void UploadTables(vtkLinearizedTransferFunction* transferFunction);
  /// Have UploadTables called again before the next frame (a setting it depends on changed).
  void InvalidateTables();
  ///@}

  ///@{
  /// The subclass's definitions (binding names, flag bits, compiled features: one
  /// program per distinct string), its uniforms, and what the boundary pass draws
  /// (GL_POINTS or GL_TRIANGLES, and how many vertices).
  virtual std::string GetShaderDefinitions() = 0;
  /// Definitions of a lighter resolve variant for the rays' first dispatches, called
  /// after GetShaderDefinitions() (vtkHexVolumeRayCastPasses::SetFirstDispatchDefinitions);
  /// default: none.
  virtual std::string GetFirstDispatchDefinitions() { return std::string(); }
  /**
   * Whether the frame can be drawn with the volume's property as the (rendered,
   * RendersBlendMode) BlendMode needs it: its iso-values for ISOSURFACE_BLEND, its
   * shading and the renderer's lights; false after a warning saying why, and nothing is
   * drawn. Default: true (composite, unshaded).
   */
  virtual bool PrepareBlendMode(vtkRenderer* ren, vtkVolume* vol);
  /// Whether this blend mode draws nothing where the transfer function is transparent.
  virtual bool BlendModeNeedsOpacity() const { return true; }
  virtual void SetShaderParameters(vtkShaderProgram* program) = 0;
  virtual unsigned int GetBoundaryMode() const = 0;
  virtual long long GetNumberOfBoundaryVertices() const = 0;
  /// Centre of the uploaded mesh (model coordinates): the origin of the GPU's.
  virtual const double* GetMeshCenter() const = 0;
  ///@}

  /**
   * Whether the subclass's shaders render blend mode `mode` (BlendMode, vtkVolumeMapper's
   * values); default: COMPOSITE_BLEND only. For a mode it does not, Render() draws
   * nothing, with one error (the subclass's `why` text) per change of mode.
   */
  virtual bool RendersBlendMode(int mode, std::string& why) const;

  /// The shader sources, expanded (vtkHexVolumeRayCastPasses::ExpandShader) once by
  /// the subclass's constructor; an empty boundary fragment shader: no boundary pass; a
  /// resolve compute shader: the resumable resolve (vtkHexVolumeRayCastPasses::Render).
  void SetShaderSources(const std::string& boundaryVS, const std::string& boundaryGS,
    const std::string& boundaryFS, const std::string& resolveVS, const std::string& resolveFS,
    const std::string& resolveCS = std::string());
  /// The passes, for uploads (binding points of vtkHexVolumeRayCastPasses).
  vtkHexVolumeRayCastPasses& GetPasses();
  /**
   * Upload mesh array `array` of the subclass (0 .. vtkHexVolumeRayCastPasses::
   * kMaxMeshArrays - 1; `name` for messages): `records` records of `recordBytes`
   * bytes, declared by the resolve's shaders when `inResolve` and by the boundary
   * pass's when `inBoundary` (see vtkHexVolumeRayCastPasses::UploadMeshArray), split over storage blocks as
   * MaximumBufferSize and the GL limits ask. False,
   * after an error naming the sizes, when the mesh cannot be bound or held; then every
   * mesh array is released. Shaders find the array with MeshArrayDefinitions().
   */
  bool UploadMeshArray(int array, const char* name, const void* data, size_t records, size_t recordBytes,
    bool inResolve, bool inBoundary = true);
  /// The HV_<name>_BINDING, _BLOCKS and _RECORDS definitions of a mesh array.
  std::string MeshArrayDefinitions(int array, const char* name) const;
  /// Changes when a mesh array's blocks change (new definitions, hence a new variant).
  unsigned long GetMeshLayoutVersion() const;
  /// Set the range the scalars are mapped from (the nodes follow: re-uploaded when it moves).
  void SetScalarRange(double lo, double hi);
  /// (s - origin) * scale, in double, rounded to float once.
  float MapScalar(double s) const;
  double GetScalarOrigin() const;
  double GetScalarScale() const;
  /// The transfer function of the frame being rendered.
  vtkLinearizedTransferFunction* GetTransferFunction();

  double EarlyRayTerminationOpacity = 0.999;
  vtkIdType MaximumBufferSize = 0;
  vtkIdType MaximumRayStateBufferSize = 0;
  vtkTypeBool UseBufferTextures = 1;
  bool UseDepthBuffer = true;
  bool Profile = false;
  int ScalarComponent = -1;
  int ImageSampleDistance = 1;
  int MinimumImageSampleDistance = 1;
  int MaximumImageSampleDistance = 10;
  bool AutoAdjustSampleDistances = true;
  int LastImageSampleDistance = 1;

  int GeometryUploadCount = 0;
  int ScalarUploadCount = 0;
  int TransferFunctionUploadCount = 0;
  int PsiTableUploadCount = 0;
  vtkIdType UploadedBytes = 0;
  int NumberOfStorageBlocks = 0;
  vtkIdType LargestStorageBlock = 0;
  bool LastMeshRefused = false;
  vtkIdType NumberOfCells = 0;
  vtkIdType LastNumberOfCrossings = 0;
  vtkIdType LastNumberOfLostRays = 0;
  vtkIdType LastNumberOfTruncatedPixels = 0;
  vtkIdType LastNumberOfStepLimitHits = 0;
  vtkIdType LastNumberOfRescuedSteps = 0;
  vtkIdType LastNumberOfCellSegments = 0;
  double LastRenderTime = 0.0;
  double LastBoundaryPassTime = 0.0;
  double LastResolvePassTime = 0.0;
  double LastCompositePassTime = 0.0;
  int LastNumberOfDispatches = 0;
  vtkIdType LastNumberOfDeferredRays = 0;
  int LastNumberOfBands = 0;
  vtkIdType LastNumberOfIntegratedPieces = 0;
  vtkIdType LastNumberOfPatchTests = 0;
  vtkIdType LastNumberOfTransferFunctionReads = 0;
  vtkIdType LastNumberOfPsiTableReads = 0;
  vtkIdType LastNumberOfMappedPoints = 0;
  vtkIdType LastNumberOfCoveredPixels = 0;

private:
  vtkMeshRayCastMapper(const vtkMeshRayCastMapper&) = delete;
  void operator=(const vtkMeshRayCastMapper&) = delete;

  bool PrepareFrame(vtkRenderer* ren, vtkVolume* vol);
  void ReportCounters(double start);
  int ChooseImageSampleDistance(vtkVolume* vol) const;

  class Internals;
  std::unique_ptr<Internals> Base;
};

#endif
