cmake_minimum_required(VERSION 3.16)
# C is needed as well: VTK's VTK::mpi target (pulled in through ParaView) needs MPI's C target.
project(HexVolume VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# Plugins must be shared libraries, or LoadPlugin() cannot load them.
set(BUILD_SHARED_LIBS ON)
if (NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif ()

option(HEXVOLUME_BUILD_PARAVIEW_PLUGIN
  "Build the module as a ParaView plugin (find_package(ParaView)) instead of the VTK-only tree" OFF)
option(BUILD_TESTING "Build the tests" ON)
set(HEXVOLUME_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data"
  CACHE PATH "Folder holding the shared test datasets (bluntfin, disk_out_ref, ...)")
set(HEXVOLUME_ENV_DIR "${CMAKE_BINARY_DIR}/.."
  CACHE PATH "Folder that receives hexvolume-env.sh, which sources the environment of every tree built beside it")

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")

if (BUILD_TESTING)
  include(CTest)
endif ()

include(HexVolumeModuleFile)  # defines HEXVOLUME_MODULE_FILE (see the file for why)

if (HEXVOLUME_BUILD_PARAVIEW_PLUGIN)
  find_package(ParaView 5.11 REQUIRED)
  paraview_plugin_scan(
    PLUGIN_FILES      "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
    PROVIDES_PLUGINS  hexvolume_plugins
    ENABLE_BY_DEFAULT ON)
  paraview_plugin_build(
    PLUGINS           ${hexvolume_plugins}
    RUNTIME_DESTINATION "${CMAKE_INSTALL_BINDIR}"
    LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    LIBRARY_SUBDIRECTORY "paraview-${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}/plugins"
    TARGET            HexVolume::paraview_plugins
    AUTOLOAD          ${hexvolume_plugins})
  set(HEXVOLUME_EXPAT_COMPAT "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/libhexvolume_expat_compat.so")
  set(HEXVOLUME_PLUGIN_DIR
    "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/paraview-${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}/plugins/HexVolumePlugin")
else ()
  find_package(VTK 9.2 REQUIRED COMPONENTS
    CommonCore CommonDataModel CommonExecutionModel CommonMath CommonTransforms
    RenderingCore RenderingOpenGL2 RenderingVolume RenderingVolumeOpenGL2
    IOXML IOLegacy IOExodus IOImage FiltersCore FiltersGeneral FiltersGeometry FiltersSources
    InteractionStyle RenderingFreeType TestingCore TestingRendering Python WrappingPythonCore)
  vtk_module_scan(
    MODULE_FILES     "${HEXVOLUME_MODULE_FILE}"
    REQUEST_MODULES  HexVolume::HexVolume
    PROVIDES_MODULES hexvolume_modules
    ENABLE_TESTS     OFF)
  vtk_module_build(
    MODULES            ${hexvolume_modules}
    INSTALL_EXPORT     HexVolume
    CMAKE_DESTINATION  "${CMAKE_INSTALL_LIBDIR}/cmake/HexVolume"
    HEADERS_DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/hexvolume"
    VERSION            "${PROJECT_VERSION}")

  # Python: package `hexvolume`, importable by /usr/bin/python3 next to `import vtk`.
  vtk_module_python_default_destination(HEXVOLUME_PYTHON_DESTINATION)
  vtk_module_wrap_python(
    MODULES             ${hexvolume_modules}
    TARGET              HexVolume::WrappedPython
    PYTHON_PACKAGE      "hexvolume"
    MODULE_DESTINATION  "${HEXVOLUME_PYTHON_DESTINATION}"
    CMAKE_DESTINATION   "${CMAKE_INSTALL_LIBDIR}/cmake/HexVolume"
    LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    INSTALL_HEADERS     OFF
    BUILD_STATIC        OFF)
  set(HEXVOLUME_PYTHON_DIR "${CMAKE_BINARY_DIR}/${HEXVOLUME_PYTHON_DESTINATION}")
  configure_file(cmake/hexvolume__init__.py.in "${HEXVOLUME_PYTHON_DIR}/hexvolume/__init__.py" COPYONLY)
  install(FILES "${HEXVOLUME_PYTHON_DIR}/hexvolume/__init__.py"
    DESTINATION "${HEXVOLUME_PYTHON_DESTINATION}/hexvolume")

  # find_package(HexVolume) from the build tree (-DHexVolume_DIR=build/vtk/lib/cmake/HexVolume)
  # or from an installation.
  configure_file(cmake/HexVolumeConfig.cmake.in
    "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/cmake/HexVolume/HexVolumeConfig.cmake" @ONLY)
  install(FILES "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/cmake/HexVolume/HexVolumeConfig.cmake"
    DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/HexVolume")

  add_subdirectory(Apps)
endif ()

if (BUILD_TESTING)
  add_subdirectory(Testing)
endif ()

include(HexVolumeEnvironment)
