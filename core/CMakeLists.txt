# boneless::core: types, errors, the mesh and its weld, halfedge connectivity (the one adjacency
# every stage uses), thread pool, atomic files, text and byte readers.
# Depends on the standard library and Eigen only.
add_library(boneless_core STATIC
  atomic_file.cpp
  axis.cpp
  error.cpp
  halfedge.cpp
  mesh.cpp
  text_reader.cpp
  thread_pool.cpp)
add_library(boneless::core ALIAS boneless_core)
target_include_directories(boneless_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(boneless_core PUBLIC Eigen3::Eigen Threads::Threads)
