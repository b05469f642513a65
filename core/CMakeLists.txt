# boneless::core: mesh, halfedge connectivity, mesh IO, procedural shapes, errors, thread pool.
# Depends on the standard library and Eigen only (tinygltf is private to glTF IO).
set(BONELESS_CORE_IO_SOURCES "")
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mesh_io.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/mesh_io.cmake)  # sets BONELESS_CORE_IO_SOURCES
endif()

# marker_map.cpp is written by the solver engineer (marker maps are read by bake and retargeting).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/marker_map.cpp)
  list(APPEND BONELESS_CORE_IO_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/marker_map.cpp)
endif()

add_library(boneless_core STATIC
  atomic_file.cpp
  error.cpp
  mesh.cpp
  halfedge.cpp
  humanoid.cpp
  thread_pool.cpp
  shapes.cpp
  ${BONELESS_CORE_IO_SOURCES})
add_library(boneless::core ALIAS boneless_core)
target_include_directories(boneless_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(boneless_core PUBLIC Eigen3::Eigen Threads::Threads PRIVATE TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json)
