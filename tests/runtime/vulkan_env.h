// Test helpers for Vulkan tests: XDG_RUNTIME_DIR (the loader otherwise warns about Wayland),
// the installed ICD drivers and layers kept loaded (RTLD_NODELETE) so that LeakSanitizer still
// sees what lavapipe and the validation layer keep after vkDestroyInstance as reachable, and skipping with the reason
// when no Vulkan device exists on the machine. Whether one exists is asked of the loader directly
// (vkEnumeratePhysicalDevices), not read from the renderer's error: where a device exists, a
// renderer that fails to start (a shader, a pipeline, a format) fails the test. With CI=true the
// machine is expected to have one (lavapipe), so a missing device fails too.
#pragma once

#include <gtest/gtest.h>
#include <dlfcn.h>
#include <sys/stat.h>

#include <fstream>
#include <regex>

#include <vulkan/vulkan.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <stdexcept>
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

// Physical devices the Vulkan loader reports (0 without a loader or driver, with the reason in
// `why`). Asks the loader itself (dlopen, no link to Vulkan), independent of the renderer.
inline std::uint32_t vulkan_device_count(std::string& why) {
  prepare_vulkan_env();
  void* lib = ::dlopen("libvulkan.so.1", RTLD_NOW | RTLD_LOCAL);
  if (!lib) {
    why = "no Vulkan loader (libvulkan.so.1)";
    return 0;
  }
  const auto gipa = reinterpret_cast<PFN_vkGetInstanceProcAddr>(::dlsym(lib, "vkGetInstanceProcAddr"));
  const auto create = gipa ? reinterpret_cast<PFN_vkCreateInstance>(gipa(nullptr, "vkCreateInstance")) : nullptr;
  if (!create) {
    why = "the Vulkan loader has no vkCreateInstance";
    return 0;
  }
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.apiVersion = VK_API_VERSION_1_0;
  VkInstanceCreateInfo ci{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  ci.pApplicationInfo = &app;
  VkInstance instance = VK_NULL_HANDLE;
  if (create(&ci, nullptr, &instance) != VK_SUCCESS) {
    why = "vkCreateInstance failed: no Vulkan driver";
    return 0;
  }
  const auto enumerate = reinterpret_cast<PFN_vkEnumeratePhysicalDevices>(gipa(instance, "vkEnumeratePhysicalDevices"));
  const auto destroy = reinterpret_cast<PFN_vkDestroyInstance>(gipa(instance, "vkDestroyInstance"));
  std::uint32_t n = 0;
  if (enumerate) enumerate(instance, &n, nullptr);
  if (destroy) destroy(instance, nullptr);
  if (n == 0) why = "the Vulkan loader reports no physical device";
  return n;
}

// True when the environment says this is CI (CI=true), where a skip would hide a regression.
inline bool running_in_ci() {
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true";
}

// An offscreen renderer, or nullptr with the reason in `why` when the machine has no Vulkan
// device. Where a device exists, the renderer's error is rethrown: the test fails with it.
inline std::unique_ptr<runtime::Renderer> try_offscreen(std::uint32_t w, std::uint32_t h,
                                                        const runtime::RendererOptions& options, std::string& why) {
  prepare_vulkan_env();
  try {
    return runtime::Renderer::create(runtime::RenderTarget::kOffscreen, w, h, options);
  } catch (const std::runtime_error& e) {
    std::string none;
    if (vulkan_device_count(none) > 0)
      throw std::runtime_error(std::string("a Vulkan device exists, but the renderer failed: ") + e.what());
    why = std::string(e.what()) + " (" + none + ")";
    return nullptr;
  }
}

}  // namespace boneless::test

// Creates `var` (an offscreen renderer) or skips the test when the machine has no Vulkan device
// (fails instead with CI=true). A renderer that fails where a device exists fails the test.
#define BONELESS_OFFSCREEN_OR_SKIP(var, w, h, options)                                       \
  std::string var##_why;                                                                     \
  auto var = ::boneless::test::try_offscreen((w), (h), (options), var##_why);                \
  if (!var && ::boneless::test::running_in_ci()) GTEST_FAIL() << "CI=true, no Vulkan: " << var##_why; \
  if (!var) GTEST_SKIP() << "no Vulkan: " << var##_why
