// The accuracy harness on real glTF samples (label `real`): RiggedSimple runs (frame count from
// the animation key range, height of the rest pose, no fall-backs); CesiumMan meets issue 6's bar.
#include <gtest/gtest.h>

#include <cmath>

#include "meshio/gltf_io.h"
#include "eval/accuracy.h"
#include "support/test_data.h"

namespace boneless::eval {
namespace {

TEST(AccuracyReal, RiggedSimpleRuns) {
  BONELESS_REQUIRE_DATA("gltf/RiggedSimple.glb");
  const GltfAsset a = read_gltf(test::data_file("gltf/RiggedSimple.glb"));
  AccuracyOptions opt;
  opt.markers = 20;
  opt.fps = 10;
  const AccuracyReport r = run_accuracy(a, opt, "RiggedSimple");
  EXPECT_EQ(r.frames.size(), 21u);  // keys 1/24 .. 50/24 s
  EXPECT_NEAR(r.height, 9.15, 0.01);
  EXPECT_EQ(r.frames_fell_back, 0u);
  EXPECT_GT(r.laplacian.mean_error_pct, 0.0);
  EXPECT_TRUE(std::isfinite(r.boneless.max_error_pct));
}

// Issue 6's bar on CesiumMan with 40 suggested markers, every animation frame at 30 fps: mean
// vertex error under 1 % of the height, no frame's max error over 5 %, and less mean error than
// the Laplacian baseline on every frame.
TEST(AccuracyReal, CesiumManForty) {
  BONELESS_REQUIRE_DATA("gltf/CesiumMan.glb");
  const GltfAsset a = read_gltf(test::data_file("gltf/CesiumMan.glb"));
  AccuracyOptions opt;
  opt.markers = 40;
  opt.threads = 2;
  const AccuracyReport r = run_accuracy(a, opt, "CesiumMan");
  ASSERT_GT(r.frames.size(), 50u);
  EXPECT_EQ(r.frames_fell_back, 0u);
  std::cout << "[ CesiumMan, 40 markers, " << r.frames.size() << " frames ] boneless mean " << r.boneless.mean_error_pct
            << " % max " << r.boneless.max_error_pct << " %; Laplacian mean " << r.laplacian.mean_error_pct << " % max "
            << r.laplacian.max_error_pct << " %\n";
  EXPECT_LT(r.boneless.mean_error_pct, 1.0);
  EXPECT_LT(r.boneless.max_error_pct, 5.0);
  for (const FrameAccuracy& f : r.frames) EXPECT_LT(f.boneless.mean_pct, f.laplacian.mean_pct) << "t = " << f.time;
}

}  // namespace
}  // namespace boneless::eval
