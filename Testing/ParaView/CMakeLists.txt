# ParaView tests, run by pvbatch; the plugin is loaded explicitly by path
# (PV_PLUGIN_PATH is cleared so that it is not auto-loaded a second time).
set(_hv_plugin "${HEXVOLUME_PLUGIN_DIR}/HexVolumePlugin.so")
foreach (test IN ITEMS TestPluginLoad)
  add_test(NAME "HexVolume::ParaView::${test}"
    COMMAND ParaView::pvbatch --force-offscreen-rendering "${CMAKE_CURRENT_SOURCE_DIR}/${test}.py" "${_hv_plugin}")
  set_tests_properties("HexVolume::ParaView::${test}" PROPERTIES
    ENVIRONMENT "PV_PLUGIN_PATH=;HEXVOLUME_DATA_DIR=${HEXVOLUME_DATA_DIR}"
    LABELS "HexVolume;paraview" TIMEOUT 600)
endforeach ()
