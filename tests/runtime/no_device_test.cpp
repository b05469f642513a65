// With no Vulkan driver visible to the loader, creating a renderer fails with one line that
// names the fix. Its own executable: the loader's driver list is process-wide state.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "runtime/renderer.h"

namespace boneless::runtime {
namespace {

TEST(NoDevice, CreateNamesTheDriverPackage) {
  ::setenv("VK_ICD_FILENAMES", "/nonexistent/boneless_icd.json", 1);
  ::setenv("VK_DRIVER_FILES", "/nonexistent/boneless_icd.json", 1);
  ::setenv("VK_LOADER_DEBUG", "none", 1);
  try {
    auto r = Renderer::create(RenderTarget::kOffscreen, 64, 64);
    ADD_FAILURE() << "renderer created without a driver";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("apt-get install mesa-vulkan-drivers"), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line";
  }
}

}  // namespace
}  // namespace boneless::runtime
