# C++ tests, VTK style: one driver (create_test_sourcelist with VTK's rendering test
# driver), each test run with -D <data> -T <temporary> -V <baseline>.
set(_vtk_build_TEST_OUTPUT_DIRECTORY "${HEXVOLUME_TEST_OUTPUT_DIR}")
include("${VTK_DIR}/vtkTestingRenderingDriver.cmake")

set(hexvolume_cxx_tests
  TestBilinearPatch.cxx
  TestBlendNumerics.cxx
  TestHexahedraToTetrahedra.cxx
  TestHexahedraToTetrahedraRandom.cxx
  TestControlPointTable.cxx
  TestGaussLegendre.cxx
  TestGraphicsResources.cxx
  TestHexahedralRayCastMapperAccuracy.cxx
  TestHexahedralRayCastMapperBrokenMeshes.cxx
  TestHexahedralRayCastMapperDegenerateTransferFunctions.cxx
  TestHexahedralRayCastMapperEmptySpace.cxx
  TestHexahedralRayCastMapperBlendModes.cxx
  TestHexahedralRayCastMapperErrorTolerance.cxx
  TestHexahedralRayCastMapperExtremeCellSizes.cxx
  TestHexahedralRayCastMapperExtremeExtinction.cxx
  TestHexahedralRayCastMapperExtremeScalarRanges.cxx
  TestHexahedralRayCastMapperFarFromOrigin.cxx
  TestHexahedralRayCastMapperGrazingRays.cxx
  TestHexahedralRayCastMapperImage.cxx
  TestHexahedralRayCastMapperImageSampleDistance.cxx
  TestHexahedralRayCastMapperLongRays.cxx
  TestHexahedralRayCastMapperMixedCells.cxx
  TestHexahedralRayCastMapperNonFiniteScalars.cxx
  TestHexahedralRayCastMapperScenes.cxx
  TestHexahedralRayCastMapperTriangularFaces.cxx
  TestHexahedralRayCastMapperUploads.cxx
  TestHexahedralRayCastMapperWatertight.cxx
  TestHexahedralRayCastMapperViewports.cxx
  TestHexahedralTestMeshSource.cxx
  TestHexVolumeMapper.cxx
  TestHexVolumeMapperBadInput.cxx
  TestHexVolumeMapperLeftHandedTwins.cxx
  TestHexVolumeMapperScalarRange.cxx
  TestImageComparison.cxx
  TestLinearizedTransferFunction.cxx
  TestMeshRayCastMapperLifetime.cxx
  TestMeshRayCastMapperProfile.cxx
  TestMeshRayCastMapperSplitBuffers.cxx
  TestPartialPreIntegration.cxx
  TestPreIntegrationTable3D.cxx
  TestReferenceBlendModes.cxx
  TestReferenceClosedForms.cxx
  TestReferenceImage.cxx
  TestReferenceInvariance.cxx
  TestRegularGridRayCastMapper.cxx
  TestRegularGridRayCastMapperImage.cxx
  TestSegmentIntegration.cxx
  TestSegmentSplitting.cxx
  TestTetrahedralRayCastMapper.cxx
  TestTetrahedralRayCastMapperImage.cxx)
# Tests that open a render window (need an X server: scripts/test runs ctest under Xvfb).
set(hexvolume_window_tests TestHexahedralTestMeshSource TestHexahedralRayCastMapperAccuracy
  TestHexahedralRayCastMapperWatertight TestHexahedralRayCastMapperScenes TestHexahedralRayCastMapperViewports
  TestHexahedralRayCastMapperUploads TestTetrahedralRayCastMapper TestRegularGridRayCastMapper
  TestHexVolumeMapper TestHexahedralRayCastMapperMixedCells
  TestHexahedralRayCastMapperExtremeExtinction TestHexahedralRayCastMapperFarFromOrigin
  TestHexahedralRayCastMapperExtremeCellSizes TestHexahedralRayCastMapperExtremeScalarRanges
  TestHexahedralRayCastMapperDegenerateTransferFunctions TestHexahedralRayCastMapperGrazingRays
  TestHexahedralRayCastMapperNonFiniteScalars TestHexVolumeMapperLeftHandedTwins TestHexVolumeMapperScalarRange
  TestHexahedralRayCastMapperBrokenMeshes TestHexVolumeMapperBadInput TestGraphicsResources
  TestMeshRayCastMapperLifetime TestHexahedralRayCastMapperTriangularFaces TestHexahedralRayCastMapperEmptySpace
  TestMeshRayCastMapperProfile TestHexahedralRayCastMapperLongRays TestHexahedralRayCastMapperImageSampleDistance
  TestHexahedralRayCastMapperErrorTolerance TestHexahedralRayCastMapperBlendModes
  TestMeshRayCastMapperSplitBuffers)

