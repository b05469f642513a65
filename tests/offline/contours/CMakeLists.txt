# Tests of boneless::contours (contour fitting, dissertation chapter 8).
boneless_test(NAME contours_test SOURCES contours_test.cpp LIBS boneless::contours boneless::assets)
boneless_test(NAME contours_cli_test SOURCES contours_cli_test.cpp LIBS boneless::meshio boneless::assets LABELS cli)
target_compile_definitions(contours_cli_test PRIVATE BONELESS_EXE="$<TARGET_FILE:boneless>")
add_dependencies(contours_cli_test boneless)
boneless_test(NAME contours_real_test SOURCES contours_real_test.cpp LIBS boneless::contours boneless::meshio
  LABELS real)
