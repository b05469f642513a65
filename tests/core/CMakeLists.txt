# Tests of boneless::core.
boneless_test(NAME core_test
  SOURCES halfedge_test.cpp mesh_test.cpp thread_pool_test.cpp atomic_file_test.cpp
  LIBS boneless::core boneless::assets)
