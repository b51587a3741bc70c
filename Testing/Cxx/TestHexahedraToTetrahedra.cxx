// vtkHexahedraToTetrahedra: conformity (every interior triangle shared by exactly two
// tetrahedra, the boundary triangles exactly the input's boundary quads split in two),
// positive orientation, preserved volume (the tetrahedra fill what their boundary
// encloses; against the trilinear cells: exact for planar faces, close otherwise),
// on the built-in mesh (and its left-handed twin), the Blunt Fin, a mesh that forbids
// the five-way alternation, and twisted cells that need TetGen's interior points.
#include "HexVolumeMapperTestUtilities.h"

#include "vtkCellData.h"
#include "vtkDoubleArray.h"
#include "vtkHexVolumeNumerics.h"
#include "vtkHexahedraToTetrahedra.h"
#include "vtkHexahedralMesh.h"
#include "vtkIdTypeArray.h"

#include <cstdlib>
#include <map>
#include <set>

namespace hvn = vtkHexVolumeNumerics;

namespace
{
hvn::Vec3<double> Point(vtkUnstructuredGrid* g, vtkIdType id)
{
  double p[3];
  g->GetPoint(id, p);
  return hvn::Vec3<double>(p[0], p[1], p[2]);
}

// Exact trilinear volume of the hexahedra (2x2x2 Gauss on det J).
double HexVolume(vtkUnstructuredGrid* grid)
{
  const double g[2] = { 0.5 - 0.5 / std::sqrt(3.0), 0.5 + 0.5 / std::sqrt(3.0) };
  double volume = 0.0;
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    vtkIdType n;
    const vtkIdType* ids;
    grid->GetCellPoints(c, n, ids);
    hvn::Vec3<double> x[8], a[8];
    for (int k = 0; k < 8; ++k)
    {
      x[k] = Point(grid, ids[k]);
    }
    hvn::TrilinearCoefficients(x, a);
    for (int q = 0; q < 8; ++q)
    {
      volume += std::abs(glm::determinant(hvn::TrilinearJacobian(a, hvn::Vec3<double>(g[q & 1], g[(q >> 1) & 1], g[(q >> 2) & 1])))) / 8.0;
    }
  }
  return volume;
}

struct Report
{
  double Volume = 0.0;         // sum of tetrahedron volumes
  double Enclosed = 0.0;       // volume enclosed by the boundary triangles
  vtkIdType NonPositive = 0;   // tetrahedra with det <= 0
  vtkIdType Overshared = 0;    // triangles in more than two tetrahedra
  vtkIdType Boundary = 0;      // triangles in one tetrahedron
  vtkIdType StrayBoundary = 0; // boundary triangles not inside an input boundary quad
};

