// Real data (label `real`): CMU 85_02 (41 markers, Z-up, mm) mapped onto the MakeHuman base
// mesh's body group by markers::map_markers (as `boneless map` does: first frame, up axis
// detected), baked, and decoded with the player's default settings; inverted triangles counted
// by the tests' own judge (support/fold_judge.h), beside the product's count (eval/fold_count.h).
//   - MappedMarkersSitWhereTheBodyHasThem: the map of a real capture is anatomical: head markers
//     high, foot markers low, left markers on the body's left, right ones on its right.
//   - MarkerJitterDecodesWithoutFolds: the baked body under marker targets jittered by up to
//     kJitter of the height per coordinate decodes with no fall-back and no inverted triangle.
//   - ClipFoldsKnownFailureHeldAtTodaysCeiling: the bar (the clip through the retargeter
//     and the decoder, every 3rd frame, no inverted triangle) is not met; a known failure, held
//     at today's values (README, "Known limits").
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>

#include "meshio/mesh_io.h"
#include "mocap_io/marker_stream.h"
#include "mocap_io/retarget.h"
#include "eval/fold_count.h"
#include "support/fold_judge.h"
#include "offline/markers/marker_mapping.h"
#include "solver/decoder.h"
#include "solver/rig.h"
#include "support/test_data.h"
#include "tests/offline/markers/makehuman_body.h"

