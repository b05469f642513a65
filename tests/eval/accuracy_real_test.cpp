// The accuracy harness on real glTF samples (label `real`): CesiumMan meets issue 6's bar; Fox
// meets its mean and holds its max at today's value; RiggedSimple's error is a known failure held
// at today's value (frame count from the animation key range, height of the rest pose).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "meshio/gltf_io.h"
#include "eval/accuracy.h"
#include "support/test_data.h"

namespace boneless::eval {
namespace {

// Regression ceilings of the known failures below: 3ab2a9d's decoder (RiggedSimple 20 markers at
// 30 fps: mean 1.765 %, max 18.7 %; Fox 40 markers: max 7.80 %, mean 0.716 %). Issue 15's decoder
// in progress (2026-12-21) gives RiggedSimple 0.042 / 0.30 % at 10 fps (the bar met) and Fox
// 0.626 / 6.33 %: lower the ceilings to those once it is in.
constexpr double kRiggedSimpleMean = 2.0, kRiggedSimpleMax = 19.0, kFoxMax = 7.85;

TEST(AccuracyReal, RiggedSimpleKnownFailureHeldAtTodaysCeiling) {
  BONELESS_REQUIRE_DATA("gltf/RiggedSimple.glb");
  const GltfAsset a = read_gltf(test::data_file("gltf/RiggedSimple.glb"));
  AccuracyOptions opt;
  opt.markers = 20;
  opt.fps = 10;
  const AccuracyReport r = run_accuracy(a, opt, "RiggedSimple");
  EXPECT_EQ(r.frames.size(), 21u);  // keys 1/24 .. 50/24 s
  EXPECT_NEAR(r.height, 9.15, 0.01);
  EXPECT_EQ(r.frames_fell_back, 0u);
  // KNOWN FAILURE (README, "Known limits"): a bent two-bone cylinder, where G's minimum folds the
  // bend; the error is far over issue 6's bar (mean < 1 %, max < 5 %) while the Laplacian
  // baseline is far under it. Held at today's values (2026-12-21, printed), the regression
  // ceilings.
  std::printf("[ KNOWN FAILURE ] RiggedSimple, 20 markers, 10 fps: boneless mean %.3f %% max %.2f %% (ceilings %.3f, "
              "%.2f); Laplacian mean %.3f %%\n",
              r.boneless.mean_error_pct, r.boneless.max_error_pct, kRiggedSimpleMean, kRiggedSimpleMax,
              r.laplacian.mean_error_pct);
  EXPECT_LE(r.boneless.mean_error_pct, kRiggedSimpleMean);
  EXPECT_LE(r.boneless.max_error_pct, kRiggedSimpleMax);
  EXPECT_LT(r.laplacian.mean_error_pct, 1.0);
}

// A second character for the accuracy bar (the decoder's budgets were tuned on CesiumMan): Fox,
// 40 suggested markers, every frame at 30 fps. Mean under 1 % (met); the max stays over issue 6's
// 5 % (a known failure, README "Known limits"), held at today's value.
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
