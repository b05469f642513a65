# libFuzzer smoke runs, label `fuzz`: fuzz/ is built with clang as an external project (its own
# sanitizers; the main build may use g++), then each reader's fuzzer runs for
# BONELESS_FUZZ_SECONDS on a corpus seeded from fuzz/seeds and the data folder (fuzz/run.sh);
# any sanitizer report or an exception other than InputError fails the test.
# Each runs 60 s (9 fuzzers: 9 CPU-minutes, about 4.5 minutes of `ctest -j2`, inside CI's
# budget); `-DBONELESS_FUZZ_SECONDS=15` for a quicker local run. Longer runs with their execution
# counts are in BENCHMARKS.md.
# qtm is the live input's packets (QTM RT data, XML, framing). Without clang configuration fails:
# scripts/install-deps.sh installs clang and libclang-rt-14-dev (or -DBONELESS_BUILD_FUZZ=OFF).
include(ExternalProject)
find_program(BONELESS_CLANGXX NAMES clang++ clang++-14)
if(NOT BONELESS_CLANGXX)
  message(FATAL_ERROR "the fuzz smoke tests need clang++ (scripts/install-deps.sh), or configure with -DBONELESS_BUILD_FUZZ=OFF")
endif()
set(BONELESS_FUZZ_SECONDS 60 CACHE STRING "seconds each fuzz smoke test runs (label fuzz)")
set(fuzz_dir ${CMAKE_CURRENT_BINARY_DIR}/build)
set(fuzz_targets c3d bvh obj ply off gltf rig marker_map qtm)
set(fuzz_binaries)
foreach(t ${fuzz_targets})
  list(APPEND fuzz_binaries ${fuzz_dir}/${t}_fuzz)
endforeach()
ExternalProject_Add(boneless_fuzzers
  SOURCE_DIR ${PROJECT_SOURCE_DIR}/fuzz
  BINARY_DIR ${fuzz_dir}
  CMAKE_ARGS -DCMAKE_CXX_COMPILER=${BONELESS_CLANGXX} -DCMAKE_BUILD_TYPE=RelWithDebInfo
  BUILD_ALWAYS ON
  BUILD_BYPRODUCTS ${fuzz_binaries}
  INSTALL_COMMAND "")
foreach(t ${fuzz_targets})
  add_test(NAME fuzz_${t}
           COMMAND sh ${PROJECT_SOURCE_DIR}/fuzz/run.sh ${fuzz_dir}/${t}_fuzz ${BONELESS_FUZZ_SECONDS}
                   ${CMAKE_CURRENT_BINARY_DIR}/corpus_${t})
  math(EXPR fuzz_timeout "${BONELESS_FUZZ_SECONDS} * 3 + 60")
  set_tests_properties(fuzz_${t} PROPERTIES LABELS fuzz TIMEOUT ${fuzz_timeout})
endforeach()
