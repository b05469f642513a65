# Tests of boneless::shuffler (chapter 7): hull, convexity error, segmentation, .seg files, scores.
boneless_test(NAME shuffler_convex_hull_test SOURCES convex_hull_test.cpp LIBS boneless::shuffler)
boneless_test(NAME shuffler_segment_test SOURCES segment_test.cpp LIBS boneless::shuffler boneless::assets)
boneless_test(NAME shuffler_seg_file_test SOURCES seg_file_test.cpp LIBS boneless::shuffler)
boneless_test(NAME shuffler_seg_scores_test SOURCES seg_scores_test.cpp LIBS boneless::shuffler)
boneless_test(NAME shuffler_real_test SOURCES shuffler_real_test.cpp LIBS boneless::shuffler boneless::meshio LABELS real)
# `boneless segment` through the built executable (BONELESS_EXE is its path).
boneless_test(NAME shuffler_cli_test SOURCES shuffler_cli_test.cpp LIBS boneless::shuffler boneless::meshio LABELS cli)
target_compile_definitions(shuffler_cli_test PRIVATE BONELESS_EXE="$<TARGET_FILE:boneless>")
add_dependencies(shuffler_cli_test boneless)
