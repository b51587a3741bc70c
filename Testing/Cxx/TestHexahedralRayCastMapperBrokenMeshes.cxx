// Meshes as real files have them, against the reference renderer (quadrature, order 8).
// 1. Non-conforming: a cube next to a 2x2x2 block (hanging nodes, its own copies of
//    the coincident points, faces not shared), linear field: the image of its plain
//    twin (two hexahedra) in the reference, and the GPU within RMSE 0.5/255, max
//    2/255; a "soup" of the jittered box mesh (every cell its own eight points, so no
//    face is shared): the image of the connected mesh, rays crossing every internal
//    face as a boundary exit and re-entry.
// 2. Broken cells among good ones: one cell written left-handed, one of zero volume,
//    one twisted until it folds over itself (a bow-tie face); one warning each naming
//    how many, no NaN pixel, no hang, no more lost rays than the twisted cell covers
//    pixels (none in practice), and outside its footprint the reference's image.
#include "HexVolumeMapperTestUtilities.h"

#include "vtkDoubleArray.h"
#include "vtkHexVolumeNumerics.h"
#include "vtkHexahedralMesh.h"
#include "vtkPoints.h"

#include <cstdlib>
#include <string>
#include <vector>

namespace
{
double Linear(const double x[3])
{
  return (x[0] + 0.5 * x[1] + 0.25 * x[2]) / 1.75;
}

// Axis-aligned blocks of hexahedra on [lo, hi], each block with its own points.
void AddBlock(vtkUnstructuredGrid* grid, const double lo[3], const double hi[3], int n)
{
  vtkPoints* points = grid->GetPoints();
  vtkDataArray* field = grid->GetPointData()->GetScalars();
  const vtkIdType base = points->GetNumberOfPoints();
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i)
      {
        const double x[3] = { lo[0] + (hi[0] - lo[0]) * i / n, lo[1] + (hi[1] - lo[1]) * j / n,
          lo[2] + (hi[2] - lo[2]) * k / n };
        points->InsertNextPoint(x);
        field->InsertNextTuple1(Linear(x));
      }
  auto id = [&](int i, int j, int k) { return base + i + (n + 1) * (j + (n + 1) * k); };
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        const vtkIdType ids[8] = { id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k),
          id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1) };
        grid->InsertNextCell(VTK_HEXAHEDRON, 8, ids);
      }
}

vtkSmartPointer<vtkUnstructuredGrid> EmptyGrid()
{
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  grid->SetPoints(points);
  vtkNew<vtkDoubleArray> field;
  field->SetName("linear");
  grid->GetPointData()->SetScalars(field);
  grid->AllocateEstimate(16, 8);
  return grid;
}

// Every cell with its own copies of its points: nothing shared.
vtkSmartPointer<vtkUnstructuredGrid> Soup(vtkUnstructuredGrid* mesh)
{
  auto soup = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkDataArray* in = mesh->GetPointData()->GetScalars();
  vtkSmartPointer<vtkDataArray> field = vtkSmartPointer<vtkDataArray>::Take(in->NewInstance());
  field->SetName(in->GetName());
  soup->SetPoints(points);
  soup->GetPointData()->SetScalars(field);
  for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
  {
    vtkIdType npts;
    const vtkIdType* pts;
    mesh->GetCellPoints(c, npts, pts);
    std::vector<vtkIdType> ids;
    for (vtkIdType k = 0; k < npts; ++k)
    {
      ids.push_back(points->InsertNextPoint(mesh->GetPoint(pts[k])));
      field->InsertNextTuple(in->GetTuple(pts[k]));
    }
    soup->InsertNextCell(mesh->GetCellType(c), npts, ids.data());
  }
  return soup;
}

struct Scene
{
  hvtest::MapperScene S{ 96, 96 };
  int Size = 96;
  Scene()
  {
    this->S.Window->SetMultiSamples(0);
    this->S.Mapper->SetQuadratureOrder(8);
  }
  vtkSmartPointer<vtkImageData> Render(vtkUnstructuredGrid* mesh)
  {
    this->S.Mapper->SetInputData(mesh);
    return this->S.Render();
  }
  vtkSmartPointer<vtkImageData> Reference(vtkUnstructuredGrid* mesh)
  {
    return hvtest::ReferenceImage(mesh, this->S.Property, this->S.Camera(), this->Size, this->Size);
  }
};

}

