# Benchmark-only comparisons with CGAL's Surface_mesh_deformation (ARAP). include() this from
# benchmarks/CMakeLists.txt; it is skipped when CGAL (libcgal-dev) is not installed.
#   arap_comparison_benchmark  decode vs ARAP time and shape metrics on the generated humanoid
#   accuracy_arap              the accuracy harness (eval/accuracy.h) with ARAP as a further baseline
find_package(CGAL QUIET)
if(CGAL_FOUND)
  include(CGAL_Eigen3_support OPTIONAL RESULT_VARIABLE _boneless_cgal_eigen)
  add_library(boneless_arap_deform STATIC ${CMAKE_CURRENT_LIST_DIR}/arap_deform.cpp)
  target_include_directories(boneless_arap_deform PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(boneless_arap_deform PUBLIC boneless::core PRIVATE CGAL::CGAL Eigen3::Eigen)
  if(TARGET CGAL::Eigen3_support)
    target_link_libraries(boneless_arap_deform PRIVATE CGAL::Eigen3_support)
  else()
    target_compile_definitions(boneless_arap_deform PRIVATE CGAL_EIGEN3_ENABLED)
  endif()

  add_executable(arap_comparison_benchmark ${CMAKE_CURRENT_LIST_DIR}/arap_comparison_benchmark.cpp)
  target_link_libraries(arap_comparison_benchmark PRIVATE boneless_arap_deform boneless::solver boneless::assets boneless::eval
                                                          benchmark::benchmark benchmark::benchmark_main)
  target_include_directories(arap_comparison_benchmark PRIVATE ${PROJECT_SOURCE_DIR})

  add_executable(accuracy_arap ${CMAKE_CURRENT_LIST_DIR}/accuracy_arap.cpp)
  target_link_libraries(accuracy_arap PRIVATE boneless_arap_deform boneless::eval boneless::solver boneless::meshio
                                              CLI11::CLI11)
  target_include_directories(accuracy_arap PRIVATE ${PROJECT_SOURCE_DIR})
endif()
if(CGAL_FOUND)
  # arap_playback: issue 15's measurement, a real clip on a mesh through boneless and CGAL ARAP / SRE_ARAP.
  add_executable(arap_playback ${CMAKE_CURRENT_LIST_DIR}/arap_playback.cpp)
  target_link_libraries(arap_playback PRIVATE boneless_arap_deform boneless::eval boneless::markers boneless::preview boneless::mocap_io
                                              boneless::solver boneless::meshio boneless::core CLI11::CLI11
                                              nlohmann_json::nlohmann_json)
  target_include_directories(arap_playback PRIVATE ${PROJECT_SOURCE_DIR})
endif()