Report Check(vtkUnstructuredGrid* tets, vtkUnstructuredGrid* hexes)
{
  Report r;
  std::map<std::array<vtkIdType, 3>, std::pair<int, std::array<vtkIdType, 3>>> faces;
  for (vtkIdType c = 0; c < tets->GetNumberOfCells(); ++c)
  {
    vtkIdType n;
    const vtkIdType* v;
    tets->GetCellPoints(c, n, v);
    const hvn::Vec3<double> p0 = Point(tets, v[0]);
    const double det = glm::dot(Point(tets, v[1]) - p0, glm::cross(Point(tets, v[2]) - p0, Point(tets, v[3]) - p0));
    r.NonPositive += det > 0 ? 0 : 1;
    r.Volume += det / 6.0;
    // Faces with outward orientation for a positive tetrahedron.
    const int faceCorners[4][3] = { { 0, 2, 1 }, { 0, 1, 3 }, { 1, 2, 3 }, { 0, 3, 2 } };
    for (const auto& fc : faceCorners)
    {
      std::array<vtkIdType, 3> oriented = { v[fc[0]], v[fc[1]], v[fc[2]] };
      std::array<vtkIdType, 3> key = oriented;
      std::sort(key.begin(), key.end());
      auto& entry = faces[key];
      entry.first += 1;
      entry.second = oriented;
    }
  }
  // Input boundary quads (as point sets).
  vtkNew<vtkHexahedralMesh> mesh;
  mesh->Build(hexes);
  std::vector<std::set<vtkIdType>> quads;
  for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
  {
    for (int f = 0; f < 6; ++f)
    {
      if (mesh->GetFaceNeighbors()[6 * c + f] < 0)
      {
        std::set<vtkIdType> q;
        for (int k = 0; k < 4; ++k)
        {
          q.insert(mesh->GetCellPoints()[8 * c + hvn::kHexFaces[f][k]]);
        }
        quads.push_back(q);
      }
    }
  }
  std::set<std::set<vtkIdType>> quadSet(quads.begin(), quads.end());
  for (const auto& f : faces)
  {
    if (f.second.first > 2)
    {
      ++r.Overshared;
    }
    if (f.second.first != 1)
    {
      continue;
    }
    ++r.Boundary;
    const auto& t = f.second.second;
    r.Enclosed += glm::dot(Point(tets, t[0]), glm::cross(Point(tets, t[1]), Point(tets, t[2]))) / 6.0;
    // Inside some boundary quad: its three points are among the quad's four.
    bool inside = false;
    for (const auto& q : quadSet)
    {
      if (q.count(t[0]) && q.count(t[1]) && q.count(t[2]))
      {
        inside = true;
        break;
      }
    }
    r.StrayBoundary += inside ? 0 : 1;
  }
  return r;
}

int Verify(const char* name, vtkUnstructuredGrid* hexes, int mode, double volumeTolerance,
  vtkHexahedraToTetrahedra* filter, vtkIdType expectedBoundaryQuads = -1, bool verbose = true)
{
  filter->SetInputData(hexes);
  filter->SetSplitMode(mode);
  filter->Update();
  vtkUnstructuredGrid* tets = filter->GetOutput();
  const Report r = Check(tets, hexes);
  const double hexVolume = HexVolume(hexes);
  if (verbose)
  {
    std::cout << name << ", split " << mode << ": " << hexes->GetNumberOfCells() << " hexahedra -> "
            << tets->GetNumberOfCells() << " tetrahedra (five " << filter->GetNumberOfFiveSplitCells() << ", six "
            << filter->GetNumberOfSixSplitCells() << ", fallback " << filter->GetNumberOfFallbackCells() << ", TetGen "
            << filter->GetNumberOfSteinerCells() << "); volume " << r.Volume << ", enclosed " << r.Enclosed
              << ", trilinear " << hexVolume << "; " << r.Boundary << " boundary triangles\n";
  }
  HV_CHECK(r.NonPositive == 0, name << ": " << r.NonPositive << " tetrahedra not positively oriented");
  HV_CHECK(r.Overshared == 0, name << ": " << r.Overshared << " triangles in more than two tetrahedra");
  HV_CHECK(r.StrayBoundary == 0, name << ": " << r.StrayBoundary << " boundary triangles inside the mesh (a crack)");
  HV_CHECK(std::abs(r.Volume - r.Enclosed) <= 1e-9 * std::abs(r.Enclosed),
    name << ": tetrahedra volume " << r.Volume << " vs enclosed " << r.Enclosed << " (overlap or gap)");
  HV_CHECK(std::abs(r.Volume - hexVolume) <= volumeTolerance * hexVolume,
    name << ": volume " << r.Volume << " vs trilinear " << hexVolume);
  if (expectedBoundaryQuads >= 0)
  {
    HV_CHECK(r.Boundary == 2 * expectedBoundaryQuads, name << ": " << r.Boundary << " boundary triangles, expected "
                                                           << 2 * expectedBoundaryQuads);
  }
  // Bookkeeping: every tetrahedron knows its cell, cell data follows it.
  vtkIdTypeArray* original = vtkIdTypeArray::SafeDownCast(tets->GetCellData()->GetArray("OriginalCellId"));
  HV_CHECK(original && original->GetNumberOfTuples() == tets->GetNumberOfCells(), name << ": OriginalCellId");
  for (vtkIdType t = 0; t < tets->GetNumberOfCells(); ++t)
  {
    HV_CHECK(original->GetValue(t) >= 0 && original->GetValue(t) < hexes->GetNumberOfCells(), "original id");
  }
  for (int a = 0; a < hexes->GetCellData()->GetNumberOfArrays(); ++a)
  {
    vtkDataArray* in = hexes->GetCellData()->GetArray(a);
    vtkDataArray* out = tets->GetCellData()->GetArray(in->GetName());
    HV_CHECK(out, name << ": cell array " << in->GetName() << " lost");
    for (vtkIdType t = 0; t < tets->GetNumberOfCells(); t += 7)
    {
      HV_CHECK(out->GetComponent(t, 0) == in->GetComponent(original->GetValue(t), 0), "cell data copied");
    }
  }
  for (int a = 0; a < hexes->GetPointData()->GetNumberOfArrays(); ++a)
  {
    vtkDataArray* in = hexes->GetPointData()->GetArray(a);
    vtkDataArray* out = tets->GetPointData()->GetArray(in->GetName());
    HV_CHECK(out && out->GetNumberOfTuples() >= in->GetNumberOfTuples(), name << ": point array lost");
    for (vtkIdType p = 0; p < in->GetNumberOfTuples(); p += 5)
    {
      HV_CHECK(out->GetComponent(p, 0) == in->GetComponent(p, 0), "point data passed through");
    }
  }
  return EXIT_SUCCESS;
}

