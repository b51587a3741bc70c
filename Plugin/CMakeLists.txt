# ParaView glue only: the server-manager XML and the representation module
# (Plugin/Representation); every algorithm is in the HexVolume module.
paraview_add_plugin(HexVolumePlugin
  VERSION            "${PROJECT_VERSION}"
  MODULES            HexVolume::HexVolume HexVolume::HexVolumeParaView
  MODULE_FILES       "${HEXVOLUME_MODULE_FILE}" "${CMAKE_CURRENT_SOURCE_DIR}/Representation/vtk.module"
  SERVER_MANAGER_XML HexVolume.xml HexVolumeRepresentation.xml)

# Run-time workaround for ParaView's own XML readers on updated Debian 12 (see the
# file): preloaded by build/hexvolume-env.sh and the ParaView tests.
add_library(hexvolume_expat_compat SHARED ExpatCompat/hexvolume_expat_compat.c)
target_link_libraries(hexvolume_expat_compat PRIVATE ${CMAKE_DL_LIBS})
target_compile_options(hexvolume_expat_compat PRIVATE -Wall -Wextra)
set_target_properties(hexvolume_expat_compat PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
install(TARGETS hexvolume_expat_compat LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}")
