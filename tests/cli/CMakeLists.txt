boneless_test(NAME cli_test SOURCES cli_test.cpp LIBS boneless::core LABELS cli)
target_compile_definitions(cli_test PRIVATE BONELESS_EXE="$<TARGET_FILE:boneless>")
add_dependencies(cli_test boneless)

if(TARGET boneless_runtime AND TARGET boneless_solver AND TARGET boneless_mocap_io)
  boneless_test(NAME cli_playback_test
    SOURCES playback_test.cpp ${PROJECT_SOURCE_DIR}/cli/clip_source.cpp
    LIBS boneless::solver boneless::mocap_io boneless::runtime boneless::core nlohmann_json::nlohmann_json)
  target_compile_definitions(cli_playback_test PRIVATE BONELESS_EXE="$<TARGET_FILE:boneless>")
  add_dependencies(cli_playback_test boneless)
endif()
