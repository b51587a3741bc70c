// hexvolume-render: one scene rendered with the chosen method, and timed.

#ifndef hexvolume_render_Render_h
#define hexvolume_render_Render_h

#include "vtkImageData.h"
#include "vtkSmartPointer.h"
#include "vtkType.h"

#include <string>

class vtkHexVolumeRenderOutputWindow;

namespace hexvolume
{
struct Options;
struct Scene;

/// --profile: the split of a frame of a mesh method (vtkMeshRayCastMapper's profile),
/// each value the median over the timed frames (the first frame is not among them).
struct ProfileResult
{
  bool Measured = false;
  double BoundaryPass = 0.0; // GPU seconds
  double ResolvePass = 0.0;
  double CompositePass = 0.0;
  double Dispatches = 0.0;
  double Crossings = 0.0;
  double CoveredPixels = 0.0;
  double CellSegments = 0.0;
  double IntegratedPieces = 0.0;
  double PatchTests = 0.0;
  double TransferFunctionReads = 0.0; // floats
  double PsiTableReads = 0.0;         // floats
  double MappedPoints = 0.0;          // ray points mapped back into curved cells
  double DeferredRays = 0.0;          // rays handed to the resolve variant with the refinement
};

struct RenderResult
{
  vtkSmartPointer<vtkImageData> Image; // premultiplied float RGBA (the CPU reference)
  vtkSmartPointer<vtkImageData> Frame; // 8-bit RGB framebuffer (the GPU methods)
  double FirstFrame = 0.0;
  double TimePerFrame = 0.0;
  int Frames = 0;              // timed frames behind TimePerFrame (their median)
  vtkIdType LostRays = 0;
  double BytesPerCell = 0.0;
  std::string Renderer;        // the OpenGL renderer string (GPU methods)
  bool Compared = false;       // --compare-reference: the first frame against the reference
  double RMSE = 0.0;           // 8-bit RGB, in 1/255
  double MaximumError = 0.0;
  ProfileResult Profile;       // --profile
  int ImageSampleDistance = 1; // of the last timed frame (mesh methods; 1 otherwise)
  std::string GLErrors;        // OpenGL errors after the frames, named; "" if none
  bool MeshRefused = false;    // the mesh mapper refused the mesh as too large for the GPU
};

/**
 * Render the scene with options.Method. Throws InputError when rendering failed on
 * an input HexVolume cannot make a mesh of, RenderError when it failed otherwise.
 */
RenderResult Render(const Scene& scene, const Options& options, vtkHexVolumeRenderOutputWindow* messages);
}

#endif
