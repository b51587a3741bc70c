paraview_add_plugin(HexVolumePlugin
  VERSION            "${PROJECT_VERSION}"
  MODULES            HexVolume::HexVolume
  MODULE_FILES       "${HEXVOLUME_MODULE_FILE}"
  SERVER_MANAGER_XML HexVolume.xml)
