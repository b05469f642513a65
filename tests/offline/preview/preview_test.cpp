// The preview rasteriser: panels, shading, z-buffer (hidden markers hollow), labels, PNG output.
#include <gtest/gtest.h>

#include <fstream>

#include "assets/shapes.h"
#include "offline/preview/preview.h"

namespace boneless::preview {
namespace {

bool is_background(std::array<std::uint8_t, 3> c) { return c[0] == 245 && c[1] == 245 && c[2] == 245; }
bool is_green(std::array<std::uint8_t, 3> c) { return c[0] == 20 && c[1] == 170 && c[2] == 40; }

TEST(Preview, SphereWithVisibleAndHiddenMarkers) {
  const Mesh sphere = make_icosphere(3, 1.0f);
  // One marker on the front (+z) and one on the back (-z) of the sphere, both at the centre
  // of the front view.
  std::vector<PreviewMarker> markers = {{"Sub:FRONT", Vec3f(0, 0, 1.0f), false}, {"BACK", Vec3f(0, 0, -1.0f), false}};
  PreviewOptions o;
  o.panel_width = 200;
  o.panel_height = 240;
  const RgbImage im = render_preview(sphere, markers, o);
  ASSERT_EQ(im.width, 400);
  ASSERT_EQ(im.height, 240);
  // Corners are background.
  EXPECT_TRUE(is_background(im.at(2, im.height - 3)));
  // The front view projects both markers onto the panel centre (100, 135): the front one is
  // drawn filled (centre pixel green), the back one hollow (its ring is drawn but not over the
  // filled disc of the front one).
  const int cx = 100, cy = 135;
  EXPECT_TRUE(is_green(im.at(cx, cy)));
  // Side view: both markers lie on the sphere's silhouette (left and right edge), so both are
  // drawn there too.
  int green_right_panel = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 200; x < 400; ++x) green_right_panel += is_green(im.at(x, y));
  EXPECT_GT(green_right_panel, 20);
  // Shading: a pixel of the sphere away from the markers is neither background nor green.
  const auto shaded = im.at(cx + 40, cy + 40);
  EXPECT_FALSE(is_background(shaded));
  EXPECT_FALSE(is_green(shaded));
}

TEST(Preview, HiddenMarkerIsHollow) {
  const Mesh sphere = make_icosphere(3, 1.0f);
  std::vector<PreviewMarker> markers = {{"B", Vec3f(0.3f, 0.2f, -1.0f), true}};  // behind, flagged (red)
  PreviewOptions o;
  o.panel_width = 200;
  o.panel_height = 240;
  const RgbImage im = render_preview(sphere, markers, o);
  // Find red pixels in the front panel: a ring (hollow), so its centre pixel is not red.
  int red = 0, sx = 0, sy = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < 200; ++x) {
      const auto c = im.at(x, y);
      if (c[0] == 230 && c[1] == 20 && c[2] == 20) ++red, sx += x, sy += y;
    }
  ASSERT_GT(red, 8);
  const auto centre = im.at(sx / red, sy / red);
  EXPECT_FALSE(centre[0] == 230 && centre[1] == 20 && centre[2] == 20);
}

TEST(Preview, TextAndPng) {
  RgbImage im;
  im.width = 60, im.height = 20;
  im.rgb.assign(60 * 20 * 3, 0);
  draw_text(im, 1, 1, "L1", {255, 255, 255}, 1);
  // 'L': left column lit on all 7 rows, bottom row lit across.
  for (int r = 0; r < 7; ++r) EXPECT_EQ(im.at(1, 1 + r)[0], 255);
  for (int c = 0; c < 5; ++c) EXPECT_EQ(im.at(1 + c, 7)[0], 255);
  EXPECT_EQ(im.at(3, 3)[0], 0);
  draw_text(im, 55, 15, "WWW", {255, 255, 255}, 3);  // clipped, must not crash
  const auto path = std::filesystem::temp_directory_path() / "boneless_preview_test.png";
  const Mesh sphere = make_icosphere(1);
  write_preview_png(sphere, {}, PreviewOptions{}, path);
  std::ifstream in(path, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
  std::filesystem::remove(path);
  EXPECT_THROW(write_preview_png(sphere, {}, PreviewOptions{}, "/nonexistent-dir/x.png"), std::exception);
}

}  // namespace
}  // namespace boneless::preview
