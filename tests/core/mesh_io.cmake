# Mesh IO tests (included by tests/core/CMakeLists.txt).
boneless_test(NAME core_mesh_io_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mesh_io_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/mesh_io_corruption_test.cpp
  LIBS boneless::core)
boneless_test(NAME core_mesh_io_real_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mesh_io_real_test.cpp
  LIBS boneless::core
  LABELS real)
