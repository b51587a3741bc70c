// Bad input to every method of vtkHexVolumeMapper: a clear error (or warning), no
// crash, no hang, a clean image.
// - an empty grid, a grid without scalars, a missing array name: an error each (the
//   missing name in its text), nothing drawn;
// - a point with a NaN coordinate: its cells are left out with a warning, the rest
//   renders;
// - a mesh whose arrays, split into storage blocks of at most MaximumBufferSize bytes,
//   need more blocks than the resolve can bind: an error naming the sizes and the GL
//   limit, nothing drawn, drawn again once the cap is lifted (hexahedral and
//   tetrahedral; TestMeshRayCastMapperSplitBuffers renders split meshes);
// - a three-component array: the magnitude (ScalarComponent -1, the default) renders
//   like a one-component array of the magnitudes, component 1 like that component
//   alone (max 2/255); component 5 is refused with an error.
#include "HexVolumeMapperTestUtilities.h"

#include "vtkDoubleArray.h"
#include "vtkHexVolumeMapper.h"
#include "vtkObjectFactory.h"
#include "vtkOutputWindow.h"
#include "vtkPoints.h"

#include <cstdlib>
#include <limits>
#include <string>

namespace
{
// Every error and warning of every object, whoever raises it.
class CapturingOutputWindow : public vtkOutputWindow
{
public:
  static CapturingOutputWindow* New();
  vtkTypeMacro(CapturingOutputWindow, vtkOutputWindow);
  void DisplayErrorText(const char* text) override
  {
    ++this->Errors;
    this->Text += text;
  }
  void DisplayWarningText(const char* text) override
  {
    ++this->Warnings;
    this->Text += text;
  }
  void DisplayGenericWarningText(const char* text) override { this->DisplayWarningText(text); }
  void DisplayText(const char*) override {}
  void DisplayDebugText(const char*) override {}
  void Reset()
  {
    this->Errors = this->Warnings = 0;
    this->Text.clear();
  }
  int Errors = 0;
  int Warnings = 0;
  std::string Text;
};
vtkStandardNewMacro(CapturingOutputWindow);

}

