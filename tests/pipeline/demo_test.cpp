// README command 1's job: `boneless demo` bakes the bundled MakeHuman body with its marker map and
// renders the bundled CMU capture headless; the bundle is what assets/NOTICE says it is, and a
// missing bundle is a clear error.
#include <gtest/gtest.h>

#include <filesystem>
#include <unistd.h>

#include "meshio/marker_map.h"
#include "mocap_io/marker_stream.h"
#include "pipeline/demo.h"
#include "support/run_command.h"

namespace boneless {
namespace {

using test::quote;
using test::run_command;

const std::string kExe = BONELESS_EXE;
const std::string kVulkanExe = "ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0 " + kExe;

std::filesystem::path temp_dir(const char* name) {
  auto d = std::filesystem::temp_directory_path() / (std::string(name) + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  return d;
}

// The numbers below are the MANIFEST's for the two files (CMU 85_02: 41 points, 810 frames,
// 120 Hz; MakeHuman base: 19,158 file vertices), not values read by our own code first.
TEST(BundledDemo, TheBundleIsTheRealBodyAndCapture) {
  const auto demo = pipeline::bundled_assets_dir() / "demo";
  auto clip = mocap::open_marker_stream(demo / "85_02.c3d");
  EXPECT_EQ(clip->marker_count(), 41u);
  EXPECT_EQ(clip->frame_count(), 810);
  EXPECT_EQ(clip->rate(), 120.0);
  const MarkerMap map = read_marker_map(demo / "makehuman_85_02.markers.json");
  ASSERT_EQ(map.markers.size(), 41u);
  for (const auto& m : map.markers) {
    EXPECT_LT(m.file_vertex, 19158u) << m.name;
    EXPECT_EQ(m.name.rfind("Male:", 0), 0u) << m.name;  // the clip's own labels
  }
  EXPECT_TRUE(std::filesystem::is_regular_file(pipeline::bundled_assets_dir() / "NOTICE"));
}

TEST(BundledDemo, RendersTheBodyHeadless) {
  const auto dir = temp_dir("boneless_demo_bundled_");
  auto r = run_command("env -u DISPLAY " + kVulkanExe + " demo --video --seconds 0.5 --size 320x180 -o " + quote(dir));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("(41 markers)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("810 frames at 120 Hz"), std::string::npos) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "makehuman.rig"));
  // 0.5 s of the 120 Hz capture at the demo's 30 fps: 15 frames.
  auto probe = run_command("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                           "stream=width,height,nb_read_frames -of csv=p=0 " + quote(dir / "demo.mp4"));
  EXPECT_EQ(probe.out, "320,180,15\n");
  std::filesystem::remove_all(dir);
}

TEST(BundledDemo, AMissingBundleIsAClearError) {
  const auto dir = temp_dir("boneless_demo_missing_");
  auto r = run_command("env -u DISPLAY BONELESS_ASSETS=/nonexistent/assets " + kExe + " demo --video -o " + quote(dir));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/nonexistent/assets/demo/makehuman_base.obj"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bundled demo file is missing"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "demo.mp4"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace boneless
