// The window target under a real X server (CI: xvfb-run): opens, presents 100 frames through
// the swapchain and through MIT-SHM (what auto picks for lavapipe under Xvfb), is resized, gives a non-empty screenshot, runs the player, closes cleanly,
// all with zero validation errors and warnings.
#include <gtest/gtest.h>

#include <cstdlib>

#include "core/mesh.h"
#include "assets/shapes.h"
#include "runtime/player.h"
#include "runtime/synthetic_source.h"
#include "vulkan_env.h"

namespace boneless::runtime {
namespace {

// Skips only without a display or without any Vulkan device; with both, a window that does
// not open is a failure (that is what CI under xvfb-run checks).
std::unique_ptr<Renderer> open_window(std::uint32_t w, std::uint32_t h, const RendererOptions& o, std::string& why) {
  boneless::test::prepare_vulkan_env();
  if (!std::getenv("DISPLAY")) {
    why = "no DISPLAY (run under xvfb-run)";
    return nullptr;
  }
  if (!boneless::test::try_offscreen(16, 16, {}, why)) return nullptr;
  return Renderer::create(RenderTarget::kWindow, w, h, o);
}

class WindowPresentTest : public ::testing::TestWithParam<WindowPresent> {};

TEST_P(WindowPresentTest, PresentsResizesScreenshotsAndCloses) {
  RendererOptions o;
  o.validation = true;
  o.vsync = false;
  o.present = GetParam();
  std::string why;
  auto r = open_window(320, 240, o, why);
  if (!r && boneless::test::running_in_ci()) GTEST_FAIL() << "CI=true: " << why;
  if (!r) GTEST_SKIP() << why;
  // Xvfb has MIT-SHM and a 24-bit visual: the shared-memory path must not fall back there. Auto
  // (README's `--present auto`) picks it for lavapipe (llvmpipe) under Xvfb, which has no DRI3.
  const bool lavapipe = r->device_name().find("llvmpipe") != std::string::npos;
  const bool shm = GetParam() == WindowPresent::kShm || (GetParam() == WindowPresent::kAuto && lavapipe);
  EXPECT_EQ(r->presents_through_shm(), shm) << r->device_name();
  const Mesh mesh = make_icosphere(3);
  r->set_mesh(mesh.vertex_count(), mesh.triangles, {}, {});
  Camera cam = Camera::framing(bounding_box(mesh.positions));
  int presented = 0;
  for (int f = 0; f < 100; ++f) {
    r->poll_events(cam);
    if (f == 40) r->resize(400, 300);
    if (f == 99) r->capture_next_frame();
    r->set_overlay_text("frame " + std::to_string(f));
    presented += r->draw(mesh.positions, std::vector<Vec3f>{mesh.positions[0]}, cam).presented;
  }
  EXPECT_GE(presented, 95);
  EXPECT_EQ(r->width(), 400u);
  EXPECT_EQ(r->height(), 300u);
  const RgbaImage shot = r->read_pixels();
  ASSERT_EQ(shot.width, 400u);
  ASSERT_EQ(shot.height, 300u);
  // The screenshot is the frame itself: the same scene rendered offscreen matches it.
  RendererOptions oo;
  oo.validation = true;
  BONELESS_OFFSCREEN_OR_SKIP(off, 400, 300, oo);
  off->set_mesh(mesh.vertex_count(), mesh.triangles, {}, {});
  off->set_overlay_text("frame 99");
  off->draw(mesh.positions, std::vector<Vec3f>{mesh.positions[0]}, cam);
  const RgbaImage ref = off->read_pixels();
  ASSERT_EQ(ref.pixels.size(), shot.pixels.size());
  double diff = 0;
  std::size_t distinct_from_corner = 0;
  for (std::size_t i = 0; i < ref.pixels.size(); i += 4) {
    for (int k = 0; k < 3; ++k) diff += std::abs(int(ref.pixels[i + k]) - int(shot.pixels[i + k]));
    distinct_from_corner += shot.pixels[i] != shot.pixels[0] || shot.pixels[i + 1] != shot.pixels[1];
  }
  EXPECT_LT(diff / (3.0 * 400 * 300), 1.0) << "window screenshot differs from the offscreen render";
  EXPECT_GT(distinct_from_corner, std::size_t(400 * 300 / 4)) << "screenshot is not a flat image";
  EXPECT_FALSE(r->should_close());
  EXPECT_EQ(r->validation_errors(), 0u);
  EXPECT_EQ(r->validation_warnings(), 0u);
  r.reset();  // closes the window, destroys the swapchain and device
}

INSTANTIATE_TEST_SUITE_P(Window, WindowPresentTest,
                         ::testing::Values(WindowPresent::kSwapchain, WindowPresent::kShm, WindowPresent::kAuto),
                         [](const ::testing::TestParamInfo<WindowPresent>& i) {
                           return i.param == WindowPresent::kShm    ? std::string("Shm")
                                  : i.param == WindowPresent::kAuto ? std::string("Auto")
                                                                    : std::string("Swapchain");
                         });

TEST(Window, PlayerRunsInTheWindow) {
  RendererOptions o;
  o.validation = true;
  std::string why;
  auto r = open_window(320, 240, o, why);
  if (!r && boneless::test::running_in_ci()) GTEST_FAIL() << "CI=true: " << why;
  if (!r) GTEST_SKIP() << why;
  WavingSource source(make_capsule(0.2f, 1.0f, 16, 8, 4), 40, 60.0, 40);
  r->set_mesh(source.rest().vertex_count(), source.rest().triangles, {}, {});
  PlayerOptions po;
  po.max_frames = 40;
  Player player(*r, source, po);
  const PlaybackSummary s = player.run();
  EXPECT_GT(s.frames, 0u);
  EXPECT_EQ(s.frames + s.dropped - s.late, player.stats().back().frame + 1) << "shown + skipped = frames passed";
  EXPECT_EQ(r->validation_errors() + r->validation_warnings(), 0u);
}

}  // namespace
}  // namespace boneless::runtime
