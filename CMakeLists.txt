cmake_minimum_required(VERSION 3.25)
project(boneless VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the per-frame decode is what the product is judged on.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Every static library is position independent so the Python module (python/, a shared object)
# can link them; on x86-64 this costs the decode nothing measurable (see BENCHMARKS.md).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(BONELESS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(BONELESS_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)
option(BONELESS_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(BONELESS_BUILD_PYTHON "Build the Python bindings (python/: pybind11, NumPy) and their tests" ON)
option(BONELESS_BUILD_FUZZ "Build the libFuzzer targets (fuzz/, clang) and run their smoke tests (label fuzz)" ON)

if(BONELESS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

add_compile_options(-Wall -Wextra -Wno-unused-parameter)

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(CLI11 REQUIRED)
include(cmake/cholmod.cmake)

# Where tests look for ../shared/data (BONELESS_DATA overrides at run time).
set(BONELESS_DEFAULT_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "Real test files")

# Module order follows the dependency rules of DESIGN.md (each folder's DEPENDS file lists the
# folders it may include; tests/layout checks them).
add_subdirectory(core)
add_subdirectory(meshio)
add_subdirectory(assets)
add_subdirectory(mocap_io)
add_subdirectory(solver)
add_subdirectory(shaders)
add_subdirectory(runtime)
add_subdirectory(offline)
add_subdirectory(eval)
add_subdirectory(pipeline)
add_subdirectory(cli)
# Not under the sanitizers: an ASan-instrumented module cannot be imported by an uninstrumented python3.
if(BONELESS_BUILD_PYTHON AND NOT BONELESS_SANITIZE)
  add_subdirectory(python)
endif()

if(BONELESS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BONELESS_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
