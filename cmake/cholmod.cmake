# SuiteSparse 5.12 (Debian 12) ships no CMake package: make imported targets for the parts we
# use. CHOLMOD: sparse Cholesky. CAMD (constrained minimum degree): the solver orders its fixed
# Hessian with it, the nested-dissection separator constrained last.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(SUITESPARSE_CONFIG_LIBRARY suitesparseconfig)

# suitesparse_target(NAME LIBRARY): SuiteSparse::<NAME> from lib<LIBRARY>, or a fatal error.
function(suitesparse_target name library)
  find_library(${name}_LIBRARY ${library})
  if(NOT CHOLMOD_INCLUDE_DIR OR NOT ${name}_LIBRARY)
    message(FATAL_ERROR "${name} not found: apt-get install libsuitesparse-dev")
  endif()
  add_library(SuiteSparse::${library} UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::${library} PROPERTIES
    IMPORTED_LOCATION "${${name}_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${CHOLMOD_INCLUDE_DIR}")
  if(SUITESPARSE_CONFIG_LIBRARY)
    set_property(TARGET SuiteSparse::${library} APPEND PROPERTY INTERFACE_LINK_LIBRARIES "${SUITESPARSE_CONFIG_LIBRARY}")
  endif()
endfunction()

suitesparse_target(CHOLMOD cholmod)
suitesparse_target(CAMD camd)
set(BONELESS_HAVE_CHOLMOD ON)
