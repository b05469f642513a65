// The accuracy harness on real glTF samples (label `real`), the default (ARAP) decoder: CesiumMan
// and RiggedSimple meet issue 6's bar, CesiumMan with no folded frame (issue 15); Fox meets its
// mean and holds its max at today's value (frame count from the animation key range, height of
// the rest pose).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "meshio/gltf_io.h"
#include "eval/accuracy.h"
#include "support/test_data.h"

namespace boneless::eval {
namespace {

// Regression ceiling of the known failure below: Fox's max, 6.33 % with the ARAP decode (the
// default since issue 15; CGAL ARAP on the same markers: 6.33 %); 7.80 % with eq. 6.3's G.
constexpr double kFoxMax = 6.35;

// RiggedSimple, a bent two-bone cylinder: eq. 6.3's G folds the bend in its own minimum (mean
// 1.765 %, max 18.7 % at 3ab2a9d, far over issue 6's bar of mean < 1 %, max < 5 %). The ARAP
// decode meets the bar (2026-12-21: 0.042 / 0.30 %); switched back to G, this test fails.
TEST(AccuracyReal, RiggedSimpleMeetsTheBar) {
  BONELESS_REQUIRE_DATA("gltf/RiggedSimple.glb");
  const GltfAsset a = read_gltf(test::data_file("gltf/RiggedSimple.glb"));
  AccuracyOptions opt;
  opt.markers = 20;
  opt.fps = 10;
  const AccuracyReport r = run_accuracy(a, opt, "RiggedSimple");
  EXPECT_EQ(r.frames.size(), 21u);  // keys 1/24 .. 50/24 s
  EXPECT_NEAR(r.height, 9.15, 0.01);
  EXPECT_EQ(r.frames_fell_back, 0u);
  std::printf("[ RiggedSimple, 20 markers, 10 fps ] boneless mean %.3f %% max %.2f %%, %zu frames with folds; Laplacian "
              "mean %.3f %%\n",
              r.boneless.mean_error_pct, r.boneless.max_error_pct, r.boneless.frames_with_folds, r.laplacian.mean_error_pct);
  EXPECT_LT(r.boneless.mean_error_pct, 1.0);
  EXPECT_LT(r.boneless.max_error_pct, 5.0);
  EXPECT_LT(r.laplacian.mean_error_pct, 1.0);
}

// A second character for the accuracy bar (the decoder's budgets were tuned on CesiumMan): Fox,
// 40 suggested markers, every frame at 30 fps. Mean under 1 % (met); the max stays over issue 6's
// 5 % (a known failure, README "Known limits"; CGAL ARAP misses it by as much), held at today's
// value. No folded frame (issue 15).
TEST(AccuracyReal, FoxForty) {
  BONELESS_REQUIRE_DATA("gltf/Fox.glb");
  const GltfAsset a = read_gltf(test::data_file("gltf/Fox.glb"));
  AccuracyOptions opt;
  opt.markers = 40;
  opt.threads = 2;
  const AccuracyReport r = run_accuracy(a, opt, "Fox");
  ASSERT_GT(r.frames.size(), 50u);
  EXPECT_EQ(r.frames_fell_back, 0u);
  std::printf("[ Fox, 40 markers, %zu frames ] boneless mean %.3f %% max %.2f %% (max ceiling %.2f); Laplacian mean "
              "%.3f %% max %.2f %%\n",
              r.frames.size(), r.boneless.mean_error_pct, r.boneless.max_error_pct, kFoxMax, r.laplacian.mean_error_pct,
              r.laplacian.max_error_pct);
  EXPECT_LT(r.boneless.mean_error_pct, 1.0);
  EXPECT_LE(r.boneless.max_error_pct, kFoxMax);
  EXPECT_EQ(r.boneless.frames_with_folds, 0u);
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
  // Issue 15: no frame with a fold (eq. 6.3's G folded 57 of 61 frames here, up to 8 triangles).
  std::printf("[ CesiumMan ] %zu frames with folds (most %zu), edge stretch %.2fx, squash %.2fx\n",
              r.boneless.frames_with_folds, r.boneless.max_folds, r.boneless.max_stretch, r.boneless.max_squash);
  EXPECT_EQ(r.boneless.frames_with_folds, 0u);
}

}  // namespace
}  // namespace boneless::eval
