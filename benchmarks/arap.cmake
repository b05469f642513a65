# Benchmark-only comparison with CGAL's Surface_mesh_deformation (ARAP). include() this from
# benchmarks/CMakeLists.txt; it is skipped when CGAL (libcgal-dev) is not installed.
find_package(CGAL QUIET)
if(CGAL_FOUND AND TARGET boneless_solver)
  include(CGAL_Eigen3_support OPTIONAL RESULT_VARIABLE _boneless_cgal_eigen)
  add_executable(arap_comparison_benchmark ${CMAKE_CURRENT_LIST_DIR}/arap_comparison_benchmark.cpp)
  target_link_libraries(arap_comparison_benchmark PRIVATE boneless::solver boneless::core CGAL::CGAL Eigen3::Eigen
                                                          benchmark::benchmark benchmark::benchmark_main)
  if(TARGET CGAL::Eigen3_support)
    target_link_libraries(arap_comparison_benchmark PRIVATE CGAL::Eigen3_support)
  else()
    target_compile_definitions(arap_comparison_benchmark PRIVATE CGAL_EIGEN3_ENABLED)
  endif()
  target_include_directories(arap_comparison_benchmark PRIVATE ${PROJECT_SOURCE_DIR})
endif()
