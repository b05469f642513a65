# boneless::prep: offline stages. Marker placement (suggestion, mapping mocap markers onto a
# mesh), glTF skinning ground truth and the accuracy harness, preview pictures.
# Depends on boneless::core and boneless::solver only.
add_library(boneless_prep STATIC
  gltf_skinning.cpp
  marker_suggest.cpp
  accuracy.cpp
  marker_mapping.cpp
  preview.cpp
  fold_count.cpp)
add_library(boneless::prep ALIAS boneless_prep)
target_include_directories(boneless_prep PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(boneless_prep PUBLIC boneless::core)
find_library(BONELESS_STB_LIBRARY NAMES stb REQUIRED)  # Debian libstb-dev: stb_image_write
target_link_libraries(boneless_prep PUBLIC boneless::solver PRIVATE nlohmann_json::nlohmann_json ${BONELESS_STB_LIBRARY})
