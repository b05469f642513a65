# Tests of boneless::crossparam (dissertation chapter 3). Meshes built in code run everywhere;
# the `real` test reads SHREC'07 four-legged animals from ../shared/data.
boneless_test(NAME crossparam_test SOURCES crossparam_test.cpp LIBS boneless::crossparam boneless::assets)
boneless_test(NAME crossparam_input_test SOURCES input_check_test.cpp LIBS boneless::crossparam boneless::assets)
boneless_test(NAME crossparam_cli_test SOURCES cli_test.cpp LIBS boneless::crossparam boneless::assets boneless::meshio)
target_compile_definitions(crossparam_cli_test PRIVATE BONELESS_EXE="$<TARGET_FILE:boneless>")
add_dependencies(crossparam_cli_test boneless)
boneless_test(NAME crossparam_real_test SOURCES real_test.cpp LIBS boneless::crossparam boneless::meshio LABELS real)