int TestHexVolumeMapperBadInput(int, char*[])
{
  vtkNew<CapturingOutputWindow> output;
  vtkOutputWindow* previous = vtkOutputWindow::GetInstance();
  previous->Register(nullptr);
  vtkOutputWindow::SetInstance(output);
  struct Restore
  {
    vtkOutputWindow* Window;
    ~Restore()
    {
      vtkOutputWindow::SetInstance(this->Window);
      this->Window->UnRegister(nullptr);
    }
  } restore{ previous };

  const int size = 64;
  hvtest::MapperScene scene(size, size);
  scene.Window->SetMultiSamples(0);
  vtkNew<vtkHexVolumeMapper> mapper;
  mapper->SetSampleDimensions(32, 32, 32);
  scene.Volume->SetMapper(mapper);

  vtkNew<vtkHexahedralTestMeshSource> source;
  source->SetResolution(4, 6, 3);
  source->Update();
  vtkUnstructuredGrid* good = source->GetOutput();
  double bounds[6], range[2];
  good->GetBounds(bounds);
  good->GetPointData()->GetScalars()->GetRange(range);
  hvtest::CoolToWarm(scene.Property, range[0], range[1], 0.1);
  hvtest::AimCamera(scene.Camera(), bounds, 30.0, 25.0);

  vtkNew<vtkUnstructuredGrid> empty;
  vtkNew<vtkUnstructuredGrid> noScalars;
  noScalars->CopyStructure(good);
  vtkNew<vtkUnstructuredGrid> nanPoint;
  nanPoint->DeepCopy(good);
  {
    vtkNew<vtkPoints> points;
    points->DeepCopy(good->GetPoints());
    const double p[3] = { std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0 };
    points->SetPoint(good->GetCell(0)->GetPointId(3), p);
    nanPoint->SetPoints(points);
  }
  // Three components, their magnitude and the second one alone.
  vtkNew<vtkUnstructuredGrid> vectors;
  vectors->CopyStructure(good);
  {
    vtkDataArray* s = good->GetPointData()->GetScalars();
    vtkNew<vtkDoubleArray> v, magnitude, second;
    v->SetName("v");
    v->SetNumberOfComponents(3);
    magnitude->SetName("magnitude");
    second->SetName("second");
    for (vtkIdType i = 0; i < s->GetNumberOfTuples(); ++i)
    {
      const double x = s->GetTuple1(i);
      const double t[3] = { 0.6 * x, 0.5 * (1.0 - x), 0.3 };
      v->InsertNextTuple(t);
      magnitude->InsertNextValue(std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]));
      second->InsertNextValue(t[1]);
    }
    for (vtkDataArray* a : { static_cast<vtkDataArray*>(v), static_cast<vtkDataArray*>(magnitude),
           static_cast<vtkDataArray*>(second) })
    {
      vectors->GetPointData()->AddArray(a);
    }
  }

  for (int method = vtkHexVolumeMapper::QUADRATURE; method <= vtkHexVolumeMapper::REGULAR_PREINTEGRATED; ++method)
  {
    const std::string name = vtkHexVolumeMapper::GetMethodName(method);
    mapper->SetMethod(method);
    mapper->SetScalarModeToDefault();
    mapper->SetScalarComponent(-1);

    struct Refusal
    {
      const char* What;
      vtkUnstructuredGrid* Grid;
      const char* Array;
      const char* Mention;
    };
    const Refusal refusals[] = { { "empty grid", empty, nullptr, nullptr },
      { "no scalars", noScalars, nullptr, nullptr }, { "missing array", good, "NoSuchArray", "NoSuchArray" } };
    for (const Refusal& r : refusals)
    {
      output->Reset();
      mapper->SetInputData(r.Grid);
      if (r.Array)
      {
        mapper->SetScalarModeToUsePointFieldData();
        mapper->SelectScalarArray(r.Array);
      }
      const vtkIdType lit = hvtest::LitPixels(scene.Render());
      std::cout << name << ", " << r.What << ": " << output->Errors << " errors, " << lit << " pixels drawn\n";
      HV_CHECK(output->Errors >= 1, name << ", " << r.What << ": no error");
      HV_CHECK(!r.Mention || output->Text.find(r.Mention) != std::string::npos,
        name << ", " << r.What << ": the error does not name '" << r.Mention << "': " << output->Text);
      HV_CHECK(lit == 0, name << ", " << r.What << ": " << lit << " pixels drawn");
      mapper->SetScalarModeToDefault();
    }

    mapper->SetInputData(good);
    const vtkIdType litGood = hvtest::LitPixels(scene.Render());
    output->Reset();
    mapper->SetInputData(nanPoint);
    const vtkIdType lit = hvtest::LitPixels(scene.Render());
    std::cout << name << ", NaN point: " << output->Errors << " errors, " << output->Warnings << " warnings, "
              << lit << " pixels drawn (" << litGood << " without it)\n";
    HV_CHECK(output->Errors == 0 && output->Warnings >= 1 && output->Text.find("NaN") != std::string::npos,
      name << ", NaN point: expected a warning naming NaN, got: " << output->Text);
    HV_CHECK(lit > 0.7 * litGood, name << ", NaN point: the rest of the mesh is not drawn");

    output->Reset();
    mapper->SetInputData(vectors);
    mapper->SetScalarModeToUsePointFieldData();
    auto render = [&](const char* array, int component) {
      mapper->SelectScalarArray(array);
      mapper->SetScalarComponent(component);
      return scene.Render();
    };
    vtkSmartPointer<vtkImageData> m = render("v", -1);
    vtkSmartPointer<vtkImageData> mRef = render("magnitude", -1);
    vtkSmartPointer<vtkImageData> c = render("v", 1);
    vtkSmartPointer<vtkImageData> cRef = render("second", -1);
    const hvtest::ImageErrors em = hvtest::Compare8Bit(m, mRef), ec = hvtest::Compare8Bit(c, cRef);
    std::cout << name << ", three components: magnitude max " << em.Maximum << "/255, component 1 max "
              << ec.Maximum << "/255, errors " << output->Errors << "\n";
    HV_CHECK(output->Errors == 0, name << ": errors for a multi-component array: " << output->Text);
    HV_CHECK(hvtest::LitPixels(mRef) > litGood / 2 && hvtest::LitPixels(cRef) > litGood / 4, name << ": nothing drawn");
    HV_CHECK(em.Maximum <= 2.0 && ec.Maximum <= 2.0,
      name << ": magnitude differs by " << em.Maximum << ", component by " << ec.Maximum);
    // Blocks of 64 bytes (two cells, or two tetrahedra, each): more blocks
    // than any resolve can bind, refused; drawn again once the cap is lifted.
    if (method <= vtkHexVolumeMapper::TETRAHEDRA_6)
    {
      output->Reset();
      mapper->SetInputData(good);
      mapper->SetScalarModeToDefault();
      mapper->SetScalarComponent(-1);
      mapper->SetMaximumBufferSize(64);
      const vtkIdType capped = hvtest::LitPixels(scene.Render());
      const std::string text = output->Text;
      mapper->SetMaximumBufferSize(0);
      const vtkIdType lifted = hvtest::LitPixels(scene.Render());
      std::cout << name << ", 64-byte block cap: " << capped << " pixels drawn, then " << lifted << " without it\n";
      HV_CHECK(capped == 0 && text.find("storage blocks of at most 64 bytes") != std::string::npos &&
          text.find("SHADER_STORAGE_BLOCKS") != std::string::npos,
        name << ": a mesh beyond the buffer cap was not refused with a message: " << text);
      HV_CHECK(lifted > 0.9 * litGood, name << ": not drawn again after lifting the cap");
      mapper->SetInputData(vectors);
      mapper->SetScalarModeToUsePointFieldData();
    }
    output->Reset();
    const vtkIdType beyond = hvtest::LitPixels(render("v", 5));
    std::cout << name << ", component 5 of 3: " << output->Errors << " errors, " << beyond << " pixels drawn\n";
    HV_CHECK(output->Errors >= 1 && beyond == 0, name << ": component 5 of a 3-component array was not refused");
  }
  return EXIT_SUCCESS;
}
