# boneless::runtime: Vulkan renderer (offscreen + GLFW window), player loop, PNG / video / PC2
# output. Depends on boneless::core only (never on solver or mocap_io).
find_package(Vulkan REQUIRED)
find_package(glfw3 REQUIRED)
find_package(X11 REQUIRED)  # MIT-SHM presentation of the window (X11::Xext)
find_library(BONELESS_STB_LIBRARY NAMES stb REQUIRED)

add_library(boneless_runtime STATIC
  animation_writer.cpp
  glb_animation_writer.cpp
  usd_writer.cpp
  camera.cpp
  internal/contact_shadow.cpp
  face_culling.cpp
  frame_output.cpp
  frame_stats.cpp
  image.cpp
  normals.cpp
  offscreen_renderer.cpp
  internal/overlay_text.cpp
  player.cpp
  point_cache.cpp
  renderer.cpp
  internal/renderer_base.cpp
  synthetic_source.cpp
  texture.cpp
  video_writer.cpp
  internal/vk_context.cpp
  window_renderer.cpp)
add_library(boneless::runtime ALIAS boneless_runtime)
target_include_directories(boneless_runtime PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(boneless_runtime
  PUBLIC boneless::core
  PRIVATE boneless_shaders Vulkan::Vulkan glfw X11::X11 X11::Xext ${BONELESS_STB_LIBRARY} nlohmann_json::nlohmann_json Threads::Threads)
# Vulkan structs are initialised as {sType} / {sType, pNext}: the rest is zero on purpose.
target_compile_options(boneless_runtime PRIVATE -Wno-missing-field-initializers)
