// vtkHexVolumeMapper, the one mapper with every method: each method renders the
// built-in mesh close to the reference renderer (bounds from what each method can
// do: the hexahedral ones are near exact, the comparison paths are not); switching
// methods and back re-uploads nothing; cell data reaches every method (the regular
// ones through the resampling); the regular methods reject an unnamed array with an
// error, not a crash.
#include "HexVolumeMapperTestUtilities.h"

#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkDoubleArray.h"
#include "vtkHexVolumeMapper.h"
#include "vtkPointData.h"
#include "vtkTetrahedralRayCastMapper.h"

#include <cstdlib>

namespace
{
struct ErrorCounter : public vtkCommand
{
  static ErrorCounter* New() { return new ErrorCounter; }
  void Execute(vtkObject*, unsigned long, void*) override { ++this->Count; }
  int Count = 0;
};
}

int TestHexVolumeMapper(int, char*[])
{
  const int size = 96;
  hvtest::MapperScene scene(size, size);
  vtkNew<vtkHexVolumeMapper> mapper;
  scene.Volume->SetMapper(mapper);
  vtkNew<ErrorCounter> errors;
  mapper->AddObserver(vtkCommand::ErrorEvent, errors);

  vtkNew<vtkHexahedralTestMeshSource> source;
  source->Update();
  vtkUnstructuredGrid* mesh = source->GetOutput();
  mapper->SetInputData(mesh);
  mapper->SetScalarModeToUsePointFieldData();
  mapper->SelectScalarArray("Scalar");
  mapper->SetSampleDimensions(64, 64, 64);
  hvtest::CoolToWarm(scene.Property, 0.0, 1.0, 0.08);
  double bounds[6];
  mesh->GetBounds(bounds);
  hvtest::AimCamera(scene.Camera(), bounds, 30.0, 25.0);
  vtkSmartPointer<vtkImageData> reference =
    hvtest::ReferenceImage(mesh, scene.Property, scene.Camera(), size, size, "Scalar");

  struct Case
  {
    int Method;
    double Bound; // RMSE, 1/255
  };
  // The comparison paths' bounds hold their measured errors with some room (the split
  // loses the trilinear field; the grid loses resolution and the boundary).
  const Case cases[] = { { vtkHexVolumeMapper::QUADRATURE, 1.0 }, { vtkHexVolumeMapper::ADAPTIVE_LINEAR, 1.0 },
    { vtkHexVolumeMapper::TETRAHEDRA_5, 5.0 }, { vtkHexVolumeMapper::TETRAHEDRA_6, 7.0 },
    { vtkHexVolumeMapper::REGULAR_POST, 12.0 }, { vtkHexVolumeMapper::REGULAR_PREINTEGRATED, 12.0 } };
  for (const Case& c : cases)
  {
    mapper->SetMethod(c.Method);
    const hvtest::ImageErrors e = hvtest::Compare8Bit(scene.Render(), reference);
    std::cout << vtkHexVolumeMapper::GetMethodName(c.Method) << ": RMSE " << e.RMSE << "/255 (max " << e.Maximum
              << "), " << mapper->GetUploadedBytesPerCell() << " bytes per hexahedron\n";
    HV_CHECK(e.RMSE <= c.Bound, vtkHexVolumeMapper::GetMethodName(c.Method) << ": RMSE " << e.RMSE << " > " << c.Bound);
    HV_CHECK(mapper->GetLastNumberOfLostRays() == 0, "lost rays");
    HV_CHECK(vtkHexVolumeMapper::GetMethodFromName(vtkHexVolumeMapper::GetMethodName(c.Method)) == c.Method,
      "method names do not round-trip");
  }

  // Back to quadrature: the hexahedra stay on the GPU; the split stays computed.
  vtkHexahedralRayCastMapper* hexahedral = mapper->GetHexahedralMapper();
  const int geometry = hexahedral->GetGeometryUploadCount();
  const int tetrahedra = mapper->GetTetrahedralMapper()->GetGeometryUploadCount();
  mapper->SetMethod(vtkHexVolumeMapper::QUADRATURE);
  scene.Render();
  mapper->SetMethod(vtkHexVolumeMapper::TETRAHEDRA_6);
  scene.Render();
  HV_CHECK(hexahedral->GetGeometryUploadCount() == geometry, "switching methods re-uploaded the hexahedra");
  HV_CHECK(mapper->GetTetrahedralMapper()->GetGeometryUploadCount() == tetrahedra,
    "switching methods re-uploaded the tetrahedra");

  // Cell data: constant per cell, so every method sees the same piecewise-constant
  // field; each one must show it (no empty image, no error).
  vtkNew<vtkDoubleArray> cellScalars;
  cellScalars->SetName("CellScalar");
  for (vtkIdType i = 0; i < mesh->GetNumberOfCells(); ++i)
  {
    cellScalars->InsertNextValue(static_cast<double>(i % 7) / 6.0);
  }
  mesh->GetCellData()->AddArray(cellScalars);
  mapper->SetScalarModeToUseCellFieldData();
  mapper->SelectScalarArray("CellScalar");
  for (const Case& c : cases)
  {
    mapper->SetMethod(c.Method);
    vtkSmartPointer<vtkImageData> image = scene.Render();
    const unsigned char* p = static_cast<unsigned char*>(image->GetScalarPointer());
    int lit = 0;
    for (int i = 0; i < size * size; ++i)
    {
      lit += std::max(p[3 * i], std::max(p[3 * i + 1], p[3 * i + 2])) > 8 ? 1 : 0;
    }
    HV_CHECK(lit > size * size / 20, vtkHexVolumeMapper::GetMethodName(c.Method) << " shows cell data on " << lit << " pixels only");
  }
  HV_CHECK(errors->Count == 0, errors->Count << " errors so far");

  // An unnamed array: the regular methods cannot find it on the resampled grid.
  vtkNew<vtkDoubleArray> unnamed;
  unnamed->DeepCopy(mesh->GetPointData()->GetArray("Scalar"));
  unnamed->SetName(nullptr);
  mesh->GetPointData()->SetScalars(unnamed);
  mapper->SetScalarModeToUsePointData();
  mapper->SetMethod(vtkHexVolumeMapper::REGULAR_POST);
  scene.Render();
  HV_CHECK(errors->Count == 1, "an unnamed array for a regular method gave " << errors->Count << " errors, not 1");
  return EXIT_SUCCESS;
}
