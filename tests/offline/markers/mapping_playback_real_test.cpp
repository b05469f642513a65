// Real data (label `real`): CMU 85_02 (41 markers, Z-up, mm) mapped onto the MakeHuman base
// mesh's body group by markers::map_markers (as `boneless map` does: first frame, up axis
// detected), baked, and decoded with the player's default settings; inverted triangles counted
// by the tests' own judge (support/fold_judge.h), beside the product's count (eval/fold_count.h).
//   - MappedMarkersSitWhereTheBodyHasThem: the map of a real capture is anatomical: head markers
//     high, foot markers low, left markers on the body's left, right ones on its right.
//   - MarkerJitterDecodesWithoutFolds: the baked body under marker targets jittered by up to
//     kJitter of the height per coordinate decodes with no fall-back and no inverted triangle.
//   - ClipPlaysWithoutFoldsOrStretchKnownFailureOnTheRest: issue 15's bars on the clip through
//     the retargeter's motion transfer and the default (ARAP) decoder with soft markers, every
//     3rd frame: at most 2 inverted triangles a frame and no edge stretched or squashed beyond 3x
//     are met; no fold on 99 % of frames is not (a known failure held at today's value; README,
//     "Known limits").
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>

#include "meshio/mesh_io.h"
#include "mocap_io/marker_stream.h"
#include "mocap_io/retarget.h"
#include "eval/accuracy.h"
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

// The map fitted on `map_frame` (0: the first frame, as `boneless map` does without --scan).
Scene make_scene(std::int64_t map_frame = 0) {
  Scene s;
  s.body = test::makehuman_body(read_mesh(test::data_file("human/makehuman_base.obj")));
  s.stream = mocap::open_marker_stream(test::data_file("c3d/cmu/85_02.c3d"));
  MappingOptions mo;
  mo.markers_up = mocap::detect_up_axis(*s.stream).vector().cast<float>();
  const mocap::MarkerFrame first = s.stream->read(map_frame);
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
    // The bar: none. Met by the default ARAP decode (2026-12-21: 0 in each trial); eq. 6.3's G
    // decoder, the default before, inverted 1-2 per trial, 5 in the worst.
    const std::size_t judged = test::count_inverted(s.body.positions, decoder.positions(), s.body.triangles);
    std::printf("jitter trial %d: %zu inverted triangles (bar 0)\n", trial, judged);
    EXPECT_EQ(judged, 0u) << "trial " << trial;
    EXPECT_EQ(folds.inverted(decoder.positions()).size(), judged) << "the product's count agrees with the judge";
  }
}

// Issue 15's bars on the clip as the player plays it (the ARAP decode, the default, the
// retargeter's motion transfer onto the body's proportions, mocap_io/motion_transfer.h, and soft
// markers beyond 0.3 % of the diagonal), every 3rd frame of the whole clip: at most 2 inverted
// triangles on any frame, no triangle edge stretched or squashed beyond 3x. Also asserted: no
// fall-back, the product's fold count (the "folds" column) equals the tests' own judge frame by
// frame.
// KNOWN FAILURE (README, "Known limits"): the issue also asks for no inverted triangle on 99 % of
// frames; not met. Held at today's value, the regression ceiling (lower it when the work lowers
// it; at 1 % it is the bar itself): 2026-12-21, 11 of 270 frames (4.1 %), worst 1, stretch
// 2.38x, squash 2.55x. Without the soft markers: 11.9 % and squash 3.74x. Before the transfer
// (the subject's raw markers pinned): every frame folded, worst 143, mean 50.6 per frame (eq.
// 6.3's G), and an edge stretched 42x whatever the energy.
constexpr double kClipFoldedShareCeiling = 0.042;

struct ClipStats {
  std::size_t frames = 0, folded = 0, worst = 0, fell_back = 0, disagree = 0;
  std::int64_t worst_frame = -1;
  double stretch = 1, squash = 1;
};

// The frame `boneless map --scan 27` fits 85_02 on (README): the subject stands closest to the
// body's rest pose there. On frame 0's map the transfer carries the map's misplaced markers
// along (2026-12-21: 84 % of frames fold, an edge stretches 20x).
constexpr std::int64_t kScanFrame = 75;

