# BENCHMARKS.md's commands run as written: their binaries exist and their filters select
# something (needs the benchmark binaries, so only with BONELESS_BUILD_BENCHMARKS).
boneless_test(NAME benchmark_commands_test SOURCES benchmark_commands_test.cpp)
target_compile_definitions(benchmark_commands_test PRIVATE BONELESS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
find_package(CGAL QUIET)
if(CGAL_FOUND)
  target_compile_definitions(benchmark_commands_test PRIVATE BONELESS_HAVE_CGAL)
endif()
