find_package(benchmark REQUIRED)

# One Google Benchmark binary per <name>_benchmark.cpp, linked against the module it measures.
function(boneless_benchmark name)
  add_executable(${name}_benchmark ${name}_benchmark.cpp)
  target_link_libraries(${name}_benchmark PRIVATE ${ARGN} benchmark::benchmark benchmark::benchmark_main)
  target_include_directories(${name}_benchmark PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name}_benchmark PRIVATE BONELESS_DEFAULT_DATA_DIR="${BONELESS_DEFAULT_DATA_DIR}")
endfunction()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/core_benchmark.cpp)
  boneless_benchmark(core boneless::core)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mesh_io_benchmark.cpp)
  boneless_benchmark(mesh_io boneless::core)
endif()
foreach(module mocap_io solver runtime prep)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}_benchmark.cpp AND TARGET boneless_${module})
    boneless_benchmark(${module} boneless::${module} boneless::core)
  endif()
endforeach()

# CGAL ARAP comparison (benchmark-only dependency; skips itself when CGAL is missing).
if(TARGET boneless_solver AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/arap.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/arap.cmake)
endif()
