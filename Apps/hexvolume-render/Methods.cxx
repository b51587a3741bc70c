#include "Methods.h"

#include "VtkMappers.h"

#include "vtkHexVolumeMapper.h"

#include <algorithm>

namespace
{
// The CLI's own method: the CPU ground truth, which no mapper provides.
const char* const kReferenceMethod = "reference";
}

std::vector<std::string> hexvolume::MethodNames()
{
  std::vector<std::string> names;
  // Asking the mapper until it has no more keeps the CLI in step as methods are added.
  for (int m = 0; vtkHexVolumeMapper::GetMethodName(m); ++m)
  {
    names.emplace_back(vtkHexVolumeMapper::GetMethodName(m));
  }
  names.emplace_back(kReferenceMethod);
  for (const std::string& name : VtkMethodNames())
  {
    names.push_back(name);
  }
  return names;
}

bool hexvolume::IsMethod(const std::string& name)
{
  const std::vector<std::string> names = MethodNames();
  return std::find(names.begin(), names.end(), name) != names.end();
}

bool hexvolume::IsReferenceMethod(const std::string& name)
{
  return name == kReferenceMethod;
}

bool hexvolume::IsMeshMethod(const std::string& name)
{
  if (IsReferenceMethod(name) || IsVtkMethod(name))
  {
    return false;
  }
  switch (vtkHexVolumeMapper::GetMethodFromName(name.c_str()))
  {
    case vtkHexVolumeMapper::QUADRATURE:
    case vtkHexVolumeMapper::ADAPTIVE_LINEAR:
    case vtkHexVolumeMapper::TETRAHEDRA_5:
    case vtkHexVolumeMapper::TETRAHEDRA_6:
      return true;
    default:
      return false;
  }
}

bool hexvolume::SupportsBlendMode(const std::string& method, const std::string& blendMode)
{
  const int mode = vtkHexVolumeMapper::GetBlendModeFromName(blendMode.c_str());
  if (mode == 0) // composite
  {
    return true;
  }
  if (mode < 0)
  {
    return false;
  }
  if (IsReferenceMethod(method)) // vtkHexahedralReferenceRenderer: all six modes
  {
    return true;
  }
  if (IsVtkMethod(method))
  {
    return method == "vtk-gpu-resampled";
  }
  return vtkHexVolumeMapper::IsBlendModeSupported(vtkHexVolumeMapper::GetMethodFromName(method.c_str()), mode);
}

bool hexvolume::SupportsShading(const std::string& method)
{
  if (IsReferenceMethod(method))
  {
    return true;
  }
  if (IsVtkMethod(method))
  {
    return method == "vtk-gpu-resampled";
  }
  switch (vtkHexVolumeMapper::GetMethodFromName(method.c_str()))
  {
    case vtkHexVolumeMapper::QUADRATURE:
    case vtkHexVolumeMapper::ADAPTIVE_LINEAR:
      return true;
    default:
      return false;
  }
}

const char* hexvolume::MethodDescription(const std::string& name)
{
  if (IsReferenceMethod(name))
  {
    return "CPU reference renderer: exact traversal and field, error-controlled (ground truth)";
  }
  if (IsVtkMethod(name))
  {
    return VtkMethodDescription(name);
  }
  const char* description = vtkHexVolumeMapper::GetMethodDescription(vtkHexVolumeMapper::GetMethodFromName(name.c_str()));
  return description ? description : "";
}
