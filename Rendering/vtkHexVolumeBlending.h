/**
 * @file   vtkHexVolumeBlending.h
 * @brief  What the blend modes and shading take from a volume property and a renderer's
 *         lights, as vtkHexVolumeNumerics.h takes it (docs/blend-modes.md).
 *
 * One place for the GPU mapper (vtkHexahedralRayCastMapper) and the reference renderer
 * (vtkHexahedralReferenceRenderer): the iso-values; whether VTK shades (composite and
 * isosurface blending, the property's Shade on); the material and the lights that are
 * switched on, in world coordinates (transformed position and focal point), colours
 * times intensity; one headlight alone is vtkGPUVolumeRayCastMapper's default lighting.
 */
#ifndef vtkHexVolumeBlending_h
#define vtkHexVolumeBlending_h

#include "HexVolumeModule.h" // For export macro
#include "vtkHexVolumeNumerics.h"

class vtkLightCollection;
class vtkVolumeProperty;

#include <vector> // For the iso-values

namespace vtkHexVolumeBlending
{
/// The property's iso-values (GetIsoSurfaceValues()), finite ones, ascending, without repeats.
HEXVOLUME_EXPORT std::vector<double> IsoValues(vtkVolumeProperty* property);

/// Whether VTK shades blend mode `blendMode` (vtkVolumeMapper's values) with `property`.
HEXVOLUME_EXPORT bool Shades(vtkVolumeProperty* property, int blendMode);

/**
 * The material of the property's component 0 and the first kMaxLights lights of
 * `lights` that are on. Returns the number of lights that are on (more than
 * kMaxLights: the rest are left out, for the caller to warn about).
 */
HEXVOLUME_EXPORT int MakeLightingModel(vtkVolumeProperty* property, vtkLightCollection* lights, bool twoSided,
  vtkHexVolumeNumerics::LightingModel<double>& model);
}

#endif