ClipStats play_clip(const Scene& s, bool transfer, std::int64_t every) {
  solver::DecoderSettings ds;
  ds.threads = 2;
  // As pipeline::ClipSource plays a C3D with the transfer: markers the body still cannot reach
  // give way beyond 0.3 % of the diagonal (ClipSourceOptions::capture_soft_misfit).
  if (transfer) ds.soft_misfit = 0.003;
  solver::Decoder decoder(s.rig, ds);
  mocap::RetargetOptions ro;
  ro.transfer_motion = transfer;
  ro.align_frame = kScanFrame;  // as the player aligns on the map's frame
  mocap::Retargeter retarget(*s.stream, s.retarget_bindings, ro);
  const eval::FoldCounter folds(s.body.positions, s.body.triangles);
  std::vector<Vec3d> rest(s.body.positions.size()), pose(rest.size());
  for (std::size_t i = 0; i < rest.size(); ++i) rest[i] = s.body.positions[i].cast<double>();
  mocap::RetargetFrame frame;
  ClipStats c;
  for (std::int64_t f = 0; f < retarget.frame_count(); f += every, ++c.frames) {
    retarget.read(f, frame);
    c.fell_back += decoder.decode(frame.targets, frame.valid).fell_back ? 1 : 0;
    const std::size_t n = test::count_inverted(s.body.positions, decoder.positions(), s.body.triangles);
    c.disagree += folds.inverted(decoder.positions()).size() != n ? 1 : 0;
    c.folded += n ? 1 : 0;
    if (n > c.worst) c.worst = n, c.worst_frame = f;
    for (std::size_t i = 0; i < pose.size(); ++i) pose[i] = decoder.positions()[i].cast<double>();
    const eval::EdgeStretch es = eval::edge_stretch(rest, pose, s.body.triangles);
    c.stretch = std::max(c.stretch, es.stretch);
    c.squash = std::max(c.squash, es.squash);
  }
  return c;
}

TEST(MappingPlaybackReal, ClipPlaysWithoutFoldsOrStretchKnownFailureOnTheRest) {
  BONELESS_REQUIRE_DATA("c3d/cmu/85_02.c3d");
  BONELESS_REQUIRE_DATA("human/makehuman_base.obj");
  const Scene s = make_scene(kScanFrame);
  const ClipStats c = play_clip(s, true, 3);
  const double share = double(c.folded) / double(c.frames);
  std::printf("[ KNOWN FAILURE ] 85_02 on the MakeHuman body, motion transferred, %zu frames: %zu with inverted "
              "triangles (%.1f %%; bar 1 %%, ceiling %.1f %%), worst %zu (frame %lld; bar 2), edge stretch %.2fx "
              "(bar 3x), squash %.2fx (bar 3x)\n",
              c.frames, c.folded, 100 * share, 100 * kClipFoldedShareCeiling, c.worst, static_cast<long long>(c.worst_frame),
              c.stretch, c.squash);
  ::testing::Test::RecordProperty("known_failure", "85_02: " + std::to_string(c.folded) + " frames with folds");
  EXPECT_EQ(c.fell_back, 0u);
  EXPECT_EQ(c.disagree, 0u) << "the product's fold count and the tests' judge disagree";
  EXPECT_LE(c.worst, 2u) << "the bar: at most 2 inverted triangles on any frame";
  EXPECT_LE(c.stretch, 3.0) << "the bar: no edge stretched beyond 3x";
  EXPECT_LE(share, kClipFoldedShareCeiling) << "more folded frames than on 2026-12-21: a regression";
  EXPECT_LE(c.squash, 3.0) << "the bar: no edge squashed beyond 3x";
  // The transfer switched off (the raw markers pinned): a few frames already stretch an edge far
  // past the bar, the targets being another person's proportions.
  const ClipStats raw = play_clip(s, false, 90);
  std::printf("[ 85_02 raw markers ] %zu frames: edge stretch %.2fx, worst %zu inverted\n", raw.frames, raw.stretch, raw.worst);
  EXPECT_GT(raw.stretch, 10.0);
}

}  // namespace
}  // namespace boneless::markers
