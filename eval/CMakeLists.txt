# boneless::eval: glTF skinning ground truth, the accuracy harness, fold and stretch counts.
add_library(boneless_eval STATIC
  accuracy.cpp
  arap_baseline.cpp
  fold_count.cpp
  gltf_skinning.cpp
  skinned_subdivision.cpp)
add_library(boneless::eval ALIAS boneless_eval)
target_include_directories(boneless_eval PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(boneless_eval PUBLIC boneless::core boneless::meshio boneless::solver
                      PRIVATE boneless::markers nlohmann_json::nlohmann_json)
