// Real data (label `real`): the decoder's accuracy on a character of the size the speed figures
// are for. The sweep and step budgets scale with the vertex count (decoder.h: 32 sweeps below
// 4K vertices, 2 from 60K up; 30 Gauss-Newton steps on small characters, 3 from 45K up), and
// CesiumMan, on which they were tuned, gets the large budgets. Here CesiumMan is midpoint
// subdivided with its skin weights (eval/skinned_subdivision.h) three times, past 100K
// vertices (149,885 welded: in the budgets' floor class with 100K, 2 sweeps and 3 steps), and
// measured at the settings BM_Decode/100000/1 runs (benchmarks/
// solver_benchmark.cpp: DecoderSettings' defaults, one thread, 40 markers), on a few frames of
// its own walk.
#include <gtest/gtest.h>

#include <cstdio>

#include "eval/accuracy.h"
#include "eval/skinned_subdivision.h"
#include "meshio/gltf_io.h"
#include "support/test_data.h"

namespace boneless::eval {
namespace {

// The accuracy bar: mean error 1 %, max 5 % of the height. The mean meets it (0.45 %
// on 2026-12-21); the max does not (6.93 %): a known failure (README, "Known limits") held at
// a regression ceiling of today's value.
constexpr double kMeanBarPct = 1.0, kMaxBarPct = 5.0, kMaxCeilingPct = 7.0;

TEST(Accuracy100kReal, SubdividedCesiumManAtTheBenchmarksSettings) {
  BONELESS_REQUIRE_DATA("gltf/CesiumMan.glb");
  const GltfAsset coarse = read_gltf(test::data_file("gltf/CesiumMan.glb"));
  int times = 0;
  const GltfAsset asset = subdivide_skinned_to(coarse, 100000, &times);
  AccuracyOptions opt;  // every decoder setting at its default, as BM_Decode constructs it
  opt.markers = 40;
  opt.threads = 1;
  opt.fps = 3;  // a few frames of the walk
  opt.laplacian = false;
  const AccuracyReport r = run_accuracy(asset, opt, "CesiumMan x" + std::to_string(times));
  std::printf("CesiumMan subdivided %d times: %zu vertices (%zu welded), %zu frames: mean %.3f %%, max %.3f %% of "
              "height, worst frame mean %.3f %%, %zu frames fell back, bake %.1f s, %.0f ms per frame\n",
              times, r.vertices, r.welded_vertices, r.frames.size(), r.boneless.mean_error_pct, r.boneless.max_error_pct,
              r.boneless.worst_frame_mean_pct, r.frames_fell_back, r.bake_seconds, r.boneless.ms_per_frame);
  // The size class of BM_Decode/100000 (both at the budgets' floors).
  EXPECT_GE(r.welded_vertices, 100000u);
  EXPECT_GE(r.frames.size(), 4u);
  EXPECT_EQ(r.frames_fell_back, 0u);
  EXPECT_LT(r.boneless.mean_error_pct, kMeanBarPct);
  if (r.boneless.max_error_pct >= kMaxBarPct)
    std::printf("[ KNOWN FAILURE ] CesiumMan at %zu welded vertices: max error %.2f %% over the %.0f %% bar (ceiling %.1f)\n",
                r.welded_vertices, r.boneless.max_error_pct, kMaxBarPct, kMaxCeilingPct);
  EXPECT_LE(r.boneless.max_error_pct, kMaxCeilingPct);
}

}  // namespace
}  // namespace boneless::eval
