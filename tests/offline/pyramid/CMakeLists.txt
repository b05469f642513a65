# Tests of boneless::pyramid (chapter 5) and the ARAP baseline `boneless edit` offers beside it.
boneless_test(NAME pyramid_coordinates_test SOURCES pyramid_coordinates_test.cpp LIBS boneless::pyramid boneless::assets)
boneless_test(NAME pyramid_solve_test SOURCES pyramid_solve_test.cpp LIBS boneless::pyramid boneless::assets)
boneless_test(NAME pyramid_morph_test SOURCES pyramid_morph_test.cpp LIBS boneless::pyramid boneless::assets)
boneless_test(NAME pyramid_arap_baseline_test SOURCES arap_baseline_test.cpp LIBS boneless::eval boneless::assets)
# `boneless edit` / `boneless morph` through the built executable (BONELESS_EXE is its path).
boneless_test(NAME pyramid_cli_test SOURCES pyramid_cli_test.cpp LIBS boneless::meshio boneless::assets LABELS cli)
target_compile_definitions(pyramid_cli_test PRIVATE BONELESS_EXE="$<TARGET_FILE:boneless>")
add_dependencies(pyramid_cli_test boneless)
boneless_test(NAME pyramid_real_test SOURCES pyramid_real_test.cpp
  LIBS boneless::pyramid boneless::eval boneless::markers boneless::meshio boneless::solver LABELS real)
