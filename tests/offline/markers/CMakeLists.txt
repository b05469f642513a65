# Tests of boneless::markers. Generated-data tests run everywhere; `real` ones read ../shared/data.
boneless_test(NAME markers_suggest_test SOURCES marker_suggest_test.cpp LIBS boneless::markers boneless::assets)
boneless_test(NAME markers_mapping_test SOURCES marker_mapping_test.cpp LIBS boneless::markers boneless::assets)
boneless_test(NAME markers_mapping_playback_real_test SOURCES mapping_playback_real_test.cpp
  LIBS boneless::markers boneless::eval boneless::mocap_io LABELS real)
boneless_test(NAME markers_bvh_mapping_real_test SOURCES bvh_mapping_real_test.cpp
  LIBS boneless::markers boneless::eval boneless::mocap_io LABELS real)
