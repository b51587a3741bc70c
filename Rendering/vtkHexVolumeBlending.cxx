#include "vtkHexVolumeBlending.h"

#include "vtkLight.h"
#include "vtkLightCollection.h"
#include "vtkVolumeMapper.h"
#include "vtkVolumeProperty.h"

#include "vtkContourValues.h"

#include <algorithm>
#include <cmath>

namespace hvn = vtkHexVolumeNumerics;

std::vector<double> vtkHexVolumeBlending::IsoValues(vtkVolumeProperty* property)
{
  std::vector<double> values;
  vtkContourValues* contours = property ? property->GetIsoSurfaceValues() : nullptr;
  for (int i = 0; contours && i < contours->GetNumberOfContours(); ++i)
  {
    const double v = contours->GetValue(i);
    if (std::isfinite(v))
    {
      values.push_back(v);
    }
  }
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
  return values;
}

bool vtkHexVolumeBlending::Shades(vtkVolumeProperty* property, int blendMode)
{
  return property && property->GetShade(0) != 0 &&
    (blendMode == vtkVolumeMapper::COMPOSITE_BLEND || blendMode == vtkVolumeMapper::ISOSURFACE_BLEND);
}

int vtkHexVolumeBlending::MakeLightingModel(
  vtkVolumeProperty* property, vtkLightCollection* lights, bool twoSided, hvn::LightingModel<double>& m)
{
  m.Ambient = property->GetAmbient(0);
  m.Diffuse = property->GetDiffuse(0);
  m.Specular = property->GetSpecular(0);
  m.SpecularPower = property->GetSpecularPower(0);
  m.TwoSided = twoSided;
  m.NumberOfLights = 0;
  int on = 0;
  bool headlight = false;
  vtkCollectionSimpleIterator it;
  lights->InitTraversal(it);
  for (vtkLight* light = lights->GetNextLight(it); light; light = lights->GetNextLight(it))
  {
    if (!light->GetSwitch())
    {
      continue;
    }
    ++on;
    headlight = light->LightTypeIsHeadlight();
    if (m.NumberOfLights == hvn::kMaxLights)
    {
      continue;
    }
    hvn::Light<double>& l = m.Lights[m.NumberOfLights++];
    double position[3], focal[3];
    light->GetTransformedPosition(position);
    light->GetTransformedFocalPoint(focal);
    const hvn::Vec3<double> axis = hvn::Vec3<double>(focal[0], focal[1], focal[2]) -
      hvn::Vec3<double>(position[0], position[1], position[2]);
    const double length = glm::length(axis);
    l.Direction = length > 0.0 ? axis / length : hvn::Vec3<double>(0.0, 0.0, -1.0);
    l.Position = hvn::Vec3<double>(position[0], position[1], position[2]);
    const double intensity = light->GetIntensity();
    auto scaled = [intensity](const double* rgb) { return intensity * hvn::Vec3<double>(rgb[0], rgb[1], rgb[2]); };
    l.Ambient = scaled(light->GetAmbientColor());
    l.Diffuse = scaled(light->GetDiffuseColor());
    l.Specular = scaled(light->GetSpecularColor());
    const double* attenuation = light->GetAttenuationValues();
    l.Attenuation = hvn::Vec3<double>(attenuation[0], attenuation[1], attenuation[2]);
    l.ConeAngle = light->GetConeAngle();
    l.Exponent = light->GetExponent();
    l.Positional = light->GetPositional() != 0;
  }
  m.Headlight = on == 1 && headlight;
  return on;
}
