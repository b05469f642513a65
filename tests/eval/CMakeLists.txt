# Tests of boneless::eval: skinning ground truth, the accuracy harness, the fold count.
boneless_test(NAME eval_gltf_skinning_test SOURCES gltf_skinning_test.cpp LIBS boneless::eval)
boneless_test(NAME eval_gltf_skinning_real_test SOURCES gltf_skinning_real_test.cpp LIBS boneless::eval LABELS real)
boneless_test(NAME eval_accuracy_test SOURCES accuracy_test.cpp LIBS boneless::eval boneless::assets nlohmann_json::nlohmann_json)
boneless_test(NAME eval_accuracy_real_test SOURCES accuracy_real_test.cpp LIBS boneless::eval LABELS real)
boneless_test(NAME eval_fold_count_test SOURCES fold_count_test.cpp LIBS boneless::eval boneless::assets)
# A skinned character subdivided with its weights (eval/skinned_subdivision.h).
boneless_test(NAME eval_skinned_subdivision_test SOURCES skinned_subdivision_test.cpp LIBS boneless::eval boneless::assets)
# The accuracy of a 100K-vertex skinned character at the decoder settings BM_Decode/100000 runs.
boneless_test(NAME eval_accuracy_100k_real_test SOURCES accuracy_100k_real_test.cpp LIBS boneless::eval LABELS real)
