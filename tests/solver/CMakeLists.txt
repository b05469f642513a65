boneless_test(NAME solver_encoding_test SOURCES encoding_test.cpp LIBS boneless::solver)
