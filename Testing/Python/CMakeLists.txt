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

# Corrupt files through the CLI (mutants of the shipped datasets, exit 0 or 2 with one
# line, never a signal). Tiny renders with the default method, so it needs the window.
add_test(NAME "HexVolume::Python::TestReaderFuzz"
  COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/TestReaderFuzz.py")
set_tests_properties("HexVolume::Python::TestReaderFuzz" PROPERTIES
  ENVIRONMENT "${_hv_python_env};HEXVOLUME_FUZZ_MUTANTS=200" LABELS "HexVolume;python;window" TIMEOUT 1200
  COST 120) # started early, as the long C++ tests (Testing/Cxx)
set_tests_properties("HexVolume::Python::TestCommandLine" PROPERTIES COST 80)
# In the sanitized tree (scripts/test --sanitize runs the tests labelled cxx and not
# window), the same mutants with the CPU reference method: what runs is
# the CLI's C++ (the readers, our checks, the mesh), which needs no window. A signal
# lets the child die as it would unsanitized (handle_segv=0: a reader's crash is an
# outcome the CLI handles); any report the sanitizers write is a failure.
if (CMAKE_CXX_FLAGS MATCHES "-fsanitize=address")
  add_test(NAME "HexVolume::ReaderFuzzSanitized"
    COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/TestReaderFuzz.py")
  set_tests_properties("HexVolume::ReaderFuzzSanitized" PROPERTIES
    ENVIRONMENT "${_hv_python_env};HEXVOLUME_FUZZ_MUTANTS=200;HEXVOLUME_FUZZ_METHOD=reference;HEXVOLUME_FUZZ_SANITIZER_LOGS=1"
    LABELS "HexVolume;cxx" TIMEOUT 900)
endif ()

# The benchmark's smoke mode (seconds): every stage runs and writes its outputs; the
# real runs are scripts/bench (--quick, or the full run), never timed tests.
add_test(NAME "HexVolume::BenchmarkSmoke"
  COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/../Benchmark/hexvolume_bench.py" --smoke
    --output "${HEXVOLUME_TEST_OUTPUT_DIR}/bench-smoke")
set_tests_properties("HexVolume::BenchmarkSmoke" PROPERTIES
  ENVIRONMENT "${_hv_python_env}" LABELS "HexVolume;python;window" TIMEOUT 600)
