boneless_test(NAME cli_test SOURCES cli_test.cpp LIBS boneless::core)
target_compile_definitions(cli_test PRIVATE BONELESS_EXE="$<TARGET_FILE:boneless>")
add_dependencies(cli_test boneless)
