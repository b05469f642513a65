# boneless::mocap_io: C3D and BVH readers (streaming), C3D writer, BVH forward kinematics,
# marker streams, retargeting into model space, inspect summaries, live input (QTM RT client and
# replay server). Depends on boneless::core only.
add_library(boneless_mocap_io STATIC
  byte_source.cpp
  c3d_reader.cpp
  c3d_writer.cpp
  bvh_reader.cpp
  bvh_kinematics.cpp
  marker_stream.cpp
  retarget.cpp
  motion_transfer.cpp
  inspect.cpp
  qtm_protocol.cpp
  tcp_socket.cpp
  qtm_server.cpp
  live_marker_stream.cpp)
add_library(boneless::mocap_io ALIAS boneless_mocap_io)
target_include_directories(boneless_mocap_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(boneless_mocap_io PUBLIC boneless::core nlohmann_json::nlohmann_json Threads::Threads)
