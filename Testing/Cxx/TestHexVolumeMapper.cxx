// vtkHexVolumeMapper, the one mapper with every method: each method renders the
// built-in mesh close to the reference renderer (bounds from what each method can
// do: the hexahedral ones are near exact, the comparison paths are not); switching
// methods and back re-uploads nothing; cell data reaches every method (the regular
// ones through the resampling), each image against the reference renderer of the cell
// scalars within the method's RMSE and maximum bounds; blend modes reach the hexahedral
// methods, and the others (and the tetrahedral and regular mappers on their own) draw
// nothing in a mode but composite, with one error per change; the regular methods
// reject an unnamed array with an error, not a crash.
#include "HexVolumeMapperTestUtilities.h"

#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkDoubleArray.h"
#include "vtkHexVolumeMapper.h"
#include "vtkPointData.h"
#include "vtkRegularGridRayCastMapper.h"
#include "vtkTetrahedralRayCastMapper.h"
#include "vtkVolumeMapper.h"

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
    double Bound;                   // point data: RMSE, 1/255
    double CellRMSE, CellMaximum;   // cell data: RMSE and maximum, 1/255 (255: not bounded)
  };
  // The comparison paths' bounds hold their measured errors with some room (the split
  // loses the trilinear field; the grid loses resolution and the boundary). Measured
  // with cell data: quadrature and adaptive RMSE 0.01, max 1; tetrahedra 1.33 and 1.34,
  // max 44 and 45 (planar faces: the jumps between cells move); regular post 11.8 and
  // pre-integrated 12.8, max 192 and 196 (the grid blurs every jump between cells, so
  // a pixel near one may be off by almost anything: RMSE only).
  const Case cases[] = { { vtkHexVolumeMapper::QUADRATURE, 1.0, 0.5, 4.0 },
    { vtkHexVolumeMapper::ADAPTIVE_LINEAR, 1.0, 0.5, 4.0 }, { vtkHexVolumeMapper::TETRAHEDRA_5, 5.0, 3.0, 96.0 },
    { vtkHexVolumeMapper::TETRAHEDRA_6, 7.0, 3.0, 96.0 }, { vtkHexVolumeMapper::REGULAR_POST, 12.0, 18.0, 255.0 },
    { vtkHexVolumeMapper::REGULAR_PREINTEGRATED, 12.0, 18.0, 255.0 } };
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
  // field; each one against the reference renderer of the cell scalars.
  vtkNew<vtkDoubleArray> cellScalars;
  cellScalars->SetName("CellScalar");
  for (vtkIdType i = 0; i < mesh->GetNumberOfCells(); ++i)
  {
    cellScalars->InsertNextValue(static_cast<double>(i % 7) / 6.0);
  }
  mesh->GetCellData()->AddArray(cellScalars);
  mapper->SetScalarModeToUseCellFieldData();
  mapper->SelectScalarArray("CellScalar");
  vtkSmartPointer<vtkImageData> cellReference = hvtest::ReferenceImage(
    mesh, scene.Property, scene.Camera(), size, size, "CellScalar", vtkDataObject::FIELD_ASSOCIATION_CELLS);
  HV_CHECK(hvtest::LitPixels(cellReference) > size * size / 10,
    "the cell-data reference shows " << hvtest::LitPixels(cellReference) << " pixels only");
  for (const Case& c : cases)
  {
    mapper->SetMethod(c.Method);
    const std::string name = std::string("cell data, ") + vtkHexVolumeMapper::GetMethodName(c.Method);
    HV_RUN(hvtest::CheckErrors(name, hvtest::Compare8Bit(scene.Render(), cellReference), c.CellRMSE, c.CellMaximum));
    HV_CHECK(mapper->GetLastNumberOfLostRays() == 0, name << ": lost rays");
  }
  HV_CHECK(errors->Count == 0, errors->Count << " errors so far");

  // Blend modes: forwarded to the hexahedral methods; the other methods (and their
  // mappers used directly) draw nothing in a mode other than composite, with one error
  // per change of method or mode, not one per frame.
  HV_CHECK(vtkHexVolumeMapper::IsBlendModeSupported(vtkHexVolumeMapper::QUADRATURE, vtkVolumeMapper::ISOSURFACE_BLEND) &&
      vtkHexVolumeMapper::IsBlendModeSupported(vtkHexVolumeMapper::ADAPTIVE_LINEAR, vtkVolumeMapper::ADDITIVE_BLEND) &&
      vtkHexVolumeMapper::IsBlendModeSupported(vtkHexVolumeMapper::REGULAR_POST, vtkVolumeMapper::COMPOSITE_BLEND) &&
      !vtkHexVolumeMapper::IsBlendModeSupported(vtkHexVolumeMapper::TETRAHEDRA_5, vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND) &&
      !vtkHexVolumeMapper::IsBlendModeSupported(vtkHexVolumeMapper::REGULAR_PREINTEGRATED, vtkVolumeMapper::MINIMUM_INTENSITY_BLEND) &&
      !vtkHexVolumeMapper::IsBlendModeSupported(vtkHexVolumeMapper::QUADRATURE, vtkVolumeMapper::SLICE_BLEND),
    "IsBlendModeSupported");
  for (int mode = vtkVolumeMapper::COMPOSITE_BLEND; mode <= vtkVolumeMapper::ISOSURFACE_BLEND; ++mode)
  {
    HV_CHECK(vtkHexVolumeMapper::GetBlendModeFromName(vtkHexVolumeMapper::GetBlendModeName(mode)) == mode,
      "blend mode names do not round-trip");
  }
  HV_CHECK(!vtkHexVolumeMapper::GetBlendModeName(vtkVolumeMapper::SLICE_BLEND) &&
      vtkHexVolumeMapper::GetBlendModeFromName("slice") == -1,
    "slice is no blend mode of HexVolume");
  const struct
  {
    int Method, Mode, NewErrors;
    bool Drawn;
  } blends[] = { { vtkHexVolumeMapper::TETRAHEDRA_5, vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND, 1, false },
    { vtkHexVolumeMapper::TETRAHEDRA_5, vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND, 0, false }, // the same again
    { vtkHexVolumeMapper::TETRAHEDRA_5, vtkVolumeMapper::MINIMUM_INTENSITY_BLEND, 1, false },
    { vtkHexVolumeMapper::REGULAR_POST, vtkVolumeMapper::MINIMUM_INTENSITY_BLEND, 1, false },
    { vtkHexVolumeMapper::QUADRATURE, vtkVolumeMapper::MINIMUM_INTENSITY_BLEND, 0, true },
    { vtkHexVolumeMapper::QUADRATURE, vtkVolumeMapper::SLICE_BLEND, 1, false },
    { vtkHexVolumeMapper::QUADRATURE, vtkVolumeMapper::SLICE_BLEND, 0, false },
    { vtkHexVolumeMapper::ADAPTIVE_LINEAR, vtkVolumeMapper::AVERAGE_INTENSITY_BLEND, 0, true },
    { vtkHexVolumeMapper::TETRAHEDRA_6, vtkVolumeMapper::COMPOSITE_BLEND, 0, true },
    { vtkHexVolumeMapper::TETRAHEDRA_6, vtkVolumeMapper::ADDITIVE_BLEND, 1, false } };
  mapper->SetAverageIPScalarRange(0.25, 0.75);
  for (const auto& b : blends)
  {
    mapper->SetMethod(b.Method);
    mapper->SetBlendMode(b.Mode);
    const int before = errors->Count;
    vtkSmartPointer<vtkImageData> image = scene.Render();
    const std::string name = std::string(vtkHexVolumeMapper::GetMethodName(b.Method)) + ", blend mode " +
      std::to_string(b.Mode);
    std::cout << name << ": " << errors->Count - before << " errors, drawn with " << mapper->GetLastRenderedMethod()
              << "\n";
    HV_CHECK(errors->Count - before == b.NewErrors, name << ": " << errors->Count - before << " errors, not "
                                                         << b.NewErrors);
    HV_CHECK((mapper->GetLastRenderedMethod() == b.Method) == b.Drawn, name << ": LastRenderedMethod "
                                                                           << mapper->GetLastRenderedMethod());
    if (!b.Drawn)
    {
      HV_CHECK(hvtest::LitPixels(image) == 0, name << ": " << hvtest::LitPixels(image) << " pixels drawn");
    }
    else if (b.Method == vtkHexVolumeMapper::QUADRATURE || b.Method == vtkHexVolumeMapper::ADAPTIVE_LINEAR)
    {
      HV_CHECK(hexahedral->GetBlendMode() == b.Mode, name << ": the hexahedral mapper has blend mode "
                                                          << hexahedral->GetBlendMode());
      HV_CHECK(hexahedral->GetAverageIPScalarRange()[0] == 0.25 && hexahedral->GetAverageIPScalarRange()[1] == 0.75,
        name << ": AverageIPScalarRange not forwarded");
    }
  }
  mapper->SetBlendMode(vtkVolumeMapper::COMPOSITE_BLEND);

  // The tetrahedral and regular mappers on their own: composite only, one error per change.
  {
    vtkTetrahedralRayCastMapper* tetrahedral = mapper->GetTetrahedralMapper();
    vtkRegularGridRayCastMapper* regular = mapper->GetRegularGridMapper();
    vtkNew<ErrorCounter> own;
    tetrahedral->AddObserver(vtkCommand::ErrorEvent, own);
    regular->AddObserver(vtkCommand::ErrorEvent, own);
    vtkAbstractVolumeMapper* direct[] = { tetrahedral, regular };
    for (vtkAbstractVolumeMapper* m : direct)
    {
      auto setBlend = [m](int mode) {
        if (auto* u = vtkUnstructuredGridVolumeMapper::SafeDownCast(m))
        {
          u->SetBlendMode(mode);
        }
        else
        {
          vtkVolumeMapper::SafeDownCast(m)->SetBlendMode(mode);
        }
      };
      scene.Volume->SetMapper(m);
      const int counts[] = { 1, 0, 1, 0 };
      const int modes[] = { vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND, vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND,
        vtkVolumeMapper::ISOSURFACE_BLEND, vtkVolumeMapper::COMPOSITE_BLEND };
      for (int k = 0; k < 4; ++k)
      {
        setBlend(modes[k]);
        const int before = own->Count;
        vtkSmartPointer<vtkImageData> image = scene.Render();
        HV_CHECK(own->Count - before == counts[k], m->GetClassName() << ", blend mode " << modes[k] << ": "
                                                                     << own->Count - before << " errors, not "
                                                                     << counts[k]);
        HV_CHECK((hvtest::LitPixels(image) > 0) == (modes[k] == vtkVolumeMapper::COMPOSITE_BLEND),
          m->GetClassName() << ", blend mode " << modes[k] << ": " << hvtest::LitPixels(image) << " pixels drawn");
      }
    }
    scene.Volume->SetMapper(mapper);
  }
  errors->Count = 0;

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
