boneless_test(NAME preview_test SOURCES preview_test.cpp LIBS boneless::preview boneless::assets)
