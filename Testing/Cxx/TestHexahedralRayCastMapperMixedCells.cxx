// Wedges, pyramids and tetrahedra among hexahedra, native and written as collapsed
// hexahedra (pinched-out cells). The box [0,3]x[0,1]x[0,1] is cut into a hexahedron,
// two wedges (one a hexahedron with a collapsed edge), six pyramids around the third
// cube's centre (one a hexahedron with a collapsed face) of which one is cut again into
// two tetrahedra. The field is linear, which every one of these cells interpolates
// exactly, so the mesh must render like its twin of three plain hexahedra:
// - the mesh: 10 cells kept, the quadratic cell skipped with one warning, triangles
//   matched across cells that repeat different corners (17 boundary faces), nothing
//   inverted;
// - reference images of the mesh and of the twin agree within 1/255;
// - every GPU method (quadrature, adaptive, 5 and 6 tetrahedra) against the reference:
//   RMSE <= 0.5/255, max <= 2/255, no lost rays (12/255 before collapsed cells were
//   sampled, SegmentCubic); with a field they do not reproduce, quadrature within
//   RMSE 1/255, max 4/255;
// - the tetrahedra filter fills the box (volume 3, every tetrahedron positive).
#include "HexVolumeMapperTestUtilities.h"

#include "vtkCellType.h"
#include "vtkDoubleArray.h"
#include "vtkHexVolumeMapper.h"
#include "vtkHexahedraToTetrahedra.h"
#include "vtkHexahedralMesh.h"
#include "vtkPoints.h"
#include "vtkTetra.h"

#include <cstdlib>
#include <string>
#include <vector>

namespace
{
using hvtest::V3;

struct MixedBox
{
  vtkNew<vtkUnstructuredGrid> Mixed;
  vtkNew<vtkUnstructuredGrid> Twin;
  std::vector<V3> X;

  vtkIdType Grid(int i, int j, int k) const { return i + 4 * (j + 2 * k); }

