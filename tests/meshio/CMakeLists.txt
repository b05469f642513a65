# Tests of boneless::meshio: OBJ/PLY/OFF/glTF reading, writing and corruption, marker maps.
boneless_test(NAME meshio_mesh_io_test SOURCES mesh_io_test.cpp mesh_io_corruption_test.cpp LIBS boneless::meshio)
boneless_test(NAME meshio_mesh_io_real_test SOURCES mesh_io_real_test.cpp LIBS boneless::meshio LABELS real)
boneless_test(NAME meshio_gltf_texture_test SOURCES gltf_texture_test.cpp LIBS boneless::meshio nlohmann_json::nlohmann_json)
boneless_test(NAME meshio_gltf_texture_real_test SOURCES gltf_texture_real_test.cpp LIBS boneless::meshio nlohmann_json::nlohmann_json
  LABELS real)
# Every mesh instance of a multi-mesh, multi-skin, multi-material glTF (written with tinygltf),
# its skinned ground truth and accuracy over all meshes; Draco primitives; required extensions.
find_package(draco REQUIRED)
boneless_test(NAME meshio_gltf_multi_mesh_test SOURCES gltf_multi_mesh_test.cpp
              LIBS boneless::meshio boneless::eval TinyGLTF::TinyGLTF draco::draco)
boneless_test(NAME meshio_marker_map_test SOURCES marker_map_test.cpp LIBS boneless::meshio)
