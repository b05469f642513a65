# Tests of boneless::pipeline, and end-to-end runs of the built `boneless` executable.
boneless_test(NAME pipeline_playback_test SOURCES playback_test.cpp
  LIBS boneless::pipeline boneless::assets nlohmann_json::nlohmann_json)
target_compile_definitions(pipeline_playback_test PRIVATE BONELESS_EXE="$<TARGET_FILE:boneless>")
add_dependencies(pipeline_playback_test boneless)
# `boneless export` to every format, `--skinned`, a multi-mesh glTF through the CLI, inspect.
boneless_test(NAME pipeline_export_test SOURCES export_test.cpp
  LIBS boneless::pipeline boneless::eval boneless::assets TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json)
target_compile_definitions(pipeline_export_test PRIVATE BONELESS_EXE="$<TARGET_FILE:boneless>")
add_dependencies(pipeline_export_test boneless)
# pipeline/bench (issue 24): the report's figures, bad options, the JSON round trip, the plot.
boneless_test(NAME pipeline_bench_test SOURCES bench_test.cpp
  LIBS boneless::pipeline boneless::eval boneless::assets)
