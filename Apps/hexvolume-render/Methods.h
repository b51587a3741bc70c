// hexvolume-render: the methods --method accepts. This is the one place that lists
// them: vtkHexVolumeMapper's, listed by the mapper itself, the CPU reference, and VTK's
// own mappers for comparison (VtkMappers.h).

#ifndef hexvolume_render_Methods_h
#define hexvolume_render_Methods_h

#include <string>
#include <vector>

namespace hexvolume
{
/// Every method name, in the order --help and --list-methods give them.
std::vector<std::string> MethodNames();

bool IsMethod(const std::string& name);

/// Whether the method is vtkHexahedralReferenceRenderer rather than a vtkHexVolumeMapper method.
bool IsReferenceMethod(const std::string& name);

/// Whether the method renders with one of the mesh ray casters (vtkMeshRayCastMapper:
/// the hexahedral and tetrahedral methods), which --profile can profile.
bool IsMeshMethod(const std::string& name);

/// Whether the method renders the blend mode (a vtkHexVolumeMapper::GetBlendModeName()):
/// composite, every method; the others, the hexahedral methods, the reference and
/// vtk-gpu-resampled (vtkGPUVolumeRayCastMapper's own blend modes).
bool SupportsBlendMode(const std::string& method, const std::string& blendMode);

/// Whether the method shades (vtkVolumeProperty::ShadeOn, the renderer's lights): the
/// hexahedral methods (quadrature, adaptive) and vtk-gpu-resampled (VTK's own shading).
/// The tetrahedral and regular methods, VTK's unstructured mappers and the reference
/// do not.
bool SupportsShading(const std::string& method);

/// The method's line in --help.
const char* MethodDescription(const std::string& name);
}

#endif
