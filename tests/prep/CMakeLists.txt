# Tests of boneless::prep. Generated-data tests run everywhere; `real` ones read ../shared/data.
boneless_test(NAME prep_gltf_skinning_test SOURCES gltf_skinning_test.cpp LIBS boneless::prep)
boneless_test(NAME prep_gltf_skinning_real_test SOURCES gltf_skinning_real_test.cpp LIBS boneless::prep LABELS real)
boneless_test(NAME prep_marker_suggest_test SOURCES marker_suggest_test.cpp LIBS boneless::prep)
boneless_test(NAME prep_accuracy_test SOURCES accuracy_test.cpp LIBS boneless::prep nlohmann_json::nlohmann_json)
boneless_test(NAME prep_accuracy_real_test SOURCES accuracy_real_test.cpp LIBS boneless::prep LABELS real)
boneless_test(NAME prep_marker_mapping_test SOURCES marker_mapping_test.cpp LIBS boneless::prep)
boneless_test(NAME prep_preview_test SOURCES preview_test.cpp LIBS boneless::prep)
