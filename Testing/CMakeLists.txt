set(HEXVOLUME_BASELINE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/Data/Baseline")
set(HEXVOLUME_TEST_OUTPUT_DIR "${CMAKE_BINARY_DIR}/Testing/Temporary")
file(MAKE_DIRECTORY "${HEXVOLUME_TEST_OUTPUT_DIR}")

if (HEXVOLUME_BUILD_PARAVIEW_PLUGIN)
  add_subdirectory(ParaView)
else ()
  add_subdirectory(Cxx)
  add_subdirectory(Python)
endif ()

# The README's C++ usage, built as an outside project against this build tree.
if (NOT HEXVOLUME_BUILD_PARAVIEW_PLUGIN)
  add_test(NAME HexVolume::ConsumerProject
    COMMAND "${CMAKE_CTEST_COMMAND}"
      --build-and-test "${CMAKE_CURRENT_SOURCE_DIR}/Consumer" "${CMAKE_CURRENT_BINARY_DIR}/Consumer"
      --build-generator "${CMAKE_GENERATOR}"
      --build-options
        "-DHexVolume_DIR=${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/cmake/HexVolume"
        "-DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}"
        # The same flags as this tree (a sanitized build needs its runtime linked in).
        "-DCMAKE_CXX_FLAGS=${CMAKE_CXX_FLAGS}"
        "-DCMAKE_EXE_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
      --test-command consumer)
  set_tests_properties(HexVolume::ConsumerProject PROPERTIES
    LABELS "HexVolume;cxx"
    ENVIRONMENT "LD_LIBRARY_PATH=${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}" TIMEOUT 600)
endif ()
