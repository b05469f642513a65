# pyramid_pose_table: the pose-reconstruction and morph tables of issue 19 (a plain program, not
# Google Benchmark: it prints markdown tables; BENCHMARKS.md, "Pyramid coordinates").
add_executable(pyramid_pose_table ${CMAKE_CURRENT_LIST_DIR}/pyramid_pose_table.cpp)
target_link_libraries(pyramid_pose_table PRIVATE boneless::pyramid boneless::eval boneless::markers boneless::solver
                      boneless::meshio)
target_include_directories(pyramid_pose_table PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(pyramid_pose_table PRIVATE BONELESS_DEFAULT_DATA_DIR="${BONELESS_DEFAULT_DATA_DIR}")
