# The `boneless` executable: one cmd_<name>.cpp per subcommand (options, a call, output).
# Subcommands register themselves (cli/command.h); they are compiled into the executable itself
# so their static registrations are never dropped.
add_executable(boneless
  main.cpp
  progress.cpp
  inspect_mocap.cpp
  clip_options.cpp
  cmd_accuracy.cpp
  cmd_bake.cpp
  cmd_bench.cpp
  cmd_contours.cpp cmd_fit_contours.cpp
  cmd_crossparam.cpp
  cmd_deform.cpp
  cmd_edit.cpp cmd_morph.cpp
  cmd_demo.cpp
  cmd_export.cpp
  cmd_generate.cpp
  cmd_inspect.cpp
  cmd_map.cpp
  cmd_markers.cpp
  cmd_play.cpp
  cmd_render.cpp
  cmd_segment.cpp
  cmd_serve.cpp)
target_include_directories(boneless PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(boneless PRIVATE
  boneless::core boneless::meshio boneless::assets boneless::mocap_io boneless::solver boneless::runtime
  boneless::markers boneless::crossparam boneless::preview boneless::eval boneless::pipeline
  boneless::pyramid
  boneless::contours
  boneless::shuffler
  CLI11::CLI11 nlohmann_json::nlohmann_json)
