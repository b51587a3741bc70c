add_executable(hexvolume-render
  hexvolume-render/main.cxx
  hexvolume-render/IsolatedRead.cxx
  hexvolume-render/Messages.cxx
  hexvolume-render/Methods.cxx
  hexvolume-render/Options.cxx
  hexvolume-render/Output.cxx
  hexvolume-render/Render.cxx
  hexvolume-render/Scene.cxx
  hexvolume-render/VtkMappers.cxx
  hexvolume-render/WindowDisplay.cxx)
target_link_libraries(hexvolume-render PRIVATE
  HexVolume::HexVolume
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::CommonMath VTK::CommonSystem
  VTK::FiltersCore VTK::FiltersGeneral VTK::IOImage VTK::IOLegacy
  VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingVolume VTK::RenderingVolumeOpenGL2 VTK::opengl VTK::vtksys)
# The render window's X connection is opened by the CLI (WindowDisplay.h).
find_package(X11)
if (X11_FOUND)
  target_link_libraries(hexvolume-render PRIVATE X11::X11)
  target_compile_definitions(hexvolume-render PRIVATE HEXVOLUME_HAVE_X11)
endif ()
target_compile_options(hexvolume-render PRIVATE -Wall -Wextra)
vtk_module_autoinit(TARGETS hexvolume-render
  MODULES HexVolume::HexVolume VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
install(TARGETS hexvolume-render RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
