// GL hygiene of every method of vtkHexVolumeMapper: no GL error while it renders (the
// mappers' own checks are compiled out of release builds, so glGetError is asked
// here), and after ReleaseGraphicsResources no buffer, texture, vertex array or
// framebuffer it created is left (every GL name is probed before and after; the
// shader programs belong to the window's shader cache).
#include "HexVolumeMapperTestUtilities.h"

#include "vtkHexVolumeMapper.h"

#include <cstdlib>
#include <set>

namespace
{
struct LiveNames
{
  std::set<GLuint> Buffers, Textures, VertexArrays, Framebuffers;
};

LiveNames Probe(vtkRenderWindow* window)
{
  window->MakeCurrent();
  LiveNames live;
  for (GLuint name = 1; name < 4096; ++name)
  {
    if (glIsBuffer(name))
    {
      live.Buffers.insert(name);
    }
    if (glIsTexture(name))
    {
      live.Textures.insert(name);
    }
    if (glIsVertexArray(name))
    {
      live.VertexArrays.insert(name);
    }
    if (glIsFramebuffer(name))
    {
      live.Framebuffers.insert(name);
    }
  }
  return live;
}

size_t Left(const std::set<GLuint>& before, const std::set<GLuint>& after)
{
  size_t n = 0;
  for (GLuint name : after)
  {
    n += before.count(name) ? 0 : 1;
  }
  return n;
}
}

int TestGraphicsResources(int, char*[])
{
  vtkNew<vtkHexahedralTestMeshSource> source;
  source->SetResolution(6, 8, 4);
  source->Update();
  vtkUnstructuredGrid* mesh = source->GetOutput();
  double bounds[6], range[2];
  mesh->GetBounds(bounds);
  mesh->GetPointData()->GetScalars()->GetRange(range);

  vtkNew<vtkRenderWindow> window;
  window->SetSize(64, 64);
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  hvtest::AimCamera(renderer->GetActiveCamera(), bounds, 30.0, 25.0);
  window->Render(); // the window's own objects exist from here on
  hvtest::ExitOnGLError(window, "the first, empty render");

  for (int method = vtkHexVolumeMapper::QUADRATURE; method <= vtkHexVolumeMapper::REGULAR_PREINTEGRATED; ++method)
  {
    const LiveNames before = Probe(window);
    {
      vtkNew<vtkHexVolumeMapper> mapper;
      mapper->SetMethod(method);
      mapper->SetSampleDimensions(32, 32, 32);
      mapper->SetInputData(mesh);
      vtkNew<vtkVolumeProperty> property;
      hvtest::CoolToWarm(property, range[0], range[1], 0.1);
      vtkNew<vtkVolume> volume;
      volume->SetMapper(mapper);
      volume->SetProperty(property);
      renderer->AddVolume(volume);
      for (int frame = 0; frame < 3; ++frame)
      {
        renderer->GetActiveCamera()->Azimuth(10.0);
        window->Render();
        hvtest::ExitOnGLError(window, vtkHexVolumeMapper::GetMethodName(method));
      }
      const LiveNames during = Probe(window);
      renderer->RemoveVolume(volume);
      mapper->ReleaseGraphicsResources(window);
      hvtest::ExitOnGLError(window, "ReleaseGraphicsResources");
      const LiveNames after = Probe(window);
      const size_t created = Left(before.Buffers, during.Buffers) + Left(before.Textures, during.Textures) +
        Left(before.VertexArrays, during.VertexArrays) + Left(before.Framebuffers, during.Framebuffers);
      const size_t buffers = Left(before.Buffers, after.Buffers), textures = Left(before.Textures, after.Textures),
                   arrays = Left(before.VertexArrays, after.VertexArrays),
                   framebuffers = Left(before.Framebuffers, after.Framebuffers);
      std::cout << vtkHexVolumeMapper::GetMethodName(method) << ": " << created << " GL objects while rendering; left "
                << "after release: " << buffers << " buffers, " << textures << " textures, " << arrays
                << " vertex arrays, " << framebuffers << " framebuffers\n";
      HV_CHECK(created > 0, "the probe saw no object being created");
      HV_CHECK(buffers + textures + arrays + framebuffers == 0,
        vtkHexVolumeMapper::GetMethodName(method) << ": GL objects left after ReleaseGraphicsResources");
    }
    window->Render();
    hvtest::ExitOnGLError(window, "an empty render after the release");
  }
  return EXIT_SUCCESS;
}
