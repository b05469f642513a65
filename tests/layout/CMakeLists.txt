# The module rules (DESIGN.md) checked on the source tree: each folder's DEPENDS file.
boneless_test(NAME layout_include_graph_test SOURCES include_graph_test.cpp LIBS)
target_compile_definitions(layout_include_graph_test PRIVATE BONELESS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
