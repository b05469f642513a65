# Tests of boneless::mocap_io. Generated-data tests run everywhere; `real` ones read ../shared/data.
boneless_test(NAME mocap_io_c3d_real_test SOURCES c3d_real_test.cpp LIBS boneless::mocap_io boneless::meshio boneless::assets LABELS real)
boneless_test(NAME mocap_io_c3d_analog_layout_test SOURCES c3d_analog_layout_test.cpp LIBS boneless::mocap_io)
boneless_test(NAME mocap_io_c3d_writer_test SOURCES c3d_writer_test.cpp LIBS boneless::mocap_io boneless::meshio boneless::assets)
boneless_test(NAME mocap_io_bvh_test SOURCES bvh_test.cpp LIBS boneless::mocap_io boneless::meshio boneless::assets)
boneless_test(NAME mocap_io_bvh_real_test SOURCES bvh_real_test.cpp LIBS boneless::mocap_io boneless::meshio boneless::assets LABELS real)
boneless_test(NAME mocap_io_robustness_test SOURCES robustness_test.cpp LIBS boneless::mocap_io boneless::meshio boneless::assets)
boneless_test(NAME mocap_io_retarget_test SOURCES retarget_test.cpp LIBS boneless::mocap_io boneless::meshio boneless::assets)
boneless_test(NAME mocap_io_stream_test SOURCES stream_test.cpp LIBS boneless::mocap_io boneless::meshio boneless::assets)
