# ParaView tests, run by pvbatch; the plugin is loaded explicitly by path
# (PV_PLUGIN_PATH is cleared so that it is not auto-loaded a second time), with the
# expat shim preloaded as build/hexvolume-env.sh does (Plugin/ExpatCompat).
set(_hv_plugin "${HEXVOLUME_PLUGIN_DIR}/HexVolumePlugin.so")
foreach (test IN ITEMS TestPluginLoad TestHexahedralVolumeStructured)
  add_test(NAME "HexVolume::ParaView::${test}"
    COMMAND ParaView::pvbatch --force-offscreen-rendering "${CMAKE_CURRENT_SOURCE_DIR}/${test}.py" "${_hv_plugin}")
  set_tests_properties("HexVolume::ParaView::${test}" PROPERTIES
    ENVIRONMENT "PV_PLUGIN_PATH=;HEXVOLUME_DATA_DIR=${HEXVOLUME_DATA_DIR};LD_PRELOAD=${HEXVOLUME_EXPAT_COMPAT}"
    LABELS "HexVolume;paraview" TIMEOUT 600)
endforeach ()

# The GUI loads the plugin too and draws the volume in its render view (headless under
# Xvfb, --script): the view's image against the mesh's footprint and against pvbatch.
add_test(NAME "HexVolume::ParaView::TestPluginLoadGUI"
  COMMAND "${CMAKE_COMMAND}"
    "-DPARAVIEW=$<TARGET_FILE:ParaView::paraview>"
    "-DPVBATCH=$<TARGET_FILE:ParaView::pvbatch>"
    "-DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/TestPluginLoadGUI.py"
    "-DSCENE_SCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/HexahedralVolumeScene.py"
    "-DPLUGIN=${_hv_plugin}"
    "-DRESULT=${HEXVOLUME_TEST_OUTPUT_DIR}/TestPluginLoadGUI.txt"
    "-DOUTPUT=${HEXVOLUME_TEST_OUTPUT_DIR}/TestPluginLoadGUI"
    "-DPRELOAD=${HEXVOLUME_EXPAT_COMPAT}"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/TestPluginLoadGUI.cmake")
set_tests_properties("HexVolume::ParaView::TestPluginLoadGUI" PROPERTIES
  LABELS "HexVolume;paraview;window" TIMEOUT 600)

# The representation in pvbatch (every method, baseline, camera loop, two MPI ranks)
# against the VTK-only pipeline, whose Python package comes from the sibling VTK tree
# that scripts/lib.sh builds next to this one.
set(HEXVOLUME_VTK_TREE "${CMAKE_BINARY_DIR}/../vtk" CACHE PATH "The VTK-only build tree (for its Python package)")
add_test(NAME "HexVolume::ParaView::TestHexahedralVolumeRepresentation"
  COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/TestHexahedralVolumeRepresentation.py"
    "$<TARGET_FILE:ParaView::pvbatch>" "${_hv_plugin}"
    "${HEXVOLUME_BASELINE_DIR}/TestHexahedralVolumeRepresentation.png")
set_tests_properties("HexVolume::ParaView::TestHexahedralVolumeRepresentation" PROPERTIES
  ENVIRONMENT "PYTHONPATH=${HEXVOLUME_VTK_TREE}/lib/python3.11/site-packages;LD_LIBRARY_PATH=${HEXVOLUME_VTK_TREE}/lib;HEXVOLUME_DATA_DIR=${HEXVOLUME_DATA_DIR};HEXVOLUME_TEST_OUTPUT_DIR=${HEXVOLUME_TEST_OUTPUT_DIR};LD_PRELOAD=${HEXVOLUME_EXPAT_COMPAT}"
  LABELS "HexVolume;paraview;window" TIMEOUT 900)

# The boxes the representation hands ParaView to order the ranks by with Use Data
# Partitions, through ParaView's own ordering, without MPI.
add_executable(TestHexahedralVolumeOrderingBoxes TestHexahedralVolumeOrderingBoxes.cxx)
target_link_libraries(TestHexahedralVolumeOrderingBoxes PRIVATE
  HexVolume::HexVolumeParaView ParaView::RemotingViews VTK::CommonDataModel VTK::RenderingCore)
target_compile_options(TestHexahedralVolumeOrderingBoxes PRIVATE -Wall -Wextra)
add_test(NAME "HexVolume::ParaView::TestHexahedralVolumeOrderingBoxes"
  COMMAND TestHexahedralVolumeOrderingBoxes)
set_tests_properties("HexVolume::ParaView::TestHexahedralVolumeOrderingBoxes" PROPERTIES
  LABELS "HexVolume;paraview" TIMEOUT 300)

# Four MPI ranks against one, with a rank whose piece is empty and one whose piece has no
# hexahedra: redistributed (ParaView's default) and kept as made (Use Data Partitions,
# the ranks ordered by the cells of TestHexahedralVolumeOrderingBoxes).
find_program(HEXVOLUME_MPIEXEC NAMES mpiexec mpirun)
if (HEXVOLUME_MPIEXEC)
  foreach (mode IN ITEMS redistributed partitions)
    set(name "HexVolume::ParaView::TestHexahedralVolumePieces-${mode}")
    add_test(NAME "${name}"
      COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/TestHexahedralVolumePieces.py"
        "$<TARGET_FILE:ParaView::pvbatch>" "${_hv_plugin}" "${HEXVOLUME_MPIEXEC}" "${mode}")
    set_tests_properties("${name}" PROPERTIES
      ENVIRONMENT "HEXVOLUME_TEST_OUTPUT_DIR=${HEXVOLUME_TEST_OUTPUT_DIR};LD_PRELOAD=${HEXVOLUME_EXPAT_COMPAT}"
      LABELS "HexVolume;paraview;window" TIMEOUT 600)
  endforeach ()
endif ()
