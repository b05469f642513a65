// Test helpers for Vulkan tests: XDG_RUNTIME_DIR (the loader otherwise warns about Wayland),
// the installed ICD drivers and layers kept loaded (RTLD_NODELETE) so that LeakSanitizer still
// sees what lavapipe and the validation layer keep after vkDestroyInstance as reachable, and skipping with the reason
// when no Vulkan device exists on the machine.
#pragma once

#include <gtest/gtest.h>
#include <dlfcn.h>
#include <sys/stat.h>

#include <fstream>
#include <regex>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "runtime/renderer.h"

// LeakSanitizer: the validation layer (vulkan-validationlayers 1.3.239) leaks a few KB of its
// own per instance; with the layer kept loaded its frames are named and suppressed here, so a
// leak anywhere else still fails the ASan run.
extern "C" __attribute__((used, visibility("default"))) inline const char* __lsan_default_suppressions() {
  return "leak:libVkLayer_khronos_validation.so\n";
}

namespace boneless::test {

inline void keep_vulkan_drivers_loaded() {
  static const bool done = [] {
    std::error_code ec;
    // Drivers, implicit layers and the validation layer: the ones a test process loads.
    for (const char* dir : {"/usr/share/vulkan/icd.d", "/etc/vulkan/icd.d", "/usr/share/vulkan/implicit_layer.d",
                            "/usr/share/vulkan/explicit_layer.d"}) {
      for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
        const std::string name = entry.path().filename().string();
        if (std::string(dir).find("explicit") != std::string::npos && name.find("khronos_validation") == std::string::npos)
          continue;
        std::ifstream in(entry.path());
        const std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        std::smatch m;
        if (std::regex_search(json, m, std::regex("\"library_path\"\\s*:\\s*\"([^\"]+)\"")))
          ::dlopen(m[1].str().c_str(), RTLD_LAZY | RTLD_NODELETE);
      }
    }
    return true;
  }();
  (void)done;
}

inline void prepare_vulkan_env() {
  keep_vulkan_drivers_loaded();
  if (!std::getenv("XDG_RUNTIME_DIR")) {
    const std::string dir = (std::filesystem::temp_directory_path() / ("boneless-xdg-" + std::to_string(getuid()))).string();
    std::filesystem::create_directories(dir);
    ::chmod(dir.c_str(), 0700);
    ::setenv("XDG_RUNTIME_DIR", dir.c_str(), 0);
  }
}

// An offscreen renderer, or nullptr with the error message in `why` (no device).
inline std::unique_ptr<runtime::Renderer> try_offscreen(std::uint32_t w, std::uint32_t h,
                                                        const runtime::RendererOptions& options, std::string& why) {
  prepare_vulkan_env();
  try {
    return runtime::Renderer::create(runtime::RenderTarget::kOffscreen, w, h, options);
  } catch (const std::runtime_error& e) {
    why = e.what();
    return nullptr;
  }
}

}  // namespace boneless::test

// Creates `var` (an offscreen renderer) or skips the test when the machine has no Vulkan device.
#define BONELESS_OFFSCREEN_OR_SKIP(var, w, h, options)                    \
  std::string var##_why;                                                  \
  auto var = ::boneless::test::try_offscreen((w), (h), (options), var##_why); \
  if (!var) GTEST_SKIP() << "no Vulkan: " << var##_why
