# The segmentation harness of issue 20: ours against CGAL's shape-diameter segmentation
# (Surface_mesh_segmentation) on every staged Princeton Segmentation Benchmark mesh, both written
# as .seg and scored in the same run. include() this from benchmarks/CMakeLists.txt; skipped when
# CGAL (libcgal-dev, GPL: benchmarks only) is not installed.
find_package(CGAL QUIET)
if(CGAL_FOUND)
  add_executable(shuffler_psb ${CMAKE_CURRENT_LIST_DIR}/shuffler_psb.cpp)
  target_link_libraries(shuffler_psb PRIVATE boneless::shuffler boneless::meshio CGAL::CGAL CLI11::CLI11)
  include(CGAL_Eigen3_support OPTIONAL RESULT_VARIABLE _boneless_cgal_eigen_sh)
  if(TARGET CGAL::Eigen3_support)
    target_link_libraries(shuffler_psb PRIVATE CGAL::Eigen3_support)
  else()
    target_compile_definitions(shuffler_psb PRIVATE CGAL_EIGEN3_ENABLED)
    target_link_libraries(shuffler_psb PRIVATE Eigen3::Eigen)
  endif()
  target_include_directories(shuffler_psb PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(shuffler_psb PRIVATE BONELESS_DEFAULT_DATA_DIR="${BONELESS_DEFAULT_DATA_DIR}")
endif()
