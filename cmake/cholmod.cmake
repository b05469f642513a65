# SuiteSparse 5.12 (Debian 12) ships no CMake package: make an imported target for CHOLMOD.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY cholmod)
find_library(SUITESPARSE_CONFIG_LIBRARY suitesparseconfig)
if(CHOLMOD_INCLUDE_DIR AND CHOLMOD_LIBRARY)
  add_library(SuiteSparse::cholmod UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::cholmod PROPERTIES
    IMPORTED_LOCATION "${CHOLMOD_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${CHOLMOD_INCLUDE_DIR}")
  if(SUITESPARSE_CONFIG_LIBRARY)
    set_property(TARGET SuiteSparse::cholmod APPEND PROPERTY INTERFACE_LINK_LIBRARIES "${SUITESPARSE_CONFIG_LIBRARY}")
  endif()
  set(BONELESS_HAVE_CHOLMOD ON)
else()
  message(FATAL_ERROR "CHOLMOD not found: apt-get install libsuitesparse-dev")
endif()

# CAMD (constrained minimum degree, same package): the solver orders its fixed Hessian with it,
# the nested-dissection separator constrained last.
find_library(CAMD_LIBRARY camd)
if(NOT CAMD_LIBRARY)
  message(FATAL_ERROR "CAMD not found: apt-get install libsuitesparse-dev")
endif()
add_library(SuiteSparse::camd UNKNOWN IMPORTED)
set_target_properties(SuiteSparse::camd PROPERTIES
  IMPORTED_LOCATION "${CAMD_LIBRARY}"
  INTERFACE_INCLUDE_DIRECTORIES "${CHOLMOD_INCLUDE_DIR}")
if(SUITESPARSE_CONFIG_LIBRARY)
  set_property(TARGET SuiteSparse::camd APPEND PROPERTY INTERFACE_LINK_LIBRARIES "${SUITESPARSE_CONFIG_LIBRARY}")
endif()
