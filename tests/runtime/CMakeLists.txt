# Runtime tests. Vulkan tests run on whatever device exists (lavapipe in CI) and skip with the
# reason when there is none. ASan: lavapipe "leaks" ~112 bytes at vkDestroyInstance once the
# driver is unloaded (a false positive, see ENVIRONMENT.md), hence detect_leaks=0 on them.
boneless_test(NAME runtime_renderer_test SOURCES renderer_test.cpp LIBS boneless::runtime boneless::meshio boneless::assets)
# Animated-mesh outputs (MDD, USD, glTF morph targets, PC2); the USD golden file is in golden/.
boneless_test(NAME runtime_animation_writer_test SOURCES animation_writer_test.cpp LIBS boneless::runtime TinyGLTF::TinyGLTF)
target_compile_definitions(runtime_animation_writer_test PRIVATE BONELESS_TEST_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
# Our MDD, PC2 and glTF read back by Blender (Debian blender, headless, about 10 s): label interop.
boneless_test(NAME runtime_blender_interop_test SOURCES blender_interop_test.cpp LIBS boneless::runtime boneless::meshio
              LABELS interop)
target_compile_definitions(runtime_blender_interop_test PRIVATE BONELESS_TEST_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
boneless_test(NAME runtime_output_test SOURCES output_test.cpp LIBS boneless::runtime boneless::meshio boneless::assets)
boneless_test(NAME runtime_player_test SOURCES player_test.cpp LIBS boneless::runtime boneless::meshio boneless::assets nlohmann_json::nlohmann_json)

# The window path needs an X server: registered directly, wrapped in xvfb-run, label `window`.
add_executable(runtime_window_test window_test.cpp)
target_link_libraries(runtime_window_test PRIVATE boneless::runtime boneless::meshio boneless::assets GTest::gtest GTest::gtest_main)
target_include_directories(runtime_window_test PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
find_program(BONELESS_XVFB_RUN xvfb-run)
if(BONELESS_XVFB_RUN)
  add_test(NAME runtime_window_test
           COMMAND ${BONELESS_XVFB_RUN} -a -s "-screen 0 1280x720x24 -nolisten tcp"
                   $<TARGET_FILE:runtime_window_test> --gtest_filter=Window*)
  # Registered by hand, so without gtest_discover_tests' skip pattern: add it, or a skip passes.
  set_tests_properties(runtime_window_test PROPERTIES LABELS window TIMEOUT 120
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0" SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
endif()
boneless_test(NAME runtime_no_device_test SOURCES no_device_test.cpp LIBS boneless::runtime boneless::assets)
boneless_test(NAME runtime_texture_test SOURCES texture_test.cpp LIBS boneless::runtime boneless::meshio boneless::assets)
boneless_test(NAME runtime_texture_real_test SOURCES texture_real_test.cpp LIBS boneless::runtime boneless::meshio boneless::assets LABELS real)
boneless_test(NAME runtime_camera_follow_test SOURCES camera_follow_test.cpp LIBS boneless::runtime)
