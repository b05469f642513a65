# boneless::markers: marker placement: suggesting marker vertices on a mesh, and mapping a
# clip's mocap markers onto a mesh's vertices.
add_library(boneless_markers STATIC
  marker_mapping.cpp
  marker_suggest.cpp)
add_library(boneless::markers ALIAS boneless_markers)
target_include_directories(boneless_markers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(boneless_markers PUBLIC boneless::core boneless::meshio boneless::solver)
