# boneless::pipeline: where the stages meet. Bake (mesh + marker map -> rig), the clip source
# (mocap stream -> retarget -> decoder -> frames), playback and export. The only library that
# sees mocap_io, solver and runtime together.
add_library(boneless_pipeline STATIC
  bake.cpp
  bench.cpp bench_report.cpp bench_plot.cpp
  clip_source.cpp
  export.cpp
  demo.cpp
  map_clip.cpp
  playback.cpp)
add_library(boneless::pipeline ALIAS boneless_pipeline)
target_include_directories(boneless_pipeline PUBLIC ${PROJECT_SOURCE_DIR})
# The bundled demo's files (assets/demo); $BONELESS_ASSETS overrides at run time.
target_compile_definitions(boneless_pipeline PRIVATE BONELESS_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
target_link_libraries(boneless_pipeline
  PUBLIC boneless::core boneless::meshio boneless::mocap_io boneless::solver boneless::runtime boneless::assets boneless::markers
         boneless::preview
  PRIVATE nlohmann_json::nlohmann_json boneless::eval)