int TestHexahedralRayCastMapperBrokenMeshes(int, char*[])
{
  Scene scene;
  vtkCamera* camera = scene.S.Camera();
  const double views[3][2] = { { 30.0, 25.0 }, { 170.0, -30.0 }, { 80.0, 65.0 } };

  // 1a. Hanging nodes against the plain twin.
  {
    vtkSmartPointer<vtkUnstructuredGrid> hanging = EmptyGrid(), twin = EmptyGrid();
    const double lo0[3] = { 0, 0, 0 }, hi0[3] = { 1, 1, 1 }, lo1[3] = { 1, 0, 0 }, hi1[3] = { 2, 1, 1 };
    AddBlock(hanging, lo0, hi0, 1);
    AddBlock(hanging, lo1, hi1, 2);
    AddBlock(twin, lo0, hi0, 1);
    AddBlock(twin, lo1, hi1, 1);
    vtkNew<vtkHexahedralMesh> mesh;
    mesh->Build(hanging);
    std::cout << "hanging nodes: " << mesh->GetNumberOfCells() << " cells, " << mesh->GetNumberOfBoundaryFaces()
              << " boundary faces\n";
    HV_CHECK(mesh->GetNumberOfBoundaryFaces() == 6 + 6 * 8 - 2 * 12, "the blocks share faces");
    hvtest::CoolToWarm(scene.S.Property, 0.0, 1.0, 0.4);
    double bounds[6];
    hanging->GetBounds(bounds);
    for (const auto& view : views)
    {
      hvtest::AimCamera(camera, bounds, view[0], view[1], 1.3);
      vtkSmartPointer<vtkImageData> reference = scene.Reference(hanging);
      HV_RUN(hvtest::CheckErrors("  reference, hanging nodes vs twin", hvtest::Compare8Bit(reference, scene.Reference(twin)), 0.5, 1.0));
      HV_RUN(hvtest::CheckErrors("  GPU, hanging nodes", hvtest::Compare8Bit(scene.Render(hanging), reference), 0.5, 2.0));
      HV_CHECK(scene.S.Mapper->GetLastNumberOfLostRays() == 0, "hanging nodes: lost rays");
    }
  }

  // 1b. A soup of cells against the connected mesh.
  {
    const double coefficients[8] = { 0.5, 0.3, -0.2, 0.25, 0.4, 0.0, -0.3, 0.2 };
    vtkSmartPointer<vtkUnstructuredGrid> connected = hvtest::BoxMesh(3, 0.25, coefficients);
    vtkSmartPointer<vtkUnstructuredGrid> soup = Soup(connected);
    double range[2], bounds[6];
    connected->GetPointData()->GetScalars()->GetRange(range);
    connected->GetBounds(bounds);
    hvtest::CoolToWarm(scene.S.Property, range[0], range[1], 0.3);
    for (const auto& view : views)
    {
      hvtest::AimCamera(camera, bounds, view[0], view[1], 1.2);
      vtkSmartPointer<vtkImageData> reference = scene.Reference(connected);
      HV_RUN(hvtest::CheckErrors("  reference, soup vs connected", hvtest::Compare8Bit(scene.Reference(soup), reference), 0.5, 1.0));
      HV_RUN(hvtest::CheckErrors("  GPU, soup", hvtest::Compare8Bit(scene.Render(soup), reference), 1.0, 4.0));
      std::cout << "    crossings " << scene.S.Mapper->GetLastNumberOfCrossings() << ", truncated pixels "
                << scene.S.Mapper->GetLastNumberOfTruncatedPixels() << ", lost rays "
                << scene.S.Mapper->GetLastNumberOfLostRays() << "\n";
      HV_CHECK(scene.S.Mapper->GetLastNumberOfLostRays() == 0, "soup: lost rays");
    }
  }

  // 2. Broken cells among good ones.
  {
    const double coefficients[8] = { 0.5, 0.3, -0.2, 0.25, 0.4, 0.0, -0.3, 0.2 };
    vtkSmartPointer<vtkUnstructuredGrid> good = hvtest::BoxMesh(4, 0.2, coefficients);
    vtkNew<vtkUnstructuredGrid> broken;
    broken->DeepCopy(good);
    // One cell left-handed (top and bottom swapped), one flat cell on one of its faces.
    vtkIdType npts;
    const vtkIdType* pts;
    broken->GetCellPoints(21, npts, pts);
    const vtkIdType swapped[8] = { pts[4], pts[5], pts[6], pts[7], pts[0], pts[1], pts[2], pts[3] };
    const vtkIdType flat[8] = { pts[0], pts[1], pts[2], pts[3], pts[0], pts[1], pts[2], pts[3] };
    broken->ReplaceCell(21, 8, swapped);
    broken->InsertNextCell(VTK_HEXAHEDRON, 8, flat);
    // A cell beside the box with two top corners exchanged (a bow-tie top face): it
    // folds over itself.
    vtkSmartPointer<vtkUnstructuredGrid> twisted = EmptyGrid();
    for (vtkUnstructuredGrid* g : { broken.GetPointer(), twisted.GetPointer() })
    {
      vtkIdType ids[8];
      for (int k = 0; k < 8; ++k)
      {
        const int corner = k == 6 ? 7 : (k == 7 ? 6 : k);
        const int* c = vtkHexVolumeNumerics::kCornerParametric[corner];
        const double x[3] = { 0.7 + 0.4 * c[0], -0.2 + 0.4 * c[1], -0.2 + 0.4 * c[2] };
        ids[k] = g->GetPoints()->InsertNextPoint(x);
        g->GetPointData()->GetScalars()->InsertNextTuple1(0.3 + 0.1 * k);
      }
      g->InsertNextCell(VTK_HEXAHEDRON, 8, ids);
    }
    vtkNew<vtkHexahedralMesh> mesh;
    vtkNew<hvtest::WarningCounter> warnings;
    mesh->AddObserver(vtkCommand::WarningEvent, warnings);
    HV_CHECK(mesh->Build(broken), "the broken mesh was refused");
    for (const std::string& m : warnings->Messages)
    {
      std::cout << "warning: " << m.substr(m.find("): ") + 3);
    }
    HV_CHECK(warnings->Messages.size() == 3 && warnings->Has("1 of 66 cells have no volume") &&
        warnings->Has("1 of 66 cells are written with left-handed") && warnings->Has("1 of 66 cells are twisted"),
      "expected three warnings, one per kind of broken cell, each naming 1 of 66");

    double range[2], bounds[6];
    good->GetPointData()->GetScalars()->GetRange(range);
    broken->GetBounds(bounds);
    hvtest::CoolToWarm(scene.S.Property, range[0], range[1], 0.3);
    for (const auto& view : views)
    {
      hvtest::AimCamera(camera, bounds, view[0], view[1], 1.1);
      vtkSmartPointer<vtkImageData> gpu = scene.Render(broken);
      const vtkIdType lost = scene.S.Mapper->GetLastNumberOfLostRays();
      vtkSmartPointer<vtkImageData> reference = scene.Reference(broken);
      // Leave out the twisted cell's footprint (dilated by a pixel).
      vtkSmartPointer<vtkImageData> footprint = scene.Reference(twisted);
      const unsigned char* f = static_cast<unsigned char*>(footprint->GetScalarPointer());
      unsigned char* g = static_cast<unsigned char*>(gpu->GetScalarPointer());
      unsigned char* r = static_cast<unsigned char*>(reference->GetScalarPointer());
      vtkIdType masked = 0;
      for (int j = 0; j < scene.Size; ++j)
        for (int i = 0; i < scene.Size; ++i)
        {
          bool near = false;
          for (int dj = -1; dj <= 1; ++dj)
            for (int di = -1; di <= 1; ++di)
            {
              const int ii = std::min(std::max(i + di, 0), scene.Size - 1);
              const int jj = std::min(std::max(j + dj, 0), scene.Size - 1);
              const unsigned char* p = f + 3 * (jj * scene.Size + ii);
              near = near || (p[0] | p[1] | p[2]);
            }
          if (near)
          {
            ++masked;
            for (int c = 0; c < 3; ++c)
            {
              g[3 * (j * scene.Size + i) + c] = r[3 * (j * scene.Size + i) + c] = 0;
            }
          }
        }
      std::cout << "view " << view[0] << "/" << view[1] << ": twisted footprint " << masked << " pixels, lost rays "
                << lost << "\n";
      HV_CHECK(masked > 0, "the twisted cell is not in view");
      HV_CHECK(lost <= masked, lost << " lost rays, more than the twisted cell's footprint");
      HV_RUN(hvtest::CheckErrors("  broken cells, outside the twisted one", hvtest::Compare8Bit(gpu, reference), 1.0, 4.0));
    }
  }
  return EXIT_SUCCESS;
}
