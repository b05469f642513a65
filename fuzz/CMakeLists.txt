# The libFuzzer targets, one per reader, in a project of their own so they build with clang and
# its sanitizers whatever compiler the main build uses. tests/fuzz/CMakeLists.txt builds it as an
# external project and runs a smoke test of each (label `fuzz`); by hand:
#   cmake -S fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo
#   cmake --build build-fuzz -j2
#   fuzz/run.sh build-fuzz/c3d_fuzz 240 [CORPUS_DIR]
cmake_minimum_required(VERSION 3.25)
project(boneless_fuzz CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
get_filename_component(BONELESS_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)

find_package(Threads REQUIRED)
find_package(Eigen3 REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(draco REQUIRED)

# Findings abort (UBSan only reports by default): any sanitizer report fails the run.
add_compile_options(-g -O1 -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
add_link_options(-fsanitize=address,undefined)

# What the readers need; the rig file pulls in the solver's rig (derive, validation).
add_library(fuzz_readers STATIC
  ${BONELESS_ROOT}/core/atomic_file.cpp ${BONELESS_ROOT}/core/axis.cpp ${BONELESS_ROOT}/core/error.cpp ${BONELESS_ROOT}/core/halfedge.cpp
  ${BONELESS_ROOT}/core/mesh.cpp ${BONELESS_ROOT}/core/text_reader.cpp ${BONELESS_ROOT}/core/thread_pool.cpp
  ${BONELESS_ROOT}/meshio/gltf_io.cpp ${BONELESS_ROOT}/meshio/gltf_mesh.cpp ${BONELESS_ROOT}/meshio/gltf_write.cpp
  ${BONELESS_ROOT}/meshio/marker_map.cpp ${BONELESS_ROOT}/meshio/mesh_io.cpp ${BONELESS_ROOT}/meshio/obj_io.cpp
  ${BONELESS_ROOT}/meshio/off_io.cpp ${BONELESS_ROOT}/meshio/ply_io.cpp ${BONELESS_ROOT}/meshio/triangulate.cpp
  ${BONELESS_ROOT}/mocap_io/byte_source.cpp ${BONELESS_ROOT}/mocap_io/c3d_reader.cpp
  ${BONELESS_ROOT}/mocap_io/bvh_reader.cpp ${BONELESS_ROOT}/mocap_io/bvh_kinematics.cpp
  ${BONELESS_ROOT}/mocap_io/qtm_protocol.cpp
  ${BONELESS_ROOT}/solver/rig.cpp ${BONELESS_ROOT}/solver/rig_file.cpp
  ${BONELESS_ROOT}/solver/internal/collapse_mesh.cpp ${BONELESS_ROOT}/solver/internal/encoding.cpp
  ${BONELESS_ROOT}/solver/internal/hierarchy.cpp)
target_compile_options(fuzz_readers PRIVATE -fsanitize=fuzzer-no-link)
target_include_directories(fuzz_readers PUBLIC ${BONELESS_ROOT} /usr/include/suitesparse)
target_link_libraries(fuzz_readers PUBLIC Eigen3::Eigen Threads::Threads TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json
                      draco::draco camd suitesparseconfig)

foreach(t c3d bvh obj ply off gltf rig marker_map qtm)
  add_executable(${t}_fuzz ${t}_fuzz.cpp)
  target_compile_options(${t}_fuzz PRIVATE -fsanitize=fuzzer)
  target_link_options(${t}_fuzz PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${t}_fuzz PRIVATE fuzz_readers)
endforeach()
