find_package(GTest REQUIRED)
include(GoogleTest)

# boneless_test(NAME n SOURCES a.cpp ... LIBS boneless::x ... [LABELS real ...])
# One executable per call; its GoogleTest cases become ctest tests carrying LABELS.
function(boneless_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${T_NAME} PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${T_NAME} PRIVATE BONELESS_DEFAULT_DATA_DIR="${BONELESS_DEFAULT_DATA_DIR}"
                                               BONELESS_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set(props "")
  if(T_LABELS)
    set(props PROPERTIES LABELS "${T_LABELS}")
  endif()
  gtest_discover_tests(${T_NAME} DISCOVERY_TIMEOUT 60 ${props})
endfunction()

# tests/ mirrors the source tree: one folder per source folder.
foreach(folder layout core meshio assets mocap_io solver runtime offline eval pipeline cli)
  add_subdirectory(${folder})
endforeach()
if(BONELESS_BUILD_PYTHON AND NOT BONELESS_SANITIZE)
  add_subdirectory(python)  # python3 runs tests/python/test_bindings.py on the built module
endif()
if(BONELESS_BUILD_FUZZ)
  add_subdirectory(fuzz)    # libFuzzer smoke runs, label fuzz
endif()
if(BONELESS_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)  # BENCHMARKS.md's commands run as written
endif()
