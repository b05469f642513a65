# Runtime tests. Vulkan tests run on whatever device exists (lavapipe in CI) and skip with the
# reason when there is none. ASan: lavapipe "leaks" ~112 bytes at vkDestroyInstance once the
# driver is unloaded (a false positive, see ENVIRONMENT.md), hence detect_leaks=0 on them.
boneless_test(NAME runtime_renderer_test SOURCES renderer_test.cpp LIBS boneless::runtime boneless::core)
