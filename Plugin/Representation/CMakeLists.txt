vtk_module_add_module(HexVolume::HexVolumeParaView
  CLASSES vtkHexahedralVolumeRepresentation)
vtk_module_set_properties(HexVolume::HexVolumeParaView CXX_STANDARD 17)
target_compile_options(HexVolumeParaView PRIVATE -Wall -Wextra)
