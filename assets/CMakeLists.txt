# boneless::assets: procedural shapes and the generated humanoid (demo and test content).
add_library(boneless_assets STATIC
  humanoid.cpp
  shapes.cpp)
add_library(boneless::assets ALIAS boneless_assets)
target_include_directories(boneless_assets PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(boneless_assets PUBLIC boneless::core)
