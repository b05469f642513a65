boneless_test(NAME solver_encoding_test SOURCES encoding_test.cpp LIBS boneless::solver)
boneless_test(NAME solver_decoder_test SOURCES decoder_test.cpp LIBS boneless::solver)