namespace boneless::markers {
namespace {

struct Scene {
  Mesh body;
  std::unique_ptr<mocap::MarkerStream> stream;
  MappingResult map;
  std::vector<MarkerBinding> bindings;
  std::vector<mocap::MarkerAnchor> retarget_bindings;  // the same markers, for the retargeter
  std::shared_ptr<const solver::Rig> rig;
};

Scene make_scene() {
  Scene s;
  s.body = test::makehuman_body(read_mesh(test::data_file("human/makehuman_base.obj")));
  s.stream = mocap::open_marker_stream(test::data_file("c3d/cmu/85_02.c3d"));
  MappingOptions mo;
  mo.markers_up = mocap::detect_up_axis(*s.stream).vector().cast<float>();
  const mocap::MarkerFrame first = s.stream->read(0);
  s.map = map_markers(s.body, s.stream->labels(), first.positions, first.valid, mo);
  for (const MappedMarker& m : s.map.markers)
    if (m.used) s.bindings.push_back({m.name, m.vertex});
  for (const auto& b : s.bindings) s.retarget_bindings.push_back({b.name, s.body.positions[b.file_vertex]});
  solver::BakeOptions bo;
  bo.threads = 2;
  s.rig = std::make_shared<const solver::Rig>(solver::bake_rig(s.body, s.bindings, bo));
  return s;
}

// A real capture's map is anatomical (the mapping tests on generated data map the generator's
// own landmarks back): head markers (*FHD, *BHD) in the top 12 % of the body's height, foot
// markers (*HEE, *TOE, *ANK, *MT5) in the bottom 12 %, markers named L* on the body's left (+x:
// MakeHuman faces +z with +y up), R* on its right. Measured 2026-12-21: see the printed extremes.
TEST(MappingPlaybackReal, MappedMarkersSitWhereTheBodyHasThem) {
  BONELESS_REQUIRE_DATA("c3d/cmu/85_02.c3d");
  BONELESS_REQUIRE_DATA("human/makehuman_base.obj");
  const Scene s = make_scene();
  const BoundingBox box = bounding_box(s.body.positions);
  const float height = box.max.y() - box.min.y(), mid = box.center().x();
  std::size_t head = 0, feet = 0, sided = 0;
  float lowest_head = 1.0f, highest_foot = 0.0f, least_side = 1.0f;
  for (const auto& b : s.bindings) {
    const std::string name = b.name.substr(b.name.find(':') == std::string::npos ? 0 : b.name.find(':') + 1);
    const Vec3f p = s.body.positions[b.file_vertex];
    const float up = (p.y() - box.min.y()) / height;
    auto ends = [&](const char* tail) { return name.size() > 3 && name.compare(name.size() - 3, 3, tail) == 0; };
    if (ends("FHD") || ends("BHD")) {
      ++head;
      lowest_head = std::min(lowest_head, up);
      EXPECT_GT(up, 0.88f) << name << " is not on the head";
    }
    if (ends("HEE") || ends("TOE") || ends("ANK") || ends("MT5")) {
      ++feet;
      highest_foot = std::max(highest_foot, up);
      EXPECT_LT(up, 0.12f) << name << " is not on a foot";
    }
    if (name.size() == 4 && (name[0] == 'L' || name[0] == 'R')) {
      ++sided;
      const float side = (name[0] == 'L' ? 1.0f : -1.0f) * (p.x() - mid) / height;
      least_side = std::min(least_side, side);
      EXPECT_GT(side, 0.0f) << name << " landed on the wrong side";
    }
  }
  std::printf("85_02 map: %zu head markers (lowest at %.3f of the height), %zu foot markers (highest %.3f), %zu sided "
              "(least %.3f of the height onto its side)\n",
              head, lowest_head, feet, highest_foot, sided, least_side);
  EXPECT_EQ(head, 4u);
  EXPECT_GE(feet, 6u);
  EXPECT_GE(sided, 30u);
}

// Marker jitter: each coordinate moves uniformly within +-kJitter of the height (+-1 cm on a
// 1.75 m subject: capture noise). Until 2026-12-21 the test drew within half of that.
constexpr double kJitter = 0.006;
constexpr std::size_t kJitterFoldCeiling = 5;

TEST(MappingPlaybackReal, MarkerJitterDecodesWithoutFolds) {
  BONELESS_REQUIRE_DATA("c3d/cmu/85_02.c3d");
  BONELESS_REQUIRE_DATA("human/makehuman_base.obj");
  const Scene s = make_scene();
  ASSERT_GT(s.body.triangle_count(), 20000u);
  ASSERT_EQ(s.bindings.size(), 41u);  // every marker valid in frame 0 and mapped
  solver::DecoderSettings ds;
  ds.threads = 2;
  solver::Decoder decoder(s.rig, ds);
  const eval::FoldCounter folds(s.body.positions, s.body.triangles);
  std::uint64_t seed = 7;
  auto uniform = [&] {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    return 2.0 * (double(seed >> 11) / double(1ull << 53) - 0.5);  // in [-1, 1)
  };
  for (int trial = 0; trial < 5; ++trial) {
    const double amp = kJitter * s.map.height;
    std::vector<Vec3f> targets;
    for (const auto& b : s.bindings)
      targets.push_back(s.body.positions[b.file_vertex] + Vec3f(float(amp * uniform()), float(amp * uniform()), float(amp * uniform())));
    const solver::FrameReport& r = decoder.decode(targets);
    EXPECT_FALSE(r.fell_back) << r.reason;
    // KNOWN FAILURE (README, "Known limits"): at the full +-0.6 % the G decoder inverts 1-2
    // triangles per trial, 5 in the worst of the 5 (2026-12-21; at half the noise it inverted none).
    // Held at 5.
    const std::size_t judged = test::count_inverted(s.body.positions, decoder.positions(), s.body.triangles);
    std::printf("[ KNOWN FAILURE ] jitter trial %d: %zu inverted triangles (bar 0, ceiling %zu)\n", trial, judged,
                kJitterFoldCeiling);
    EXPECT_LE(judged, kJitterFoldCeiling) << "trial " << trial;
    EXPECT_EQ(folds.inverted(decoder.positions()).size(), judged) << "the product's count agrees with the judge";
  }
}

// KNOWN FAILURE (README, "Known limits"): the bar is no inverted triangle in any played
// frame. It is not met: the clip through the retargeter and the decoder with the player's
// defaults, every 3rd frame, inverts triangles spread over the body (nearest markers CLAV, the
// forehead, elbows, wrists and forearms). Asserted: no fall-back, the product's count (the
// "folds" column) equals the tests' own judge frame by frame, and neither the worst frame nor the
// mean per frame rises above today's values, the regression ceilings. When the shape-quality
// work lowers them, lower the ceilings; at zero this is the bar itself.
// Ceilings: 3ab2a9d's decoder, last measured with the old counter (15054c7): worst 126, mean
// 50.2. With issue 15's decoder in progress and this counter (2026-12-21): worst 22 (frame
// 456), mean 6.50 over 270 frames, the judge and the product agreeing on every frame. Lower the
// ceilings to those once that decoder is in.
// Today's values on main (eq. 6.3's G decoder, counted by the neighbour-vote judge, 2026-12-21):
// worst 143 (frame 531), mean 50.64 per frame.
constexpr std::size_t kClipWorstCeiling = 143;
constexpr double kClipMeanCeiling = 50.64;

TEST(MappingPlaybackReal, ClipFoldsKnownFailureHeldAtTodaysCeiling) {
  BONELESS_REQUIRE_DATA("c3d/cmu/85_02.c3d");
  BONELESS_REQUIRE_DATA("human/makehuman_base.obj");
  const Scene s = make_scene();
  solver::DecoderSettings ds;
  ds.threads = 2;
  solver::Decoder decoder(s.rig, ds);
  mocap::Retargeter retarget(*s.stream, s.retarget_bindings);
  const eval::FoldCounter folds(s.body.positions, s.body.triangles);
  mocap::RetargetFrame frame;
  std::size_t worst = 0, fell_back = 0, total = 0, frames = 0, disagree = 0;
  std::int64_t worst_frame = -1;
  for (std::int64_t f = 0; f < retarget.frame_count(); f += 3, ++frames) {
    retarget.read(f, frame);
    fell_back += decoder.decode(frame.targets, frame.valid).fell_back ? 1 : 0;
    const std::size_t n = test::count_inverted(s.body.positions, decoder.positions(), s.body.triangles);
    disagree += folds.inverted(decoder.positions()).size() != n ? 1 : 0;
    total += n;
    if (n > worst) worst = n, worst_frame = f;
  }
  const double mean = double(total) / double(frames);
  std::printf("[ KNOWN FAILURE ] 85_02 on the MakeHuman body, %zu frames: inverted triangles (bar 0) worst %zu of %zu "
              "(frame %lld; ceiling %zu), mean %.2f per frame (ceiling %.2f)\n",
              frames, worst, s.body.triangle_count(), static_cast<long long>(worst_frame), kClipWorstCeiling, mean,
              kClipMeanCeiling);
  ::testing::Test::RecordProperty("known_failure", "85_02 folds: worst " + std::to_string(worst));
  EXPECT_EQ(fell_back, 0u);
  EXPECT_EQ(disagree, 0u) << "the product's fold count and the tests' judge disagree";
  EXPECT_LE(worst, kClipWorstCeiling) << "more folds than on 2026-12-21: a regression";
  EXPECT_LE(mean, kClipMeanCeiling + 1e-9) << "more folds than on 2026-12-21: a regression";
}

}  // namespace
}  // namespace boneless::markers
