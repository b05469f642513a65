# The cross-parameterization harness (issue 16): ours against CGAL's Orbifold Tutte embedding
# on the SHREC'07 four-legged animals. include() this from benchmarks/CMakeLists.txt; the
# harness is skipped when CGAL (libcgal-dev) is not installed (the benchmark is not).
boneless_benchmark(crossparam boneless::crossparam boneless::meshio boneless::assets)
find_package(CGAL QUIET)
if(CGAL_FOUND)
  add_executable(crossparam_accuracy ${CMAKE_CURRENT_LIST_DIR}/crossparam_accuracy.cpp
                                     ${CMAKE_CURRENT_LIST_DIR}/crossparam_orbifold.cpp)
  target_link_libraries(crossparam_accuracy PRIVATE boneless::crossparam boneless::meshio CGAL::CGAL CLI11::CLI11)
  include(CGAL_Eigen3_support OPTIONAL RESULT_VARIABLE _boneless_cgal_eigen_cp)
  if(TARGET CGAL::Eigen3_support)
    target_link_libraries(crossparam_accuracy PRIVATE CGAL::Eigen3_support)
  else()
    target_compile_definitions(crossparam_accuracy PRIVATE CGAL_EIGEN3_ENABLED)
    target_link_libraries(crossparam_accuracy PRIVATE Eigen3::Eigen)
  endif()
  target_include_directories(crossparam_accuracy PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(crossparam_accuracy PRIVATE BONELESS_DEFAULT_DATA_DIR="${BONELESS_DEFAULT_DATA_DIR}")
endif()
