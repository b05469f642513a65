# boneless::pyramid: pyramid coordinates (dissertation chapter 5): the coordinates of a vertex
# against its one-ring, the iterative editing solve with handles, and morphing by interpolated
# coordinates. Depends on core only; the sparse Cholesky is CHOLMOD's (Eigen's when absent).
add_library(boneless_pyramid STATIC
  pyramid_coordinates.cpp
  pyramid_solve.cpp
  pyramid_morph.cpp)
add_library(boneless::pyramid ALIAS boneless_pyramid)
target_include_directories(boneless_pyramid PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(boneless_pyramid PUBLIC boneless::core)
if(TARGET SuiteSparse::cholmod)
  target_link_libraries(boneless_pyramid PRIVATE SuiteSparse::cholmod)
  target_compile_definitions(boneless_pyramid PRIVATE BONELESS_PYRAMID_CHOLMOD=1)
endif()