  double Dot(const V3& a, const V3& b) const { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
  V3 Cross(const V3& a, const V3& b) const
  {
    return { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
  }
  V3 D(vtkIdType a, vtkIdType b) const { return hvtest::Sub(this->X[b], this->X[a]); }

  // VTK's conventions: a tetrahedron's fourth point and a pyramid's apex on the side
  // its base's normal points to; a wedge's second triangle on the other side.
  void Tetra(vtkUnstructuredGrid* g, vtkIdType a, vtkIdType b, vtkIdType c, vtkIdType d)
  {
    const bool flip = this->Dot(this->Cross(this->D(a, b), this->D(a, c)), this->D(a, d)) < 0;
    const vtkIdType ids[4] = { a, flip ? c : b, flip ? b : c, d };
    g->InsertNextCell(VTK_TETRA, 4, ids);
  }
  void Pyramid(vtkUnstructuredGrid* g, const vtkIdType q[4], vtkIdType apex, bool asHexahedron)
  {
    const bool flip = this->Dot(this->Cross(this->D(q[0], q[2]), this->D(q[1], q[3])), this->D(q[0], apex)) < 0;
    const vtkIdType base[4] = { q[0], flip ? q[3] : q[1], q[2], flip ? q[1] : q[3] };
    if (asHexahedron) // the top face collapsed to the apex
    {
      const vtkIdType ids[8] = { base[0], base[1], base[2], base[3], apex, apex, apex, apex };
      g->InsertNextCell(VTK_HEXAHEDRON, 8, ids);
      return;
    }
    const vtkIdType ids[5] = { base[0], base[1], base[2], base[3], apex };
    g->InsertNextCell(VTK_PYRAMID, 5, ids);
  }
  void Wedge(vtkUnstructuredGrid* g, const vtkIdType t0[3], const vtkIdType t1[3], bool asHexahedron)
  {
    const bool flip = this->Dot(this->Cross(this->D(t0[0], t0[1]), this->D(t0[0], t0[2])), this->D(t0[0], t1[0])) > 0;
    const vtkIdType a = t0[0], b = flip ? t0[2] : t0[1], c = flip ? t0[1] : t0[2];
    const vtkIdType a1 = t1[0], b1 = flip ? t1[2] : t1[1], c1 = flip ? t1[1] : t1[2];
    if (asHexahedron) // a hexahedron with the edge c-c1 collapsed (zero thickness there)
    {
      const vtkIdType ids[8] = { a, c, b, b, a1, c1, b1, b1 };
      g->InsertNextCell(VTK_HEXAHEDRON, 8, ids);
      return;
    }
    const vtkIdType ids[6] = { a, b, c, a1, b1, c1 };
    g->InsertNextCell(VTK_WEDGE, 6, ids);
  }
  void Hexahedron(vtkUnstructuredGrid* g, int i)
  {
    const vtkIdType ids[8] = { this->Grid(i, 0, 0), this->Grid(i + 1, 0, 0), this->Grid(i + 1, 1, 0),
      this->Grid(i, 1, 0), this->Grid(i, 0, 1), this->Grid(i + 1, 0, 1), this->Grid(i + 1, 1, 1),
      this->Grid(i, 1, 1) };
    g->InsertNextCell(VTK_HEXAHEDRON, 8, ids);
  }

  MixedBox()
  {
    vtkNew<vtkPoints> points;
    vtkNew<vtkDoubleArray> field, wavy;
    field->SetName("linear");
    wavy->SetName("wavy");
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 4; ++i)
        {
          this->X.push_back({ double(i), double(j), double(k) });
        }
    this->X.push_back({ 2.5, 0.5, 0.5 });
    for (const V3& x : this->X)
    {
      points->InsertNextPoint(x.data());
      field->InsertNextValue((x[0] + 0.6 * x[1] + 0.3 * x[2]) / 3.9);
      wavy->InsertNextValue(0.5 + 0.5 * std::sin(2.1 * x[0] + 1.3 * x[2]) * std::cos(2.0 * x[1]));
    }
    this->Mixed->GetPointData()->AddArray(wavy);
    for (vtkUnstructuredGrid* g : { this->Mixed.GetPointer(), this->Twin.GetPointer() })
    {
      g->SetPoints(points);
      g->GetPointData()->SetScalars(field);
      g->AllocateEstimate(12, 8);
    }
    for (int i = 0; i < 3; ++i)
    {
      this->Hexahedron(this->Twin, i);
    }

    this->Hexahedron(this->Mixed, 0);
    // Cube 1: two wedges on the diagonal from (1,0) to (2,1).
    const vtkIdType w1[3] = { this->Grid(1, 0, 0), this->Grid(2, 0, 0), this->Grid(2, 1, 0) };
    const vtkIdType w1top[3] = { this->Grid(1, 0, 1), this->Grid(2, 0, 1), this->Grid(2, 1, 1) };
    const vtkIdType w2[3] = { this->Grid(1, 0, 0), this->Grid(2, 1, 0), this->Grid(1, 1, 0) };
    const vtkIdType w2top[3] = { this->Grid(1, 0, 1), this->Grid(2, 1, 1), this->Grid(1, 1, 1) };
    this->Wedge(this->Mixed, w1, w1top, true);
    this->Wedge(this->Mixed, w2, w2top, false);
    // Cube 2: pyramids on its faces around the centre (point 16); the face x = 3 is
    // cut into two tetrahedra instead.
    const vtkIdType apex = 16;
    const int faces[6][4][3] = { { { 2, 0, 0 }, { 2, 1, 0 }, { 2, 1, 1 }, { 2, 0, 1 } },
      { { 2, 0, 0 }, { 3, 0, 0 }, { 3, 0, 1 }, { 2, 0, 1 } },
      { { 2, 1, 0 }, { 3, 1, 0 }, { 3, 1, 1 }, { 2, 1, 1 } },
      { { 2, 0, 0 }, { 3, 0, 0 }, { 3, 1, 0 }, { 2, 1, 0 } },
      { { 2, 0, 1 }, { 3, 0, 1 }, { 3, 1, 1 }, { 2, 1, 1 } },
      { { 3, 0, 0 }, { 3, 1, 0 }, { 3, 1, 1 }, { 3, 0, 1 } } };
    for (int f = 0; f < 6; ++f)
    {
      vtkIdType q[4];
      for (int k = 0; k < 4; ++k)
      {
        q[k] = this->Grid(faces[f][k][0], faces[f][k][1], faces[f][k][2]);
      }
      if (f < 5)
      {
        this->Pyramid(this->Mixed, q, apex, f == 3);
      }
      else
      {
        this->Tetra(this->Mixed, q[0], q[1], q[2], apex);
        this->Tetra(this->Mixed, q[0], q[2], q[3], apex);
      }
    }
    // A quadratic tetrahedron (on existing points, so the bounds stay): skipped.
    const vtkIdType quadratic[10] = { 0, 1, 2, 4, 5, 6, 8, 9, 10, 12 };
    this->Mixed->InsertNextCell(VTK_QUADRATIC_TETRA, 10, quadratic);
  }
};

}

int TestHexahedralRayCastMapperMixedCells(int argc, char* argv[])
{
  MixedBox box;

  // 1. The mesh as the renderers see it.
  vtkNew<vtkHexahedralMesh> mesh;
  vtkNew<hvtest::WarningCounter> warnings;
  mesh->AddObserver(vtkCommand::WarningEvent, warnings);
  HV_CHECK(mesh->Build(box.Mixed), "Build failed");
  std::cout << "cells " << mesh->GetNumberOfCells() << ", skipped " << mesh->GetNumberOfSkippedCells()
            << ", boundary faces " << mesh->GetNumberOfBoundaryFaces() << ", inverted "
            << mesh->GetNumberOfInvertedCells() << ", degenerate " << mesh->GetNumberOfDegenerateCells() << "\n";
  HV_CHECK(mesh->GetNumberOfCells() == 10 && mesh->GetNumberOfSkippedCells() == 1,
    "kept " << mesh->GetNumberOfCells() << " cells, skipped " << mesh->GetNumberOfSkippedCells());
  HV_CHECK(warnings->Count() == 1 && warnings->Has("Skipped 1 of 11"),
    "expected one warning counting the skipped cell, got " << warnings->Count() << ": " << warnings->Last());
  HV_CHECK(mesh->GetNumberOfBoundaryFaces() == 17, "boundary faces " << mesh->GetNumberOfBoundaryFaces());
  HV_CHECK(mesh->GetNumberOfInvertedCells() == 0 && mesh->GetNumberOfDegenerateCells() == 0,
    "inverted " << mesh->GetNumberOfInvertedCells() << ", degenerate " << mesh->GetNumberOfDegenerateCells());

  // 2. The tetrahedra filter fills the box: 3 and 2 tetrahedra per wedge and pyramid.
  for (int mode : { vtkHexahedraToTetrahedra::FIVE, vtkHexahedraToTetrahedra::SIX })
  {
    vtkNew<vtkHexahedraToTetrahedra> split;
    split->SetInputData(box.Mixed);
    split->SetSplitMode(mode);
    split->Update();
    vtkUnstructuredGrid* tets = split->GetOutput();
    double volume = 0.0, smallest = 1e300;
    for (vtkIdType c = 0; c < tets->GetNumberOfCells(); ++c)
    {
      double p[4][3];
      for (int k = 0; k < 4; ++k)
      {
        tets->GetPoint(tets->GetCell(c)->GetPointId(k), p[k]);
      }
      const double v = vtkTetra::ComputeVolume(p[0], p[1], p[2], p[3]);
      volume += v;
      smallest = std::min(smallest, v);
    }
    const vtkIdType expected = (mode == vtkHexahedraToTetrahedra::SIX ? 12 : 11) + 10 + 2;
    std::cout << "split " << mode << ": " << tets->GetNumberOfCells() << " tetrahedra, volume " << volume
              << ", smallest " << smallest << ", skipped " << split->GetNumberOfSkippedCells() << "\n";
    HV_CHECK(std::abs(volume - 3.0) < 1e-12 && smallest > 0.0, "volume " << volume << ", smallest " << smallest);
    HV_CHECK(tets->GetNumberOfCells() >= expected && split->GetNumberOfSkippedCells() == 1,
      tets->GetNumberOfCells() << " tetrahedra (at least " << expected << " expected), skipped "
                               << split->GetNumberOfSkippedCells());
  }

  // 3. Images: mixed against its plain twin (reference), every GPU method against the
  // reference of the mixed mesh.
  const int size = 96;
  vtkNew<vtkRenderWindow> window;
  window->SetSize(size, size);
  window->SetMultiSamples(0);
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  vtkNew<vtkVolume> volume;
  vtkNew<vtkHexVolumeMapper> mapper;
  mapper->SetInputData(box.Mixed);
  mapper->SetQuadratureOrder(8);
  vtkNew<vtkVolumeProperty> property;
  hvtest::CoolToWarm(property, 0.0, 1.0, 0.4);
  volume->SetMapper(mapper);
  volume->SetProperty(property);
  renderer->AddVolume(volume);
  double bounds[6];
  box.Mixed->GetBounds(bounds);
  vtkCamera* camera = renderer->GetActiveCamera();
  auto grab = [&]() { return hvtest::RenderRGB(window); };
  const double views[3][2] = { { 30.0, 25.0 }, { 160.0, -35.0 }, { 75.0, 60.0 } };
  for (const auto& view : views)
  {
    hvtest::AimCamera(camera, bounds, view[0], view[1], 1.3);
    vtkSmartPointer<vtkImageData> reference = hvtest::ReferenceImage(box.Mixed, property, camera, size, size);
    const double lit = double(hvtest::LitPixels(reference)) / (size * size);
    std::cout << "view " << view[0] << "/" << view[1] << ": lit " << lit << "\n";
    HV_CHECK(lit > 0.2, "the view misses the mesh");
    if (hvtest::CheckErrors("  reference mixed vs twin",
          hvtest::Compare8Bit(reference, hvtest::ReferenceImage(box.Twin, property, camera, size, size)), 0.5,
          1.0))
    {
      return EXIT_FAILURE;
    }
    const int methods[4] = { vtkHexVolumeMapper::QUADRATURE, vtkHexVolumeMapper::ADAPTIVE_LINEAR,
      vtkHexVolumeMapper::TETRAHEDRA_5, vtkHexVolumeMapper::TETRAHEDRA_6 };
    for (int method : methods)
    {
      mapper->SetMethod(method);
      vtkSmartPointer<vtkImageData> image = grab();
      const std::string name = std::string("  ") + vtkHexVolumeMapper::GetMethodName(method);
      std::cout << name << ": lost rays " << mapper->GetLastNumberOfLostRays() << "\n";
      HV_CHECK(mapper->GetLastNumberOfLostRays() == 0, name << ": lost rays");
      if (hvtest::CheckErrors(name.c_str(), hvtest::Compare8Bit(image, reference), 0.5, 2.0))
      {
        hvtest::WritePNG(image, hvtest::TemporaryPath(argc, argv, "MixedCells-gpu.png"));
        hvtest::WritePNG(reference, hvtest::TemporaryPath(argc, argv, "MixedCells-reference.png"));
        return EXIT_FAILURE;
      }
    }
    // A field the cells do not reproduce: the collapsed cells' samples against the
    // reference's own inversion.
    mapper->SetMethod(vtkHexVolumeMapper::QUADRATURE);
    mapper->SetScalarModeToUsePointFieldData();
    mapper->SelectScalarArray("wavy");
    vtkSmartPointer<vtkImageData> image = grab();
    HV_CHECK(mapper->GetLastNumberOfLostRays() == 0, "wavy: lost rays");
    if (hvtest::CheckErrors("  quadrature, wavy field",
          hvtest::Compare8Bit(image, hvtest::ReferenceImage(box.Mixed, property, camera, size, size, "wavy")), 1.0,
          4.0))
    {
      return EXIT_FAILURE;
    }
    mapper->SetScalarModeToDefault();
  }
  return EXIT_SUCCESS;
}
