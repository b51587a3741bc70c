// vtkMeshRayCastMapper's Profile switch: with it on, every pass of the frame is timed
// (> 0 s where the pass runs) and the profile shader variant's counters agree with
// each other and with the ordinary counters (pieces >= segments, six patch tests or
// more per hexahedron walked, psi reads four per adaptive piece at most, covered
// pixels within the viewport); with it off the profile getters read 0; and the image
// is the same with and without it (the counting changes no result), for the
// hexahedral mapper with both integration methods and for the tetrahedral one.
#include "HexVolumeMapperTestUtilities.h"

#include "vtkHexahedraToTetrahedra.h"
#include "vtkTetrahedralRayCastMapper.h"

#include <cstdlib>
#include <string>

namespace
{
constexpr int kSize = 96;

// Everything Profile adds, of the last frame.
struct Profiled
{
  double Boundary, Resolve, Composite;
  vtkIdType Segments, Pieces, PatchTests, NodeReads, PsiReads, Covered;
  int Dispatches;
};

Profiled Read(vtkMeshRayCastMapper* m)
{
  return Profiled{ m->GetLastBoundaryPassTime(), m->GetLastResolvePassTime(), m->GetLastCompositePassTime(),
    m->GetLastNumberOfCellSegments(), m->GetLastNumberOfIntegratedPieces(), m->GetLastNumberOfPatchTests(),
    m->GetLastNumberOfTransferFunctionReads(), m->GetLastNumberOfPsiTableReads(), m->GetLastNumberOfCoveredPixels(),
    m->GetLastNumberOfDispatches() };
}

void Print(const std::string& name, const Profiled& p)
{
  std::cout << name << ": boundary " << p.Boundary << " s, resolve " << p.Resolve << " s, composite " << p.Composite
            << " s, " << p.Dispatches << " dispatches; segments " << p.Segments << ", pieces " << p.Pieces
            << ", patch tests " << p.PatchTests << ", node reads " << p.NodeReads << ", psi reads " << p.PsiReads
            << ", covered pixels " << p.Covered << "\n";
}

// Off, on, off again in the same window: the same image each time, the profile getters
// 0 when off, and on: times and counters as they must be. `hexahedral`: the resumable
// resolve that counts; `adaptive`: pieces read the psi table.
int CheckProfile(const std::string& name, hvtest::MapperScene& scene, vtkMeshRayCastMapper* mapper, bool hexahedral,
  bool adaptive)
{
  scene.Volume->SetMapper(mapper);
  mapper->ProfileOff();
  vtkSmartPointer<vtkImageData> plain = scene.Render();
  const Profiled off = Read(mapper);
  const int variants = mapper->GetNumberOfShaderVariants();
  mapper->ProfileOn();
  vtkSmartPointer<vtkImageData> profiled = scene.Render();
  const Profiled on = Read(mapper);
  mapper->ProfileOff();
  vtkSmartPointer<vtkImageData> again = scene.Render();
  const Profiled offAgain = Read(mapper);
  Print(name + " (profile)", on);

  HV_CHECK(mapper->GetNumberOfShaderVariants() == variants + 1, name << ": Profile is not a shader variant of its own");
  for (const Profiled* p : { &off, &offAgain })
  {
    HV_CHECK(p->Boundary == 0.0 && p->Resolve == 0.0 && p->Composite == 0.0,
      name << ": pass times without Profile");
    HV_CHECK(p->Pieces == 0 && p->PatchTests == 0 && p->NodeReads == 0 && p->PsiReads == 0 && p->Covered == 0,
      name << ": profile counters without Profile");
  }
  for (vtkImageData* image : { profiled.Get(), again.Get() })
  {
    const hvtest::ImageErrors e = hvtest::Compare8Bit(plain, image);
    HV_CHECK(e.NonFinite == 0 && e.Maximum == 0.0, name << ": the image changed with Profile (max " << e.Maximum << ")");
  }
  HV_CHECK(hvtest::LitPixels(plain) > kSize * kSize / 10, name << ": the mesh is not in view");
  HV_CHECK(on.Segments > 0 && on.Segments == off.Segments, name << ": segments " << on.Segments << " with Profile, "
                                                                 << off.Segments << " without");
  HV_CHECK(on.Boundary > 0.0 && on.Resolve > 0.0, name << ": pass times not measured");
  if (!hexahedral)
  {
    // The fragment resolve composites as it goes and counts no profile counter.
    HV_CHECK(on.Composite == 0.0 && on.Dispatches == 0, name << ": a fragment resolve with a composite pass");
    return EXIT_SUCCESS;
  }
  HV_CHECK(on.Composite > 0.0, name << ": composite pass not timed");
  HV_CHECK(on.Dispatches >= 1 && on.Dispatches == off.Dispatches, name << ": dispatches " << on.Dispatches);
  HV_CHECK(on.Pieces >= on.Segments, name << ": fewer pieces than segments");
  // Each segment tries the six faces of its cell for an exit (twice for a stalled ray).
  HV_CHECK(on.PatchTests >= 6 * on.Segments, name << ": fewer than six patch tests per segment");
  HV_CHECK(on.NodeReads > 0, name << ": no transfer-function reads");
  if (adaptive)
  {
    HV_CHECK(on.PsiReads > 0 && on.PsiReads <= 4 * on.Pieces, name << ": psi reads " << on.PsiReads);
  }
  else
  {
    HV_CHECK(on.PsiReads == 0, name << ": the quadrature read the psi table");
  }
  HV_CHECK(on.Covered > 0 && on.Covered <= kSize * kSize && on.Covered >= hvtest::LitPixels(plain),
    name << ": covered pixels " << on.Covered << " (lit " << hvtest::LitPixels(plain) << ")");
  return EXIT_SUCCESS;
}
}

