# Mesh file IO sources of boneless_core (included by core/CMakeLists.txt).
set(BONELESS_CORE_IO_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/mesh_io.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/text_reader.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/triangulate.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/obj_io.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/off_io.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ply_io.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/gltf_io.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/gltf_write.cpp)
