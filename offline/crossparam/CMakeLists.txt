# boneless::crossparam: cross-parameterization and compatible remeshing of two genus-0 meshes
# with matching feature vertices (dissertation chapter 3).
add_library(boneless_crossparam STATIC
  base_domain.cpp
  crossparam.cpp
  features_file.cpp
  input_check.cpp
  layout.cpp
  mean_value.cpp
  mesh_distance.cpp
  outputs.cpp
  patch_param.cpp
  preview_png.cpp
  refinable_mesh.cpp
  remesh.cpp
  report.cpp
  smoothing.cpp
  surface_map.cpp)
add_library(boneless::crossparam ALIAS boneless_crossparam)
target_include_directories(boneless_crossparam PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(boneless_crossparam PUBLIC boneless::core
  PRIVATE boneless::meshio boneless::preview nlohmann_json::nlohmann_json Threads::Threads)
