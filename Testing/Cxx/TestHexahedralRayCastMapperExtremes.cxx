// The quadrature method at the ends of the parameter ranges, each case against the
// reference renderer of the same view (64x64, order 8): no NaN pixel, no lost ray,
// every pixel within 1/255 (RMSE within 0.5/255).
// - extinction from 1e-4 to 1e4 per unit length, with an alpha = 1 node (the low ones
//   also in meshes large enough to show them);
// - the mesh offset by 1e6 and 1e9 from the origin (against the image at the origin);
// - cells 1e-6 of the mesh size next to cells of size 1/4 and of size 1;
// - scalar ranges of width 1e-6 and 1e12;
// - transfer functions: a step (coincident nodes), a single node, all-zero opacity
//   (empty image, no cell segment integrated), opacity 1 everywhere;
// - rays along faces, through edges and vertices (axis-aligned parallel views whose
//   pixel centres fall on the nodes), the camera on a boundary face and on an inner
//   face;
// - NaN and Inf scalars: transparent, with a warning;
// - a mesh written with left-handed ordering renders like its right-handed twin in
//   every method (vtkHexVolumeMapper), to the last bit.
#include "HexVolumeMapperTestUtilities.h"

#include "vtkDoubleArray.h"
#include "vtkHexVolumeMapper.h"
#include "vtkHexahedralMesh.h"
#include "vtkPoints.h"

#include <cstdlib>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace
{
using Field = std::function<double(double, double, double)>;

double Wavy(double x, double y, double z)
{
  return 0.5 + 0.35 * std::sin(2.0 * x + 1.0) * std::cos(1.5 * y) + 0.15 * z;
}

// A structured grid of hexahedra on the given node coordinates, as an unstructured grid.
vtkSmartPointer<vtkUnstructuredGrid> Grid(const std::vector<double>& xs, const std::vector<double>& ys,
  const std::vector<double>& zs, const Field& field, const double offset[3] = nullptr)
{
  const int nx = static_cast<int>(xs.size()), ny = static_cast<int>(ys.size()), nz = static_cast<int>(zs.size());
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkDoubleArray> scalars;
  scalars->SetName("Scalar");
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
      {
        // A slight shear so that no face is axis-aligned in the general views.
        const double x = xs[i] + 0.1 * zs[k], y = ys[j], z = zs[k];
        points->InsertNextPoint(
          x + (offset ? offset[0] : 0.0), y + (offset ? offset[1] : 0.0), z + (offset ? offset[2] : 0.0));
        scalars->InsertNextValue(field(x, y, z));
      }
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->SetPoints(points);
  grid->GetPointData()->SetScalars(scalars);
  auto id = [&](int i, int j, int k) { return vtkIdType(i + nx * (j + ny * k)); };
  for (int k = 0; k + 1 < nz; ++k)
    for (int j = 0; j + 1 < ny; ++j)
      for (int i = 0; i + 1 < nx; ++i)
      {
        const vtkIdType ids[8] = { id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k),
          id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1) };
        grid->InsertNextCell(VTK_HEXAHEDRON, 8, ids);
      }
  return grid;
}

std::vector<double> Uniform(int cells, double lo, double hi)
{
  std::vector<double> v;
  for (int i = 0; i <= cells; ++i)
  {
    v.push_back(lo + (hi - lo) * i / cells);
  }
  return v;
}

struct Extremes
{
  int Size = 64;
  std::string FailurePrefix = "Extremes";
  hvtest::MapperScene Scene{ 64, 64 };

  Extremes()
  {
    this->Scene.Window->SetMultiSamples(0);
    this->Scene.Mapper->SetQuadratureOrder(8);
  }

  /// The GPU image against `truth` (the reference of the same view unless given).
  int Check(const std::string& name, vtkUnstructuredGrid* mesh, double rmse, double maximum,
    vtkImageData* truth = nullptr)
  {
    this->Scene.Mapper->SetInputData(mesh);
    vtkSmartPointer<vtkImageData> gpu = this->Scene.Render();
    vtkSmartPointer<vtkImageData> reference = truth
      ? vtkSmartPointer<vtkImageData>(truth)
      : hvtest::ReferenceImage(mesh, this->Scene.Property, this->Scene.Camera(), this->Size, this->Size);
    const hvtest::ImageErrors e = hvtest::Compare8Bit(gpu, reference);
    const vtkIdType lost = this->Scene.Mapper->GetLastNumberOfLostRays();
    std::cout << name << ": lost rays " << lost << ", segments " << this->Scene.Mapper->GetLastNumberOfCellSegments()
              << "\n";
    if (e.NonFinite != 0 || lost != 0 || !(e.RMSE <= rmse && e.Maximum <= maximum))
    {
      hvtest::WritePNG(gpu, this->FailurePrefix + "-gpu.png");
      hvtest::WritePNG(reference, this->FailurePrefix + "-reference.png");
    }
    HV_CHECK(lost == 0, name << ": " << lost << " lost rays");
    return hvtest::CheckErrors(name, e, rmse, maximum);
  }

