# boneless::meshio: OBJ, PLY, OFF and glTF reading and writing (skins, animation, textures),
# polygon triangulation, marker map files. Depends on boneless::core (tinygltf and JSON private).
add_library(boneless_meshio STATIC
  gltf_io.cpp
  gltf_mesh.cpp
  gltf_write.cpp
  marker_map.cpp
  mesh_io.cpp
  obj_io.cpp
  off_io.cpp
  ply_io.cpp
  triangulate.cpp)
add_library(boneless::meshio ALIAS boneless_meshio)
target_include_directories(boneless_meshio PUBLIC ${PROJECT_SOURCE_DIR})
find_package(draco REQUIRED)  # KHR_draco_mesh_compression (Debian libdraco-dev)
target_link_libraries(boneless_meshio PUBLIC boneless::core PRIVATE TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json draco::draco)