int TestMeshRayCastMapperProfile(int, char*[])
{
  vtkNew<vtkHexahedralTestMeshSource> source;
  source->Update();
  vtkUnstructuredGrid* mesh = source->GetOutput();
  double bounds[6];
  mesh->GetBounds(bounds);

  hvtest::MapperScene scene(kSize, kSize);
  scene.Window->SetMultiSamples(0);
  double range[2];
  mesh->GetPointData()->GetScalars()->GetRange(range);
  hvtest::CoolToWarm(scene.Property, range[0], range[1], 0.2);
  hvtest::AimCamera(scene.Camera(), bounds, 30.0, 25.0);

  vtkHexahedralRayCastMapper* hex = scene.Mapper;
  hex->SetInputData(mesh);
  hex->SetIntegrationMethodToAdaptiveLinear();
  if (CheckProfile("hexahedral adaptive", scene, hex, true, true) != EXIT_SUCCESS)
  {
    return EXIT_FAILURE;
  }
  hex->SetIntegrationMethodToQuadrature();
  hex->SetQuadratureOrder(4);
  if (CheckProfile("hexahedral quadrature 4", scene, hex, true, false) != EXIT_SUCCESS)
  {
    return EXIT_FAILURE;
  }
  hvtest::ExitOnGLError(scene.Window, "the hexahedral frames");

  vtkNew<vtkHexahedraToTetrahedra> split;
  split->SetInputData(mesh);
  split->Update();
  vtkNew<vtkTetrahedralRayCastMapper> tet;
  tet->SetInputData(split->GetOutput());
  if (CheckProfile("tetrahedral", scene, tet, false, true) != EXIT_SUCCESS)
  {
    return EXIT_FAILURE;
  }
  scene.Volume->SetMapper(scene.Mapper);
  tet->ReleaseGraphicsResources(scene.Window);
  hvtest::ExitOnGLError(scene.Window, "the tetrahedral frames");

  vtkNew<vtkHexahedralRayCastMapper> printed;
  printed->ProfileOn();
  std::ostringstream text;
  printed->Print(text);
  HV_CHECK(text.str().find("Profile: 1") != std::string::npos, "PrintSelf does not show Profile");
  std::cout << "OK\n";
  return EXIT_SUCCESS;
}