  void Aim(vtkUnstructuredGrid* mesh, double azimuth, double elevation)
  {
    double bounds[6];
    mesh->GetBounds(bounds);
    vtkCamera* camera = this->Scene.Camera();
    camera->ParallelProjectionOff();
    hvtest::AimCamera(camera, bounds, azimuth, elevation, 1.2);
  }

  void TransferFunction(vtkUnstructuredGrid* mesh, double unitDistance)
  {
    double range[2];
    mesh->GetPointData()->GetScalars()->GetRange(range);
    hvtest::CoolToWarm(this->Scene.Property, range[0], range[1], unitDistance);
  }
};

}

int TestHexahedralRayCastMapperExtremes(int argc, char* argv[])
{
  Extremes t;
  t.FailurePrefix = hvtest::TemporaryPath(argc, argv, "Extremes");
  const std::vector<double> u = Uniform(4, -0.5, 0.5);
  vtkSmartPointer<vtkUnstructuredGrid> base = Grid(u, u, u, Wavy);

  // 1. Extinction: opacity 0..1 (the top node alpha = 1) over unit distances that
  // make the largest extinction 1e-4 ... 1e4 per unit length.
  t.Aim(base, 30.0, 20.0);
  for (double tau : { 1e-4, 1e-2, 1.0, 1e2, 1e4 })
  {
    t.TransferFunction(base, 1.0 / tau);
    HV_RUN(t.Check("extinction " + std::to_string(tau), base, 0.5, 1.0));
  }
  // Low extinction in a mesh large enough to show it (cells of size 2500 and 25).
  for (double tau : { 1e-4, 1e-2 })
  {
    std::vector<double> big = u;
    for (double& x : big)
    {
      x /= tau;
    }
    vtkSmartPointer<vtkUnstructuredGrid> large =
      Grid(big, big, big, [tau](double x, double y, double z) { return Wavy(x * tau, y * tau, z * tau); });
    t.Aim(large, 30.0, 20.0);
    t.TransferFunction(large, 1.0 / tau);
    HV_RUN(t.Check("extinction " + std::to_string(tau) + ", mesh size " + std::to_string(1.0 / tau), large, 0.5, 1.0));
    vtkSmartPointer<vtkImageData> image = hvtest::GrabRGB(t.Scene.Window);
    const unsigned char* px = static_cast<unsigned char*>(image->GetScalarPointer());
    vtkIdType bright = 0;
    for (vtkIdType p = 0; p < image->GetNumberOfPoints(); ++p)
    {
      bright += std::max(px[3 * p], std::max(px[3 * p + 1], px[3 * p + 2])) > 40 ? 1 : 0;
    }
    HV_CHECK(bright > image->GetNumberOfPoints() / 5, "the low-extinction view is too dark to compare (" << bright << ")");
  }
  t.Aim(base, 30.0, 20.0);
  t.TransferFunction(base, 0.3);

  // 2. Far from the origin: the same image as at the origin (reference there).
  {
    t.Aim(base, 40.0, 30.0);
    vtkSmartPointer<vtkImageData> atOrigin =
      hvtest::ReferenceImage(base, t.Scene.Property, t.Scene.Camera(), t.Size, t.Size);
    for (double shift : { 1e6, 1e9 })
    {
      const double offset[3] = { shift, -0.5 * shift, 0.25 * shift };
      vtkSmartPointer<vtkUnstructuredGrid> far = Grid(u, u, u, Wavy, offset);
      t.Aim(far, 40.0, 30.0);
      HV_RUN(t.Check("reference offset " + std::to_string(shift), far, 0.5, 1.0, atOrigin));
      HV_RUN(t.Check("offset " + std::to_string(shift), far, 0.5, 1.0));
    }
  }

  // 3. Cells 1e-6 of the mesh size between cells of size about 1/4.
  {
    std::vector<double> xs = { -0.5, -0.25, 0.0, 1e-6, 0.25, 0.5 };
    std::vector<double> ys = { -0.5, -0.1, -0.1 + 1e-6, 0.2, 0.5 };
    vtkSmartPointer<vtkUnstructuredGrid> thin = Grid(xs, ys, u, Wavy);
    for (double azimuth : { 30.0, 95.0 })
    {
      t.Aim(thin, azimuth, 20.0);
      HV_RUN(t.Check("tiny cells, azimuth " + std::to_string(azimuth), thin, 0.5, 1.0));
    }
    // One cell of size 1 and one 1e-6 thick beside it.
    const std::vector<double> one = { -0.5, 0.5 }, pair = { -0.5, 0.5, 0.5 + 1e-6 };
    vtkSmartPointer<vtkUnstructuredGrid> unit = Grid(pair, one, one, Wavy);
    for (double azimuth : { 60.0, 90.0 })
    {
      t.Aim(unit, azimuth, 10.0);
      HV_RUN(t.Check("a cell of size 1 beside one of 1e-6, azimuth " + std::to_string(azimuth), unit, 0.5, 1.0));
    }
  }

  // 4. Scalar ranges of width 1e-6 (around 1) and 1e12.
  t.Aim(base, 30.0, 20.0);
  for (double width : { 1e-6, 1e12 })
  {
    vtkSmartPointer<vtkUnstructuredGrid> scaled =
      Grid(u, u, u, [width](double x, double y, double z) { return 1.0 + width * Wavy(x, y, z); });
    t.TransferFunction(scaled, 0.3);
    HV_RUN(t.Check("scalar range width " + std::to_string(width), scaled, 0.5, 1.0));
  }
  t.TransferFunction(base, 0.3);

  // 5. Transfer functions.
  {
    vtkVolumeProperty* property = t.Scene.Property;
    vtkNew<vtkPiecewiseFunction> step;
    step->AllowDuplicateScalarsOn();
    step->AddPoint(0.0, 0.0);
    step->AddPoint(0.5, 0.0);
    step->AddPoint(0.5, 0.9);
    step->AddPoint(1.0, 0.9);
    property->SetScalarOpacity(step);
    HV_RUN(t.Check("opacity step", base, 0.5, 1.0));

    vtkNew<vtkPiecewiseFunction> single;
    single->AddPoint(0.4, 0.7);
    vtkNew<vtkColorTransferFunction> singleColor;
    singleColor->AddRGBPoint(0.6, 0.9, 0.5, 0.2);
    property->SetScalarOpacity(single);
    property->SetColor(singleColor);
    HV_RUN(t.Check("single nodes", base, 0.5, 1.0));

    vtkNew<vtkPiecewiseFunction> opaque;
    opaque->AddPoint(0.0, 1.0);
    opaque->AddPoint(1.0, 1.0);
    property->SetScalarOpacity(opaque);
    t.TransferFunction(base, 0.3);
    property->SetScalarOpacity(opaque);
    HV_RUN(t.Check("opacity 1 everywhere", base, 0.5, 1.0));

    vtkNew<vtkPiecewiseFunction> zero;
    zero->AddPoint(0.0, 0.0);
    zero->AddPoint(1.0, 0.0);
    property->SetScalarOpacity(zero);
    HV_RUN(t.Check("opacity 0 everywhere", base, 0.0, 0.0));
    HV_CHECK(t.Scene.Mapper->GetLastNumberOfCellSegments() == 0,
      "a transparent volume integrated " << t.Scene.Mapper->GetLastNumberOfCellSegments() << " segments");
    t.TransferFunction(base, 0.3);
  }

  // 6. Rays along faces, through edges and vertices: axis-aligned parallel views of an
  // unsheared grid on 1/64 nodes, 65x65 pixels of 1/64, so pixel centres fall on nodes.
  {
    std::vector<double> g = { -0.5, -0.25, 0.0, 0.25, 0.5 };
    vtkSmartPointer<vtkUnstructuredGrid> aligned = vtkSmartPointer<vtkUnstructuredGrid>::New();
    {
      vtkSmartPointer<vtkUnstructuredGrid> sheared = Grid(g, g, g, Wavy);
      aligned->DeepCopy(sheared);
      vtkPoints* points = aligned->GetPoints();
      for (vtkIdType p = 0; p < points->GetNumberOfPoints(); ++p)
      {
        double x[3];
        points->GetPoint(p, x);
        x[0] = g[p % 5];
        points->SetPoint(p, x);
      }
    }
    Extremes a;
    a.FailurePrefix = t.FailurePrefix;
    a.Size = 65;
    a.Scene.Window->SetSize(65, 65);
    a.TransferFunction(aligned, 0.3);
    vtkCamera* camera = a.Scene.Camera();
    camera->ParallelProjectionOn();
    camera->SetParallelScale(0.5 * 65.0 / 64.0);
    const double directions[3][3] = { { 1, 0, 0 }, { 0, -1, 0 }, { 0, 0, 1 } };
    for (const auto& dir : directions)
    {
      camera->SetFocalPoint(0, 0, 0);
      camera->SetPosition(-3 * dir[0], -3 * dir[1], -3 * dir[2]);
      camera->SetViewUp(0, dir[2] != 0 ? 1 : 0, dir[2] != 0 ? 0 : 1);
      camera->SetClippingRange(1.0, 5.0);
      HV_RUN(a.Check("aligned view " + std::to_string(int(dir[0])) + std::to_string(int(dir[1])) +
          std::to_string(int(dir[2])),
        aligned, 0.5, 1.0));
    }
    // The camera on a boundary face and on an inner face (x = 0), perspective.
    camera->ParallelProjectionOff();
    camera->SetViewAngle(60.0);
    for (double x : { -0.5, 0.0 })
    {
      camera->SetPosition(x, 0.1, 0.05);
      camera->SetFocalPoint(x + 1.0, 0.2, 0.1);
      camera->SetViewUp(0, 0, 1);
      camera->SetClippingRange(1e-3, 3.0);
      HV_RUN(a.Check("camera on the face x = " + std::to_string(x), aligned, 0.5, 1.0));
    }
  }

  // 7. NaN and Inf scalars: those cells transparent, with a warning.
  {
    vtkNew<vtkUnstructuredGrid> holes;
    holes->DeepCopy(base);
    vtkDataArray* s = holes->GetPointData()->GetScalars();
    s->SetComponent(31, 0, std::numeric_limits<double>::quiet_NaN());
    s->SetComponent(62, 0, std::numeric_limits<double>::infinity());
    s->SetComponent(93, 0, -std::numeric_limits<double>::infinity());
    s->Modified();
    t.Aim(holes, 30.0, 20.0);
    HV_RUN(t.Check("NaN and Inf scalars", holes, 0.5, 1.0));
    // The warning comes from the preparation every renderer shares.
    vtkNew<vtkHexahedralMesh> mesh;
    vtkNew<hvtest::WarningCounter> warnings;
    mesh->AddObserver(vtkCommand::WarningEvent, warnings);
    HV_CHECK(mesh->Build(holes) && mesh->SetScalars(s, vtkDataObject::FIELD_ASSOCIATION_POINTS),
      "the mesh with NaN scalars was refused");
    HV_CHECK(warnings->Count() == 1 && warnings->Has("3 scalars") && mesh->GetNumberOfNonFiniteScalars() == 3,
      "no single warning naming the 3 non-finite scalars: " << warnings->Last());
  }

  // 8. Left-handed ordering: the same image in every method, to the last bit.
  {
    vtkNew<vtkRenderWindow> window;
    window->SetSize(64, 64);
    window->SetMultiSamples(0);
    vtkNew<vtkRenderer> renderer;
    window->AddRenderer(renderer);
    vtkNew<vtkHexVolumeMapper> mapper;
    mapper->SetSampleDimensions(48, 48, 48);
    vtkNew<vtkVolume> volume;
    volume->SetMapper(mapper);
    volume->SetProperty(t.Scene.Property);
    renderer->AddVolume(volume);
    vtkSmartPointer<vtkUnstructuredGrid> twins[2];
    for (int inverted = 0; inverted < 2; ++inverted)
    {
      vtkNew<vtkHexahedralTestMeshSource> source;
      source->SetInvertOrdering(inverted != 0);
      source->Update();
      twins[inverted] = source->GetOutput();
    }
    double range[2], bounds[6];
    twins[0]->GetPointData()->GetScalars()->GetRange(range);
    twins[0]->GetBounds(bounds);
    hvtest::CoolToWarm(t.Scene.Property, range[0], range[1], 0.2);
    hvtest::AimCamera(renderer->GetActiveCamera(), bounds, 30.0, 25.0);
    for (int method = vtkHexVolumeMapper::QUADRATURE; method <= vtkHexVolumeMapper::REGULAR_PREINTEGRATED; ++method)
    {
      mapper->SetMethod(method);
      vtkSmartPointer<vtkImageData> images[2];
      for (int inverted = 0; inverted < 2; ++inverted)
      {
        mapper->SetInputData(twins[inverted]);
        images[inverted] = hvtest::RenderRGB(window);
      }
      const hvtest::ImageErrors e = hvtest::Compare8Bit(images[0], images[1]);
      std::cout << "left-handed twin, " << vtkHexVolumeMapper::GetMethodName(method) << ": max " << e.Maximum
                << "/255, lost rays " << mapper->GetLastNumberOfLostRays() << "\n";
      HV_CHECK(e.NonFinite == 0 && e.Maximum <= 0.0,
        vtkHexVolumeMapper::GetMethodName(method) << ": the left-handed twin differs by " << e.Maximum);
    }
  }
  return EXIT_SUCCESS;
}
