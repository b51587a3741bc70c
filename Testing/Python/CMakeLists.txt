# Python tests, run by the Python that imports ParaView's VTK (/usr/bin/python3).
set(_hv_python_env
  "PYTHONPATH=${HEXVOLUME_PYTHON_DIR}"
  "LD_LIBRARY_PATH=${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}"
  "HEXVOLUME_DATA_DIR=${HEXVOLUME_DATA_DIR}"
  "HEXVOLUME_BAD_DATA_DIR=${CMAKE_CURRENT_SOURCE_DIR}/../Data/Bad"
  "HEXVOLUME_TEST_OUTPUT_DIR=${HEXVOLUME_TEST_OUTPUT_DIR}"
  "HEXVOLUME_RENDER=$<TARGET_FILE:hexvolume-render>")
foreach (test IN ITEMS TestPythonPipeline TestCommandLine TestReferenceRealData TestHexahedralMeshReader)
  add_test(NAME "HexVolume::Python::${test}"
    COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/${test}.py")
  set_tests_properties("HexVolume::Python::${test}" PROPERTIES
    ENVIRONMENT "${_hv_python_env}" LABELS "HexVolume;python" TIMEOUT 600)
endforeach ()

# The benchmark's smoke mode (seconds): every stage runs and writes its outputs; the
# real runs are scripts/bench (--quick, or the full run), never timed tests.
add_test(NAME "HexVolume::BenchmarkSmoke"
  COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/../Benchmark/hexvolume_bench.py" --smoke
    --output "${HEXVOLUME_TEST_OUTPUT_DIR}/bench-smoke")
set_tests_properties("HexVolume::BenchmarkSmoke" PROPERTIES
  ENVIRONMENT "${_hv_python_env}" LABELS "HexVolume;python;window" TIMEOUT 600)
