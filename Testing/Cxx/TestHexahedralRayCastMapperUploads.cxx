// Compute only what the scene requires: a camera move uploads nothing and rebuilds no
// table; a transfer-function edit uploads the transfer function only; a new scalar
// array uploads the scalars (and the node table when its range differs); the geometry
// is uploaded once. And what the mesh
// costs on the GPU: at most 80 bytes per hexahedron for a mesh with about as many
// points as cells.
#include "HexVolumeMapperTestUtilities.h"

#include "vtkDoubleArray.h"

#include <cstdlib>

int TestHexahedralRayCastMapperUploads(int, char*[])
{
  vtkNew<vtkHexahedralTestMeshSource> source;
  source->SetResolution(20, 40, 20);
  source->Update();
  vtkNew<vtkUnstructuredGrid> mesh;
  mesh->DeepCopy(source->GetOutput());
  // A second point array, to switch to.
  vtkNew<vtkDoubleArray> other;
  other->SetName("Other");
  other->SetNumberOfTuples(mesh->GetNumberOfPoints());
  for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i)
  {
    double p[3];
    mesh->GetPoint(i, p);
    other->SetValue(i, 0.5 + 0.5 * p[2]);
  }
  mesh->GetPointData()->AddArray(other);

  hvtest::MapperScene scene(48, 48);
  hvtest::CoolToWarm(scene.Property, 0.0, 1.0, 0.12);
  scene.Mapper->SetInputData(mesh);
  double bounds[6];
  mesh->GetBounds(bounds);
  hvtest::AimCamera(scene.Camera(), bounds, 30.0, 25.0);
  vtkHexahedralRayCastMapper* m = scene.Mapper;
  auto counts = [m]() {
    return std::array<int, 4>{ m->GetGeometryUploadCount(), m->GetScalarUploadCount(),
      m->GetTransferFunctionUploadCount(), m->GetPsiTableUploadCount() };
  };
  auto report = [&](const char* what) {
    const std::array<int, 4> c = counts();
    std::cout << what << ": geometry " << c[0] << ", scalars " << c[1] << ", transfer function " << c[2]
              << ", psi table " << c[3] << "\n";
    return c;
  };

  scene.Render();
  std::array<int, 4> c = report("first frame");
  HV_CHECK((c == std::array<int, 4>{ 1, 1, 1, 1 }), "first frame uploads");
  const double perCell = m->GetUploadedBytesPerCell();
  std::cout << mesh->GetNumberOfCells() << " cells, " << mesh->GetNumberOfPoints() << " points: "
            << m->GetUploadedBytes() << " bytes on the GPU, " << perCell << " per cell\n";
  HV_CHECK(perCell <= 80.0, "bytes per cell " << perCell);

  for (int i = 0; i < 5; ++i)
  {
    scene.Camera()->Azimuth(20.0);
    scene.Camera()->Elevation(5.0);
    scene.Camera()->OrthogonalizeViewUp();
    scene.Render();
  }
  c = report("after 5 camera moves");
  HV_CHECK((c == std::array<int, 4>{ 1, 1, 1, 1 }), "a camera move uploaded something");

  scene.Property->GetScalarOpacity()->AddPoint(0.5, 0.2);
  scene.Render();
  c = report("after an opacity edit");
  HV_CHECK((c == std::array<int, 4>{ 1, 1, 2, 1 }), "an opacity edit uploaded more than the transfer function");
  scene.Property->SetScalarOpacityUnitDistance(0.2);
  scene.Render();
  c = report("after a unit-distance change");
  HV_CHECK((c == std::array<int, 4>{ 1, 1, 3, 1 }), "a unit-distance change");
  // A property change that leaves the table the same uploads nothing.
  scene.Property->SetShade(1);
  scene.Render();
  c = report("after an irrelevant property change");
  HV_CHECK((c == std::array<int, 4>{ 1, 1, 3, 1 }), "shading is not part of the table");

  scene.Mapper->SetScalarModeToUsePointFieldData();
  scene.Mapper->SelectScalarArray("Other");
  scene.Render();
  c = report("after selecting another array");
  // The array's range differs: the node table (stored relative to the data range, for
  // float precision) goes up again with the scalars; nothing else does.
  HV_CHECK((c == std::array<int, 4>{ 1, 2, 4, 1 }), "a new array uploaded more than the scalars and nodes");
  {
    // An edit that keeps the range: a value strictly inside it moved to its middle.
    double range[2];
    other->GetRange(range);
    vtkIdType inner = 0;
    while (other->GetValue(inner) <= range[0] || other->GetValue(inner) >= range[1])
    {
      ++inner;
    }
    other->SetValue(inner, 0.5 * (range[0] + range[1]));
    other->Modified();
  }
  scene.Render();
  c = report("after editing the array");
  HV_CHECK((c == std::array<int, 4>{ 1, 3, 4, 1 }), "an array edit within the range uploads the scalars only");

  mesh->GetPoints()->Modified();
  scene.Render();
  c = report("after moving the points");
  HV_CHECK(c[0] == 2 && c[2] == 4 && c[3] == 1, "a geometry change");
  return EXIT_SUCCESS;
}
