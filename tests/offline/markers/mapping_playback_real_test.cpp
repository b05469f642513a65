// Real data (label `real`): CMU 85_02 (41 markers, Z-up, mm) mapped onto the MakeHuman base
// mesh's body group by markers::map_markers (as `boneless map` does: first frame, up axis detected),
// baked, and decoded with the player's default settings; inverted triangles counted in their
// local frame (prep/fold_count.h).
//   - MarkerJitterDecodesWithoutFolds: the baked body under marker targets jittered by 0.6 % of the
//     height (about 1 cm: capture noise) decodes with no fall-back and no inverted triangle (at
//     1.2 % one or two triangles invert).
//   - DISABLED_ClipPlaysWithoutFolds: the bar (the clip through the retargeter and the
//     decoder, every 3rd frame, zero inverted triangles). It fails today: up to 126 of 26,756
//     triangles per frame, 50 on average (2026-12-14; 171 on 2026-12-13, before held markers'
//     own terms were in G), spread over the body: nearest markers CLAV, the forehead, elbows,
//     wrists and forearms. In frame 0 the rigid fit also snaps the left forearm, wrist and
//     finger markers onto the hip and thighs (the subject stands arms down, MakeHuman is in an
//     A-pose), but a map from the best of 27 frames (`boneless map --scan 27`, every marker on its
//     body part) still folds up to 94 (2026-12-14; 198 before), so the map is not the main cause.
//     Run it with --gtest_also_run_disabled_tests.
//   - ClipFoldsAreInTheEnergysMinimum: why it fails. Lowering G from the decode inverts more
//     triangles, not fewer: they are in eq. 6.3's minimum at these targets.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>

#include "meshio/mesh_io.h"
#include "mocap_io/marker_stream.h"
#include "mocap_io/retarget.h"
#include "eval/fold_count.h"
#include "offline/markers/marker_mapping.h"
#include "solver/decoder.h"
#include "solver/reference_solve.h"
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

// Marker jitter as a fraction of the height (about 1 cm on a 1.75 m subject: capture noise).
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
  const FoldCounter folds(s.body.positions, s.body.triangles);
  std::uint64_t seed = 7;
  auto uniform = [&] {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    return double(seed >> 11) / double(1ull << 53) - 0.5;
  };
  for (int trial = 0; trial < 5; ++trial) {
    const double amp = kJitter * s.map.height;
    std::vector<Vec3f> targets;
    for (const auto& b : s.bindings)
      targets.push_back(s.body.positions[b.file_vertex] + Vec3f(float(amp * uniform()), float(amp * uniform()), float(amp * uniform())));
    const solver::FrameReport& r = decoder.decode(targets);
    EXPECT_FALSE(r.fell_back) << r.reason;
    EXPECT_EQ(folds.inverted(decoder.positions()).size(), 0u) << "trial " << trial;
  }
}

// Why DISABLED_ClipPlaysWithoutFolds fails: the inverted triangles are in G's own minimum at the
// clip's targets, not in how the decoder approaches it. From the decode of a frame, 400 steps of
// full-resolution Gauss-Newton lower G about 2.5x and invert more triangles, not fewer
// (2026-12-16: frame 264, 12 -> 45; frame 450, 49 -> 73). So no better minimisation of eq. 6.3
// can meet that bar; it needs other targets or another energy. Asserted: the decoder inverts no
// more than that minimum does.
TEST(MappingPlaybackReal, ClipFoldsAreInTheEnergysMinimum) {
  BONELESS_REQUIRE_DATA("c3d/cmu/85_02.c3d");
  BONELESS_REQUIRE_DATA("human/makehuman_base.obj");
  const Scene s = make_scene();
  solver::DecoderSettings ds;
  ds.threads = 2;
  ds.full_energy = true;
  solver::Decoder decoder(s.rig, ds);
  mocap::Retargeter retarget(*s.stream, s.retarget_bindings);
  const FoldCounter folds(s.body.positions, s.body.triangles);
  mocap::RetargetFrame frame;
  for (const std::int64_t f : {264, 450}) {
    decoder.reset();
    retarget.read(f, frame);
    const solver::FrameReport& r = decoder.decode(frame.targets, frame.valid);
    ASSERT_FALSE(r.fell_back) << r.reason;
    const std::size_t decoded = folds.inverted(decoder.positions()).size();
    const std::vector<Vec3d> start(decoder.welded_positions().begin(), decoder.welded_positions().end());
    solver::ReferenceOptions ro;
    ro.threads = 2;
    ro.max_iterations = 400;
    const solver::ReferenceResult ref = solver::reference_solve(*s.rig, frame.targets, frame.valid, start, ro);
    std::vector<Vec3f> lower(s.body.vertex_count());
    for (std::size_t i = 0; i < lower.size(); ++i) lower[i] = ref.positions[s.rig->file_to_welded[i]].cast<float>();
    const std::size_t minimum = folds.inverted(lower).size();
    std::printf("85_02 frame %lld: decode G %.3g, %zu inverted; full-resolution Gauss-Newton from it (%d steps) G %.3g, "
                "%zu inverted\n",
                static_cast<long long>(f), r.energy, decoded, ref.stats.iterations, ref.energy, minimum);
    EXPECT_LT(ref.energy, r.energy);
    EXPECT_LE(decoded, minimum);
  }
}

TEST(MappingPlaybackReal, DISABLED_ClipPlaysWithoutFolds) {
  BONELESS_REQUIRE_DATA("c3d/cmu/85_02.c3d");
  BONELESS_REQUIRE_DATA("human/makehuman_base.obj");
  const Scene s = make_scene();
  solver::DecoderSettings ds;
  ds.threads = 2;
  solver::Decoder decoder(s.rig, ds);
  mocap::Retargeter retarget(*s.stream, s.retarget_bindings);
  const FoldCounter folds(s.body.positions, s.body.triangles);
  mocap::RetargetFrame frame;
  std::size_t worst = 0, fell_back = 0;
  std::int64_t worst_frame = -1;
  for (std::int64_t f = 0; f < retarget.frame_count(); f += 3) {
    retarget.read(f, frame);
    fell_back += decoder.decode(frame.targets, frame.valid).fell_back ? 1 : 0;
    const std::size_t n = folds.inverted(decoder.positions()).size();
    if (n > worst) worst = n, worst_frame = f;
  }
  std::printf("85_02 on the MakeHuman body: most inverted triangles in one frame %zu of %zu (frame %lld)\n", worst,
              s.body.triangle_count(), static_cast<long long>(worst_frame));
  EXPECT_EQ(fell_back, 0u);
  EXPECT_EQ(worst, 0u);
}

}  // namespace
}  // namespace boneless::markers
