find_package(benchmark REQUIRED)

# One Google Benchmark binary per <name>_benchmark.cpp, linked against the module it measures.
function(boneless_benchmark name)
  add_executable(${name}_benchmark ${name}_benchmark.cpp)
  target_link_libraries(${name}_benchmark PRIVATE ${ARGN} benchmark::benchmark benchmark::benchmark_main)
  target_include_directories(${name}_benchmark PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name}_benchmark PRIVATE BONELESS_DEFAULT_DATA_DIR="${BONELESS_DEFAULT_DATA_DIR}")
endfunction()

boneless_benchmark(core boneless::core boneless::assets)
boneless_benchmark(mesh_io boneless::meshio boneless::assets)
boneless_benchmark(mocap_io boneless::mocap_io boneless::meshio)
boneless_benchmark(solver boneless::solver boneless::meshio boneless::assets boneless::eval)
boneless_benchmark(runtime boneless::runtime boneless::assets)
boneless_benchmark(pyramid boneless::pyramid boneless::eval boneless::markers boneless::solver boneless::meshio)
boneless_benchmark(contours boneless::contours boneless::assets)
boneless_benchmark(shuffler boneless::shuffler boneless::assets boneless::meshio)
add_executable(contours_table contours_table.cpp)  # the table of issue 21 (BENCHMARKS.md)
target_link_libraries(contours_table PRIVATE boneless::contours boneless::meshio)
target_include_directories(contours_table PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(contours_table PRIVATE BONELESS_DEFAULT_DATA_DIR="${BONELESS_DEFAULT_DATA_DIR}")
include(${CMAKE_CURRENT_SOURCE_DIR}/pyramid_pose_table.cmake)

# CGAL baselines (benchmark-only dependency, GPL; skipped when CGAL is missing).
include(${CMAKE_CURRENT_SOURCE_DIR}/arap.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/crossparam.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/shuffler.cmake)
