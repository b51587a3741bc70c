#include "VtkMappers.h"

#include "Options.h"
#include "Scene.h"

#include "vtkDataArray.h"
#include "vtkDataSetTriangleFilter.h"
#include "vtkGPUVolumeRayCastMapper.h"
#include "vtkHexVolumeMapper.h"
#include "vtkImageData.h"
#include "vtkLinearizedTransferFunction.h"
#include "vtkNew.h"
#include "vtkProjectedTetrahedraMapper.h"
#include "vtkResampleToImage.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridVolumeRayCastMapper.h"
#include "vtkUnstructuredGridVolumeZSweepMapper.h"

#include <algorithm>

namespace
{
struct VtkMethod
{
  const char* Name;
  const char* Description;
};

const VtkMethod kVtkMethods[] = {
  { "vtk-projected-tetrahedra", "VTK: vtkDataSetTriangleFilter, then vtkProjectedTetrahedraMapper" },
  { "vtk-bunyk", "VTK: vtkDataSetTriangleFilter, then vtkUnstructuredGridVolumeRayCastMapper (Bunyk)" },
  { "vtk-zsweep", "VTK: vtkUnstructuredGridVolumeZSweepMapper on the hexahedra" },
  { "vtk-gpu-resampled",
    "VTK: vtkResampleToImage at --resample, then vtkGPUVolumeRayCastMapper (opacity converted)" },
};

vtkSmartPointer<vtkUnstructuredGrid> Tetrahedralised(vtkUnstructuredGrid* grid)
{
  vtkNew<vtkDataSetTriangleFilter> tets;
  tets->SetInputData(grid);
  tets->TetrahedraOnlyOn();
  tets->Update();
  vtkSmartPointer<vtkUnstructuredGrid> out = vtkSmartPointer<vtkUnstructuredGrid>::New();
  out->ShallowCopy(tets->GetOutput());
  return out;
}

template <typename Mapper>
void SelectScalars(Mapper* mapper, const hexvolume::Scene& scene, bool pointData)
{
  if (pointData)
  {
    mapper->SetScalarModeToUsePointFieldData();
  }
  else
  {
    mapper->SetScalarModeToUseCellFieldData();
  }
  mapper->SelectScalarArray(scene.Array->GetName());
}
}

std::vector<std::string> hexvolume::VtkMethodNames()
{
  std::vector<std::string> names;
  for (const VtkMethod& m : kVtkMethods)
  {
    names.emplace_back(m.Name);
  }
  return names;
}

bool hexvolume::IsVtkMethod(const std::string& name)
{
  return std::any_of(std::begin(kVtkMethods), std::end(kVtkMethods), [&](const VtkMethod& m) { return name == m.Name; });
}

const char* hexvolume::VtkMethodDescription(const std::string& name)
{
  for (const VtkMethod& m : kVtkMethods)
  {
    if (name == m.Name)
    {
      return m.Description;
    }
  }
  return "";
}

hexvolume::VtkMapper hexvolume::MakeVtkMapper(const std::string& name, const Scene& scene, const Options& o)
{
  VtkMapper result;
  result.Property = scene.Property.Get();
  const bool pointData = scene.Association != vtkDataObject::FIELD_ASSOCIATION_CELLS;
  if (name == "vtk-projected-tetrahedra" || name == "vtk-bunyk")
  {
    vtkSmartPointer<vtkUnstructuredGridVolumeMapper> mapper;
    if (name == "vtk-bunyk")
    {
      mapper = vtkSmartPointer<vtkUnstructuredGridVolumeRayCastMapper>::New();
    }
    else
    {
      mapper = vtkSmartPointer<vtkProjectedTetrahedraMapper>::New();
    }
    mapper->SetInputData(Tetrahedralised(scene.Grid));
    SelectScalars(mapper.Get(), scene, pointData);
    result.Mapper = mapper;
  }
  else if (name == "vtk-zsweep")
  {
    auto mapper = vtkSmartPointer<vtkUnstructuredGridVolumeZSweepMapper>::New();
    mapper->SetInputData(scene.Grid);
    SelectScalars(mapper.Get(), scene, pointData);
    result.Mapper = mapper;
  }
  else
  {
    // The resampled grid holds point and cell arrays alike as point data, by name.
    vtkNew<vtkResampleToImage> resample;
    resample->SetInputDataObject(scene.Grid);
    resample->SetSamplingDimensions(o.Resample[0], o.Resample[1], o.Resample[2]);
    resample->Update();
    auto image = vtkSmartPointer<vtkImageData>::New();
    image->ShallowCopy(resample->GetOutput());
    const double* spacing = image->GetSpacing();
    auto mapper = vtkSmartPointer<vtkGPUVolumeRayCastMapper>::New();
    mapper->SetInputData(image);
    mapper->AutoAdjustSampleDistancesOff();
    mapper->SetUseJittering(0);
    mapper->SetSampleDistance(o.Step > 0.0 ? o.Step : 0.5 * std::min(spacing[0], std::min(spacing[1], spacing[2])));
    SelectScalars(mapper.Get(), scene, true);
    const int blend = vtkHexVolumeMapper::GetBlendModeFromName(o.BlendMode.c_str());
    if (blend != vtkVolumeMapper::COMPOSITE_BLEND)
    {
      // Its own blend modes read the opacity as an opacity, as docs/blend-modes.md
      // does for every mode but composite: the scene's property, iso-values and all.
      mapper->SetBlendMode(blend);
      if (o.HasAverageRange)
      {
        mapper->SetAverageIPScalarRange(o.AverageRange[0], o.AverageRange[1]);
      }
      result.Mapper = mapper;
      return result;
    }
    double range[2];
    scene.Array->GetRange(range, -1);
    result.Property = vtkSmartPointer<vtkVolumeProperty>::New();
    vtkLinearizedTransferFunction::ToImageMapperConvention(scene.Property, range[0], range[1], result.Property);
    // --shade: the conversion copies the transfer functions only.
    result.Property->SetShade(scene.Property->GetShade());
    result.Property->SetAmbient(scene.Property->GetAmbient());
    result.Property->SetDiffuse(scene.Property->GetDiffuse());
    result.Property->SetSpecular(scene.Property->GetSpecular());
    result.Property->SetSpecularPower(scene.Property->GetSpecularPower());
    result.Mapper = mapper;
  }
  return result;
}
