# Python bindings: `import boneless` (pybind11 + NumPy: Debian pybind11-dev, python3-dev,
# python3-numpy). The module lands in <build>/python; tests/python runs it with this python3.
# Debian's /usr/bin/python3 is preferred (its numpy is the packaged one) over a python3 earlier
# on PATH (pyenv and the like).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
set(BONELESS_PYTHON3 ${Python3_EXECUTABLE} CACHE INTERNAL "python3 the bindings are built for")
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(boneless_python MODULE boneless_module.cpp)
set_target_properties(boneless_python PROPERTIES OUTPUT_NAME boneless LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(boneless_python PRIVATE boneless::pipeline boneless::solver boneless::mocap_io boneless::meshio
                      boneless::core)
