# boneless::solver: mean-value encoding, hierarchy bake, rig file, per-frame decoder, the converged
# reference solve and the Laplacian baseline the decoder is compared with. internal/ holds what only the solver's own files include.
add_library(boneless_solver STATIC
  internal/arap.cpp
  internal/collapse_mesh.cpp
  internal/encoding.cpp
  internal/gauss_newton.cpp
  internal/hierarchy.cpp
  decoder.cpp
  laplacian_baseline.cpp
  reference_solve.cpp
  rig.cpp
  rig_file.cpp
  surface_encoding.cpp)
add_library(boneless::solver ALIAS boneless_solver)
target_include_directories(boneless_solver PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(boneless_solver PUBLIC boneless::core PRIVATE SuiteSparse::camd)
