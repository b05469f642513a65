# The `boneless` executable's options and error handling (BONELESS_EXE is its path).
boneless_test(NAME cli_test SOURCES cli_test.cpp LIBS boneless::core LABELS cli)
target_compile_definitions(cli_test PRIVATE BONELESS_EXE="$<TARGET_FILE:boneless>")
add_dependencies(cli_test boneless)
boneless_test(NAME cli_inspect_mocap_test SOURCES inspect_mocap_test.cpp LIBS boneless::mocap_io nlohmann_json::nlohmann_json
  LABELS cli)
target_compile_definitions(cli_inspect_mocap_test PRIVATE BONELESS_EXE="$<TARGET_FILE:boneless>")
add_dependencies(cli_inspect_mocap_test boneless)
# Reader warnings (a truncated C3D) reach stderr and the JSON reports of export, render and play.
boneless_test(NAME cli_warnings_test SOURCES warnings_test.cpp
  LIBS boneless::solver boneless::assets boneless::meshio boneless::mocap_io boneless::runtime nlohmann_json::nlohmann_json
  LABELS cli)
target_compile_definitions(cli_warnings_test PRIVATE BONELESS_EXE="$<TARGET_FILE:boneless>")
add_dependencies(cli_warnings_test boneless)
# `boneless bench` and `generate subdivide` (issue 24); the real case on MakeHuman + 85_02.
boneless_test(NAME cli_bench_test SOURCES bench_cli_test.cpp
  LIBS boneless::assets boneless::meshio boneless::mocap_io boneless::runtime nlohmann_json::nlohmann_json LABELS cli)
target_compile_definitions(cli_bench_test PRIVATE BONELESS_EXE="$<TARGET_FILE:boneless>")
add_dependencies(cli_bench_test boneless)
boneless_test(NAME cli_bench_real_test SOURCES bench_cli_real_test.cpp LIBS nlohmann_json::nlohmann_json LABELS real)
target_compile_definitions(cli_bench_real_test PRIVATE BONELESS_EXE="$<TARGET_FILE:boneless>")
add_dependencies(cli_bench_real_test boneless)
# `map --scan` and the `--png` preview's content (decoded with stb_image) on generated data.
boneless_test(NAME cli_map_test SOURCES map_test.cpp
  LIBS boneless::assets boneless::meshio boneless::mocap_io nlohmann_json::nlohmann_json ${BONELESS_STB_LIBRARY} LABELS cli)
target_compile_definitions(cli_map_test PRIVATE BONELESS_EXE="$<TARGET_FILE:boneless>")
add_dependencies(cli_map_test boneless)
