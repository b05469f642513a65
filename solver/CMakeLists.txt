# boneless::solver: mean-value encoding, hierarchy bake, rig file, per-frame decoder.
add_library(boneless_solver STATIC
  encoding.cpp
  collapse_mesh.cpp
  hierarchy.cpp
  gauss_newton.cpp
  rig.cpp
  rig_file.cpp
  decoder.cpp
  reference_solve.cpp
  laplacian_baseline.cpp)
add_library(boneless::solver ALIAS boneless_solver)
target_include_directories(boneless_solver PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(boneless_solver PUBLIC boneless::core PRIVATE SuiteSparse::camd)
