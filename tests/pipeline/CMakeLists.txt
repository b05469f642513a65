# Tests of boneless::pipeline, and end-to-end runs of the built `boneless` executable.
boneless_test(NAME pipeline_playback_test SOURCES playback_test.cpp
  LIBS boneless::pipeline boneless::assets nlohmann_json::nlohmann_json)
target_compile_definitions(pipeline_playback_test PRIVATE BONELESS_EXE="$<TARGET_FILE:boneless>")
add_dependencies(pipeline_playback_test boneless)
