boneless_test(NAME core_test
  SOURCES halfedge_test.cpp humanoid_test.cpp mesh_test.cpp shapes_test.cpp thread_pool_test.cpp atomic_file_test.cpp
  LIBS boneless::core)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mesh_io.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/mesh_io.cmake)  # the mesh IO tests
endif()
boneless_test(NAME core_gltf_texture_test SOURCES gltf_texture_test.cpp LIBS boneless::core nlohmann_json::nlohmann_json)
boneless_test(NAME core_gltf_texture_real_test SOURCES gltf_texture_real_test.cpp LIBS boneless::core nlohmann_json::nlohmann_json
  LABELS real)
