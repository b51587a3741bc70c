# ParaView glue only: the server-manager XML and the representation module
# (Plugin/Representation); every algorithm is in the HexVolume module.
paraview_add_plugin(HexVolumePlugin
  VERSION            "${PROJECT_VERSION}"
  MODULES            HexVolume::HexVolume HexVolume::HexVolumeParaView
  MODULE_FILES       "${HEXVOLUME_MODULE_FILE}" "${CMAKE_CURRENT_SOURCE_DIR}/Representation/vtk.module"
  SERVER_MANAGER_XML HexVolume.xml HexVolumeRepresentation.xml)
