# A VTK application using HexVolume as the README says: find_package(HexVolume).
cmake_minimum_required(VERSION 3.16)
project(HexVolumeConsumer C CXX)
find_package(HexVolume REQUIRED)
find_package(VTK REQUIRED COMPONENTS CommonCore RenderingCore)
add_executable(consumer consumer.cxx)
target_link_libraries(consumer PRIVATE HexVolume::HexVolume VTK::CommonCore VTK::RenderingCore)
vtk_module_autoinit(TARGETS consumer MODULES HexVolume::HexVolume)
