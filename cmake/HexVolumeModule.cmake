# Build rules of the HexVolume::HexVolume module (declared by the root vtk.module;
# see HexVolumeModuleFile.cmake for why this file is included from the build tree).
get_filename_component(_hv_root "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)

# GLM: the numerics are written with GLM so that the C++ reads like the GLSL it mirrors.
vtk_module_find_package(PACKAGE glm)
# CGAL (exact orientation predicates, with GMP/MPFR) and TetGen (cells that need an
# interior point) are what vtkHexahedraToTetrahedra is built on.
vtk_module_find_package(PRIVATE PACKAGE CGAL)
vtk_module_find_package(PRIVATE PACKAGE TetGen)

set(_hv_rendering_classes
  vtkControlPointTable
  vtkHexahedralMesh
  vtkHexahedralRayCastMapper
  vtkMeshRayCastMapper
  vtkHexahedralReferenceRenderer
  vtkHexVolumeImageComparison
  vtkHexVolumeMapper
  vtkLinearizedTransferFunction
  vtkPartialPreIntegrationTable
  vtkPreIntegrationTable3D
  vtkPremultipliedOverBackground
  vtkRegularGridRayCastMapper
  vtkTetrahedralMesh
  vtkTetrahedralRayCastMapper)
set(_hv_filters_classes
  vtkHexahedraToTetrahedra
  vtkHexahedralMeshReader
  vtkHexahedralTestMeshSource
  vtkHexVolumeScalarReduction)

set(_hv_classes)
foreach (_hv_class IN LISTS _hv_rendering_classes)
  list(APPEND _hv_classes "${_hv_root}/Rendering/${_hv_class}")
endforeach ()
foreach (_hv_class IN LISTS _hv_filters_classes)
  list(APPEND _hv_classes "${_hv_root}/Filters/${_hv_class}")
endforeach ()

# Shaders stay .glsl files; they are embedded as C strings at build time, as VTK does.
set(_hv_shader_sources)
set(_hv_shader_headers)
foreach (_hv_shader IN ITEMS
    vtkHexahedralRayCastBoundaryFS vtkHexahedralRayCastBoundaryGS vtkHexahedralRayCastBoundaryVS
    vtkHexahedralRayCastCommon vtkHexahedralRayCastResolveCS vtkHexahedralRayCastResolveVS
    vtkRayCastCompositeFS vtkRayCastListCommon vtkRayCastResumeCommon vtkRayCastStorageCommon vtkTetrahedralRayCastBoundaryFS vtkTetrahedralRayCastBoundaryVS
    vtkTetrahedralRayCastCommon vtkTetrahedralRayCastResolveFS vtkRegularGridRayCastFS)
  vtk_encode_string(
    INPUT         "${_hv_root}/Rendering/glsl/${_hv_shader}.glsl"
    EXPORT_SYMBOL "HEXVOLUME_NO_EXPORT"
    EXPORT_HEADER "HexVolumeModule.h"
    HEADER_OUTPUT _hv_header
    SOURCE_OUTPUT _hv_source)
  list(APPEND _hv_shader_sources "${_hv_source}")
  list(APPEND _hv_shader_headers "${_hv_header}")
endforeach ()
# The GLSL twin of vtkHexVolumeNumerics.h (named apart from the C++ header).
vtk_encode_string(
  INPUT         "${_hv_root}/Rendering/glsl/vtkHexVolumeNumerics.glsl"
  NAME          vtkHexVolumeNumericsGLSL
  EXPORT_SYMBOL "HEXVOLUME_NO_EXPORT"
  EXPORT_HEADER "HexVolumeModule.h"
  HEADER_OUTPUT _hv_header
  SOURCE_OUTPUT _hv_source)
list(APPEND _hv_shader_sources "${_hv_source}")
list(APPEND _hv_shader_headers "${_hv_header}")

vtk_module_add_module(HexVolume::HexVolume
  CLASSES         ${_hv_classes}
  SOURCES         "${_hv_root}/Rendering/vtkHexVolumeNumerics.cxx"
                  "${_hv_root}/Rendering/vtkHexVolumeBlending.cxx"
                  "${_hv_root}/Rendering/vtkHexVolumeRayCastPasses.cxx" ${_hv_shader_sources}
  NOWRAP_HEADERS  "${_hv_root}/Rendering/vtkHexVolumeNumerics.h" "${_hv_root}/Rendering/vtkHexVolumeBlending.h"
  PRIVATE_HEADERS "${_hv_root}/Rendering/vtkHexVolumeRayCastPasses.h" ${_hv_shader_headers})
vtk_module_include(HexVolume::HexVolume
  PUBLIC
    "$<BUILD_INTERFACE:${_hv_root}/Rendering>"
    "$<BUILD_INTERFACE:${_hv_root}/Filters>")
# Public: vtkHexVolumeNumerics.h exposes GLM types (header-only library).
vtk_module_link(HexVolume::HexVolume PUBLIC glm::glm)
vtk_module_compile_options(HexVolume::HexVolume PRIVATE -Wall -Wextra)
# dlsym, for the expat workaround in vtkHexahedralMeshReader.
vtk_module_link(HexVolume::HexVolume PRIVATE ${CMAKE_DL_LIBS} CGAL::CGAL TetGen::TetGen)