create_test_sourcelist(hexvolume_cxx_sources HexVolumeCxxTests.cxx ${hexvolume_cxx_tests}
  EXTRA_INCLUDE vtkTestingObjectFactory.h)
add_executable(HexVolumeCxxTests ${hexvolume_cxx_sources})
target_link_libraries(HexVolumeCxxTests PRIVATE
  HexVolume::HexVolume
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::CommonMath VTK::CommonSystem
  VTK::FiltersGeometry VTK::FiltersSources VTK::InteractionStyle VTK::RenderingCore VTK::RenderingVolume
  VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::opengl VTK::FiltersCore VTK::RenderingFreeType VTK::TestingCore VTK::TestingRendering VTK::vtksys)
# The random tetrahedralisation test checks orientations exactly, in GMP's rationals
# (independent of the CGAL predicates the filter uses, and without CGAL's compile flags).
find_library(HEXVOLUME_GMPXX_LIBRARY gmpxx REQUIRED)
find_library(HEXVOLUME_GMP_LIBRARY gmp REQUIRED)
target_link_libraries(HexVolumeCxxTests PRIVATE ${HEXVOLUME_GMPXX_LIBRARY} ${HEXVOLUME_GMP_LIBRARY})
target_compile_options(HexVolumeCxxTests PRIVATE -Wall -Wextra)
vtk_module_autoinit(TARGETS HexVolumeCxxTests
  MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::InteractionStyle VTK::RenderingFreeType HexVolume::HexVolume)

# One source, two ctest entries each: regression images of the hexahedral mapper with
# each integration method, the tetrahedral one with each split, the regular-grid one
# with each classification; the long-ray test at each refinement of the built-in mesh.
set(hexvolume_image_tests TestHexahedralRayCastMapperImage TestTetrahedralRayCastMapperImage
  TestRegularGridRayCastMapperImage TestHexahedralRayCastMapperLongRays)
foreach (variant IN ITEMS
    "TestHexahedralRayCastMapperImage;Quadrature;TestHexahedralRayCastMapperQuadratureImage"
    "TestHexahedralRayCastMapperImage;Adaptive;TestHexahedralRayCastMapperAdaptiveImage"
    "TestTetrahedralRayCastMapperImage;Five;TestTetrahedralRayCastMapperFiveImage"
    "TestTetrahedralRayCastMapperImage;Six;TestTetrahedralRayCastMapperSixImage"
    "TestRegularGridRayCastMapperImage;Post;TestRegularGridRayCastMapperPostImage"
    "TestRegularGridRayCastMapperImage;PreInt;TestRegularGridRayCastMapperPreIntImage"
    "TestHexahedralRayCastMapperLongRays;63;TestHexahedralRayCastMapperLongRays63"
    "TestHexahedralRayCastMapperLongRays;80;TestHexahedralRayCastMapperLongRays80")
  list(GET variant 0 function)
  list(GET variant 1 argument)
  list(GET variant 2 name)
  string(TOLOWER "${argument}" argument)
  add_test(NAME "HexVolume::${name}"
    COMMAND HexVolumeCxxTests ${function} ${argument}
      -D "${HEXVOLUME_DATA_DIR}"
      -T "${HEXVOLUME_TEST_OUTPUT_DIR}"
      -V "${HEXVOLUME_BASELINE_DIR}/${name}.png")
  set_tests_properties("HexVolume::${name}" PROPERTIES LABELS "HexVolume;cxx;window" TIMEOUT 600)
endforeach ()
# A fresh tree has no timings for ctest to order the tests by: the longest start first
# (seconds on 2 loaded cores), so that -j does not end waiting on them.
set_tests_properties("HexVolume::TestHexahedralRayCastMapperLongRays80" PROPERTIES COST 300)
set_tests_properties("HexVolume::TestHexahedralRayCastMapperLongRays63" PROPERTIES COST 200)

foreach (test_file IN LISTS hexvolume_cxx_tests)
  get_filename_component(test_name "${test_file}" NAME_WE)
  if (test_name IN_LIST hexvolume_image_tests)
    continue ()
  endif ()
  add_test(NAME "HexVolume::${test_name}"
    COMMAND HexVolumeCxxTests ${test_name}
      -D "${HEXVOLUME_DATA_DIR}"
      -T "${HEXVOLUME_TEST_OUTPUT_DIR}"
      -V "${HEXVOLUME_BASELINE_DIR}/${test_name}.png")
  set(labels "HexVolume;cxx")
  if (test_name IN_LIST hexvolume_window_tests)
    list(APPEND labels "window")
  endif ()
  set_tests_properties("HexVolume::${test_name}" PROPERTIES LABELS "${labels}" TIMEOUT 600)
endforeach ()
# 10^4 random cells, TetGen in child processes: bounded (2 loaded cores, measured well under).
set_tests_properties("HexVolume::TestHexahedraToTetrahedraRandom" PROPERTIES TIMEOUT 60)
