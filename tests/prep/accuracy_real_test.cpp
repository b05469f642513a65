// The accuracy harness on the real RiggedSimple sample (label `real`): runs, frame count from
// the animation's key range, height of the rest pose, no fall-backs.
#include <gtest/gtest.h>

#include <cmath>

#include "core/gltf_io.h"
#include "prep/accuracy.h"
#include "support/test_data.h"

namespace boneless::prep {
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

}  // namespace
}  // namespace boneless::prep
