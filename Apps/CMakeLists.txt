add_executable(hexvolume-render
  hexvolume-render/main.cxx
  hexvolume-render/IsolatedRead.cxx
  hexvolume-render/Messages.cxx
  hexvolume-render/Methods.cxx
  hexvolume-render/Options.cxx
  hexvolume-render/Output.cxx
  hexvolume-render/Render.cxx
  hexvolume-render/Scene.cxx
  hexvolume-render/VtkMappers.cxx)
target_link_libraries(hexvolume-render PRIVATE
  HexVolume::HexVolume
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::CommonMath VTK::CommonSystem
  VTK::FiltersCore VTK::FiltersGeneral VTK::IOImage VTK::IOLegacy
  VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingVolume VTK::RenderingVolumeOpenGL2 VTK::opengl VTK::vtksys)
target_compile_options(hexvolume-render PRIVATE -Wall -Wextra)
vtk_module_autoinit(TARGETS hexvolume-render
  MODULES HexVolume::HexVolume VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
install(TARGETS hexvolume-render RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
