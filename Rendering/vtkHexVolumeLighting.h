/**
 * @file   vtkHexVolumeLighting.h
 * @brief  A volume property's material and a renderer's lights as the shading of
 *         vtkHexVolumeNumerics.h takes them (docs/blend-modes.md, section Shading).
 *
 * One place for the GPU mapper (vtkHexahedralRayCastMapper) and the reference renderer
 * (vtkHexahedralReferenceRenderer): VTK shades composite and isosurface blending when
 * the property's Shade is on; the lights that are switched on, in world coordinates
 * (transformed position and focal point), colours times intensity; one headlight alone
 * is vtkGPUVolumeRayCastMapper's default lighting.
 */
#ifndef vtkHexVolumeLighting_h
#define vtkHexVolumeLighting_h

#include "HexVolumeModule.h" // For export macro
#include "vtkHexVolumeNumerics.h"

class vtkLightCollection;
class vtkVolumeProperty;

namespace vtkHexVolumeLighting
{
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
