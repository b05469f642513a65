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
# README command 1: the bundled body and capture (assets/demo) baked and rendered headless.
boneless_test(NAME pipeline_demo_test SOURCES demo_test.cpp LIBS boneless::pipeline boneless::meshio boneless::mocap_io)
target_compile_definitions(pipeline_demo_test PRIVATE BONELESS_EXE="$<TARGET_FILE:boneless>")
add_dependencies(pipeline_demo_test boneless)
# Live input end to end: `serve` and --live on loopback against the file's playback.
boneless_test(NAME pipeline_live_playback_test SOURCES live_playback_test.cpp
  LIBS boneless::pipeline boneless::assets boneless::mocap_io)
target_compile_definitions(pipeline_live_playback_test PRIVATE BONELESS_EXE="$<TARGET_FILE:boneless>")
add_dependencies(pipeline_live_playback_test boneless)