// A closed ring (a pipe) with an odd number of cells around it: its point graph has an
// odd cycle, so no choice of five-split parities can make every shared face agree.
vtkSmartPointer<vtkUnstructuredGrid> OddRing(int around, int radial, int axial)
{
  vtkNew<vtkPoints> points;
  auto id = [&](int i, int j, int k) { return vtkIdType((k * around + (j % around)) * (radial + 1) + i); };
  for (int k = 0; k <= axial; ++k)
  {
    for (int j = 0; j < around; ++j)
    {
      const double theta = 2.0 * vtkMath::Pi() * j / around;
      for (int i = 0; i <= radial; ++i)
      {
        const double r = 1.0 + 0.5 * i / radial;
        points->InsertNextPoint(r * std::cos(theta), r * std::sin(theta), 0.3 * k);
      }
    }
  }
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->SetPoints(points);
  for (int k = 0; k < axial; ++k)
  {
    for (int j = 0; j < around; ++j)
    {
      for (int i = 0; i < radial; ++i)
      {
        const vtkIdType ids[8] = { id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k),
          id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1) };
        grid->InsertNextCell(VTK_HEXAHEDRON, 8, ids);
      }
    }
  }
  return grid;
}
}

int TestHexahedraToTetrahedra(int argc, char* argv[])
{
  vtkNew<vtkHexahedraToTetrahedra> filter;

  // Planar faces: the volume is exact.
  const double linear[8] = { 0, 1, 0, 0, 0, 0, 0, 0 };
  vtkSmartPointer<vtkUnstructuredGrid> box = hvtest::BoxMesh(4, 0.0, linear);
  for (int mode : { 5, 6 })
  {
    if (Verify("axis-aligned box", box, mode, 1e-12, filter, 6 * 16))
    {
      return EXIT_FAILURE;
    }
    HV_CHECK(filter->GetNumberOfFallbackCells() == 0, "a structured box needs no fallback");
    // Six mode: a cell whose smallest-id diagonals happen to alternate has only the
    // five-split.
    HV_CHECK(filter->GetOutput()->GetNumberOfCells() ==
        5 * filter->GetNumberOfFiveSplitCells() + 6 * filter->GetNumberOfSixSplitCells(),
      "cells per hexahedron");
    HV_CHECK(mode == 6 || filter->GetNumberOfFiveSplitCells() == 64, "five mode splits every cell five ways");
  }

  vtkNew<vtkHexahedralTestMeshSource> source;
  source->Update();
  vtkNew<vtkHexahedralTestMeshSource> leftHanded;
  leftHanded->InvertOrderingOn();
  leftHanded->Update();
  vtkSmartPointer<vtkUnstructuredGrid> bluntfin = hvtest::ReadMesh(hvtest::DataPath(argc, argv, "bluntfin/bluntfin.vts"));
  for (int mode : { 5, 6 })
  {
    if (Verify("built-in mesh", source->GetOutput(), mode, 0.02, filter) ||
      Verify("built-in mesh, left-handed", leftHanded->GetOutput(), mode, 0.02, filter) ||
      Verify("bluntfin", bluntfin, mode, 0.02, filter))
    {
      return EXIT_FAILURE;
    }
  }
  filter->SetInputData(leftHanded->GetOutput());
  filter->Update();
  HV_CHECK(filter->GetNumberOfInvertedCells() == leftHanded->GetOutput()->GetNumberOfCells(), "inverted cells reported");

  // No five-way alternation: detected, fallen back, still conforming.
  vtkSmartPointer<vtkUnstructuredGrid> odd = OddRing(15, 2, 2);
  if (Verify("closed ring of 15 cells around", odd, 5, 0.02, filter))
  {
    return EXIT_FAILURE;
  }
  HV_CHECK(filter->GetNumberOfFallbackCells() > 0, "the odd cycle was not detected");
  HV_CHECK(filter->GetNumberOfFallbackCells() < odd->GetNumberOfCells() / 2,
    "fell back on " << filter->GetNumberOfFallbackCells() << " cells: more than the cells that need it");
  vtkSmartPointer<vtkUnstructuredGrid> even = OddRing(16, 2, 2);
  if (Verify("closed ring of 16 cells around", even, 5, 0.02, filter))
  {
    return EXIT_FAILURE;
  }
  HV_CHECK(filter->GetNumberOfFallbackCells() == 0, "an even ring needs no fallback");

  // Twisted cells: the top face turned by 60 degrees; with some numberings no
  // five/six split stays inside out-free and TetGen adds an interior point.
  vtkIdType steiner = 0;
  std::array<vtkIdType, 8> perm = { 0, 1, 2, 3, 4, 5, 6, 7 };
  for (int trial = 0; trial < 200; ++trial)
  {
    std::next_permutation(perm.begin(), perm.end());
    vtkNew<vtkPoints> points;
    points->SetNumberOfPoints(8);
    const double base[4][2] = { { -0.5, -0.5 }, { 0.5, -0.5 }, { 0.5, 0.5 }, { -0.5, 0.5 } };
    for (int k = 0; k < 8; ++k)
    {
      const double a = k >= 4 ? vtkMath::RadiansFromDegrees(60.0) : 0.0;
      const double x = base[k % 4][0], y = base[k % 4][1];
      points->SetPoint(perm[k], std::cos(a) * x - std::sin(a) * y, std::sin(a) * x + std::cos(a) * y, k >= 4 ? 1.0 : 0.0);
    }
    vtkNew<vtkUnstructuredGrid> cell;
    cell->SetPoints(points);
    cell->InsertNextCell(VTK_HEXAHEDRON, 8, perm.data());
    vtkNew<vtkDoubleArray> field;
    field->SetName("Field");
    field->SetNumberOfTuples(8);
    for (int k = 0; k < 8; ++k)
    {
      field->SetValue(perm[k], k);
    }
    cell->GetPointData()->AddArray(field);
    // Faces this twisted are far from their two triangles: the volume check that counts
    // is tetrahedra against enclosed; the trilinear volume only bounds it loosely.
    if (Verify("twisted cell", cell, 6, 0.25, filter, 6, false))
    {
      return EXIT_FAILURE;
    }
    steiner += filter->GetNumberOfSteinerCells();
  }
  std::cout << "twisted cells: " << steiner << " of 200 numberings needed TetGen\n";
  HV_CHECK(steiner > 0, "no twisted cell exercised TetGen");
  return EXIT_SUCCESS;
}
