# Tests of boneless::assets: procedural shapes and the generated humanoid.
boneless_test(NAME assets_test SOURCES shapes_test.cpp humanoid_test.cpp LIBS boneless::assets)
