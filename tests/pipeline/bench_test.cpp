// pipeline/bench: on a small generated character and a clip with gaps, the report's figures
// agree with each other and with independent computations (the decoder's own count of free
// markers through ClipSource, the Laplacian baseline solved here, nearest-rank percentiles), bad
// options fail before any decode, the JSON reads back to the same report, and the plot shows the
// bars and lines it describes. No timing is asserted.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "assets/humanoid.h"
#include "assets/shapes.h"
#include "core/error.h"
#include "eval/accuracy.h"
#include "mocap_io/c3d_writer.h"
#include "pipeline/bench.h"
#include "pipeline/bench_report.h"
#include "pipeline/clip_source.h"
#include "runtime/image.h"
#include "solver/laplacian_baseline.h"
#include "solver/rig_file.h"

namespace boneless {
namespace {

constexpr int kFrames = 30;
// Marker 0 is lost for frames 4..23 (longer than the retargeter's 12-frame gap filling), marker
// 2 from frame 25 to the end (no valid sample after it to interpolate to).
bool lost(std::size_t marker, std::int64_t frame) {
  return (marker == 0 && frame >= 4 && frame < 24) || (marker == 2 && frame >= 25);
}

struct Scene {
  std::filesystem::path dir, rig, clip;
};

const Scene& scene() {
  static const Scene s = [] {
    Scene s;
    s.dir = std::filesystem::temp_directory_path() / ("boneless_bench_" + std::to_string(::getpid()));
    std::filesystem::create_directories(s.dir);
    s.rig = s.dir / "h.rig";
    s.clip = s.dir / "walk.c3d";
    const Mesh mesh = make_humanoid(5000);
    std::vector<MarkerBinding> bindings;
    for (auto& [name, v] : humanoid_landmarks(mesh)) bindings.push_back({name, v});
    solver::save_rig(solver::bake_rig(mesh, bindings, {}), s.rig);
    mocap::C3dWriteSpec spec;
    spec.rate = 60;
    for (const auto& m : humanoid_landmark_points()) spec.labels.push_back(m.name);
    mocap::write_c3d(s.clip, spec, kFrames, [](std::int64_t k, mocap::C3dFrame& f) {
      auto m = humanoid_walk_markers(double(k) / 60.0);
      f.xyz.resize(m.size());
      f.valid.resize(m.size());
      for (std::size_t i = 0; i < m.size(); ++i) f.xyz[i] = m[i] * 1000.0f, f.valid[i] = !lost(i, k);
    });
    return s;
  }();
  return s;
}

pipeline::BenchOptions options() {
  pipeline::BenchOptions o;
  o.rig = scene().rig;
  o.clip = scene().clip;
  o.threads = {1, 2};
  o.warmup = 3;
  return o;
}

// One run shared by the tests that only read it.
const pipeline::BenchReport& laplacian_run() {
  static const pipeline::BenchReport r = [] {
    pipeline::BenchOptions o = options();
    o.baseline = "laplacian";
    return pipeline::run_bench(o);
  }();
  return r;
}

TEST(Bench, SummaryIsNearestRank) {
  std::vector<double> v(100);
  std::iota(v.begin(), v.end(), 1.0);
  std::reverse(v.begin(), v.end());
  const pipeline::Summary s = pipeline::summarise(v);
  EXPECT_DOUBLE_EQ(s.median, 50.5);
  EXPECT_DOUBLE_EQ(s.p95, 95);
  EXPECT_DOUBLE_EQ(s.p99, 99);
  EXPECT_DOUBLE_EQ(s.max, 100);
  EXPECT_DOUBLE_EQ(s.mean, 50.5);
}

TEST(Bench, ThreadListParses) {
  EXPECT_EQ(pipeline::parse_thread_list("1,2,4"), (std::vector<unsigned>{1, 2, 4}));
  for (const char* bad : {"", "0", "1,1", "a", "1,", ",2", "1,,2", "300", "-1", "2.5"})
    EXPECT_THROW(pipeline::parse_thread_list(bad), InputError) << bad;
}

TEST(Bench, ReportFiguresAreConsistent) {
  const pipeline::BenchReport& r = laplacian_run();
  EXPECT_EQ(r.version, pipeline::kBenchReportVersion);
  ASSERT_EQ(r.configs.size(), 3u);
  EXPECT_EQ(r.configs[0].method, "boneless");
  EXPECT_EQ(r.configs[0].threads, 1u);
  EXPECT_EQ(r.configs[1].threads, 2u);
  EXPECT_EQ(r.configs[2].method, "laplacian");
  EXPECT_EQ(r.first_frame, 0);
  EXPECT_EQ(r.end_frame, kFrames);
  EXPECT_FALSE(r.machine.cpu_model.empty());
  EXPECT_GE(r.machine.cores, 1u);
  EXPECT_FALSE(r.machine.date_utc.empty());
  EXPECT_GE(r.machine.load_start[0], 0);
  EXPECT_GE(r.machine.load_end[0], 0);
  EXPECT_GT(r.machine.peak_rss_mb, 0);
  for (const pipeline::BenchConfig& c : r.configs) {
    SCOPED_TRACE(c.method + " " + std::to_string(c.threads));
    ASSERT_EQ(c.frames.size(), std::size_t(kFrames));
    EXPECT_EQ(c.repeat_median_ms.size(), 1u);
    EXPECT_GT(c.decode_ms.median, 0);
    EXPECT_GE(c.decode_ms.p95, c.decode_ms.median);
    EXPECT_GE(c.decode_ms.p99, c.decode_ms.p95);
    EXPECT_GE(c.decode_ms.max, c.decode_ms.p99);
    EXPECT_GE(c.cpu_ms.p95, c.cpu_ms.median);
    EXPECT_GT(c.rss_mb, 0);
    double stages = 0, total = 0;
    for (std::size_t i = 0; i < c.frames.size(); ++i) {
      const pipeline::BenchFrame& f = c.frames[i];
      EXPECT_EQ(f.clip_frame, std::int64_t(i));
      double sum = 0;
      for (int s = 0; s < pipeline::kStageCount; ++s) {
        EXPECT_GE(pipeline::stage_value(f.ms, s), 0);
        sum += pipeline::stage_value(f.ms, s);
      }
      EXPECT_NEAR(sum, f.ms.total, 1e-9 + 1e-9 * f.ms.total) << "frame " << i;  // one pass: exact
      stages += sum - f.ms.other;
      total += f.ms.total;
      EXPECT_GE(f.stretch, 1.0);
      EXPECT_GE(f.squash, 1.0);
      EXPECT_GE(f.edge_change, 0.0);
      EXPECT_GE(f.dihedral_change, 0.0);
      EXPECT_FALSE(f.fell_back);
      EXPECT_GT(f.cpu_ms, 0.0);
      const std::uint32_t expected_lost = std::uint32_t(lost(0, f.clip_frame)) + std::uint32_t(lost(2, f.clip_frame));
      EXPECT_EQ(f.markers_invalid, expected_lost) << "frame " << i;
    }
    // The named stages cover the decode (what is left is the gaps between their clocks).
    if (c.method == "boneless") {
      EXPECT_GT(stages, 0.8 * total);
    }
    EXPECT_EQ(c.frames_with_folds, std::size_t(std::count_if(c.frames.begin(), c.frames.end(),
                                                             [](const auto& f) { return f.folds > 0; })));
  }
  // Thread scaling from the same run: the first configuration against itself is 1x.
  ASSERT_EQ(r.scaling.size(), 2u);
  EXPECT_DOUBLE_EQ(r.scaling[0].speedup, 1.0);
  EXPECT_NEAR(r.scaling[1].speedup, r.configs[0].decode_ms.median / r.configs[1].decode_ms.median, 1e-12);
  // The decoder is deterministic across thread counts in shape (its colourings fix the order).
  for (std::size_t i = 0; i < std::size_t(kFrames); ++i) EXPECT_EQ(r.configs[0].frames[i].folds, r.configs[1].frames[i].folds);
}

// The decoder's own count of free markers, through the player's path (ClipSource binds the rig's
// markers to the clip's labels by itself), is what the report counts as invalid.
TEST(Bench, InvalidMarkersAreTheDecodersFreeMarkers) {
  const pipeline::BenchReport& r = laplacian_run();
  pipeline::ClipSourceOptions co;
  co.decoder.threads = 1;
  pipeline::ClipSource source(std::make_shared<const solver::Rig>(solver::load_rig(scene().rig)), scene().clip, co);
  runtime::SourceFrame frame;
  std::size_t with_gaps = 0;
  for (std::size_t i = 0; i < source.frame_count(); ++i) {
    source.produce(i, frame);
    EXPECT_EQ(r.configs[0].frames[i].markers_invalid, source.records()[i].markers_free) << "frame " << i;
    with_gaps += source.records()[i].markers_free > 0;
  }
  EXPECT_EQ(with_gaps, 25u);  // frames 4..23 and 25..29
}

// The baseline's shape figures are those of the Laplacian solved here on the report's targets.
TEST(Bench, LaplacianShapeMatchesAnIndependentSolve) {
  const pipeline::BenchReport& r = laplacian_run();
  const solver::Rig rig = solver::load_rig(scene().rig);
  // Frame 10's targets through the player's own path: a ClipSource's valid markers, in rig order.
  pipeline::ClipSourceOptions co;
  co.decoder.threads = 1;
  co.upright = false;
  co.first_frame = 10;
  co.end_frame = 11;
  pipeline::ClipSource source(std::make_shared<const solver::Rig>(rig), scene().clip, co);
  runtime::SourceFrame frame;
  source.produce(0, frame);
  // frame.markers are the valid targets in rig order; at frame 10 the clip's label 0 is lost.
  const std::string lost_name = humanoid_landmark_points()[0].name;
  std::vector<Vec3f> targets(rig.marker_count(), Vec3f::Zero());
  std::vector<std::uint8_t> valid(rig.marker_count(), 1);
  for (std::size_t k = 0; k < rig.marker_count(); ++k) valid[k] = rig.markers[k].name != lost_name;
  ASSERT_EQ(frame.markers.size(), rig.marker_count() - 1);
  for (std::size_t k = 0, j = 0; k < rig.marker_count(); ++k)
    if (valid[k]) targets[k] = frame.markers[j++];
  const std::vector<Vec3d> pose = solver::laplacian_deform(rig, targets, valid);
  const eval::EdgeStretch es = eval::edge_stretch(rig.welded_positions, pose, rig.welded_triangles);
  const pipeline::BenchFrame& f = r.configs[2].frames[10];
  EXPECT_NEAR(f.stretch, es.stretch, 1e-6 * es.stretch);
  EXPECT_NEAR(f.squash, es.squash, 1e-6 * es.squash);
}

TEST(Bench, ArapBaselineRunsOnTheSameFramesAndTargets) {
  pipeline::BenchOptions o = options();
  o.threads = {1};
  o.frames = "0:12";
  o.baseline = "arap";
  const pipeline::BenchReport r = pipeline::run_bench(o);
  ASSERT_EQ(r.configs.size(), 2u);
  EXPECT_EQ(r.baseline, "arap");
  EXPECT_NE(r.baseline_impl.find("not CGAL"), std::string::npos);
  const pipeline::BenchConfig &ours = r.configs[0], &arap = r.configs[1];
  ASSERT_EQ(arap.frames.size(), 12u);
  for (std::size_t i = 0; i < arap.frames.size(); ++i) {
    EXPECT_GE(arap.frames[i].iterations, 1);
    EXPECT_DOUBLE_EQ(arap.frames[i].ms.total, arap.frames[i].ms.optimise);  // a baseline's time is one stage
    EXPECT_EQ(arap.frames[i].markers_invalid, ours.frames[i].markers_invalid);
    EXPECT_GE(arap.frames[i].stretch, 1.0);
  }
}

TEST(Bench, RepeatsGiveOneMedianPerPassAndStagesNearTheTotal) {
  pipeline::BenchOptions o = options();
  o.threads = {1};
  o.frames = "0:8";
  o.repeat = 3;
  o.warmup = 0;
  const pipeline::BenchReport r = pipeline::run_bench(o);
  ASSERT_EQ(r.configs.size(), 1u);
  const pipeline::BenchConfig& c = r.configs[0];
  EXPECT_EQ(c.repeat_median_ms.size(), 3u);
  // Per-frame medians are taken stage by stage, so their sum is near the total, not equal to it.
  const double sum = c.stage_mean_ms.place + c.stage_mean_ms.coarse + c.stage_mean_ms.optimise + c.stage_mean_ms.fine +
                     c.stage_mean_ms.energy + c.stage_mean_ms.other;
  EXPECT_NEAR(sum, c.stage_mean_ms.total, 0.25 * c.stage_mean_ms.total);
  EXPECT_EQ(r.repeat, 3);
}

TEST(Bench, BadOptionsFailBeforeAnyDecode) {
  auto expect_bad = [](pipeline::BenchOptions o, const std::string& what) {
    EXPECT_THROW(pipeline::run_bench(o), InputError) << what;
  };
  pipeline::BenchOptions o = options();
  o.repeat = 0;
  expect_bad(o, "repeat 0");
  o = options();
  o.threads = {};
  expect_bad(o, "no threads");
  o = options();
  o.threads = {2, 2};
  expect_bad(o, "threads twice");
  o = options();
  o.baseline = "cgal";
  expect_bad(o, "unknown baseline");
  o = options();
  o.frames = "40:50";
  expect_bad(o, "range past the clip");
  o = options();
  o.frames = "5";
  expect_bad(o, "range syntax");
  o = options();
  o.rig = scene().dir / "missing.rig";
  expect_bad(o, "missing rig");
  o = options();
  o.clip = scene().rig;  // not a clip
  expect_bad(o, "not a clip");
}

TEST(BenchReport, JsonRoundTrips) {
  const pipeline::BenchReport& r = laplacian_run();
  const std::string json = pipeline::bench_report_json(r);
  const pipeline::BenchReport back = pipeline::parse_bench_report(json, "r.json");
  EXPECT_EQ(pipeline::bench_report_json(back), json);
  ASSERT_EQ(back.configs.size(), r.configs.size());
  EXPECT_EQ(back.configs[1].frames[7].markers_invalid, r.configs[1].frames[7].markers_invalid);
  EXPECT_DOUBLE_EQ(back.configs[0].decode_ms.p95, r.configs[0].decode_ms.p95);
  EXPECT_EQ(back.machine.cpu_model, r.machine.cpu_model);
}

TEST(BenchReport, OtherTextIsRefused) {
  const std::string json = pipeline::bench_report_json(laplacian_run());
  EXPECT_THROW(pipeline::parse_bench_report("{not json", "x"), InputError);
  EXPECT_THROW(pipeline::parse_bench_report("{\"format\": \"other\"}", "x"), InputError);
  std::string v2 = json;
  v2.replace(v2.find("\"version\": 1"), 12, "\"version\": 99");
  EXPECT_THROW(pipeline::parse_bench_report(v2, "x"), InputError);
  std::string missing = json;
  const auto at = missing.find("\"median\"");
  missing.replace(at, 8, "\"madian\"");
  EXPECT_THROW(pipeline::parse_bench_report(missing, "x"), InputError);
}

TEST(BenchPlot, PngShowsStackedBarsAndLines) {
  const pipeline::BenchReport& r = laplacian_run();
  const std::filesystem::path png = scene().dir / "plot.png";
  preview::write_png(pipeline::plot_bench(r, 900, 200), png);
  const runtime::RgbaImage im = runtime::read_image(png);
  ASSERT_EQ(im.width, 900u);
  ASSERT_GT(im.height, 3u * 200u);
  auto count = [&](preview::Rgb c, std::uint32_t y0, std::uint32_t y1) {
    std::size_t k = 0;
    for (std::uint32_t y = y0; y < y1; ++y)
      for (std::uint32_t x = 0; x < im.width; ++x) {
        const std::uint8_t* p = im.at(x, y);
        k += p[0] == c[0] && p[1] == c[1] && p[2] == c[2];
      }
    return k;
  };
  // Each configuration's panel: the stages it has are drawn, and the p95 line crosses it.
  const preview::Rgb red{220, 30, 30};
  for (std::size_t p = 0; p < r.configs.size(); ++p) {
    SCOPED_TRACE(p);
    const std::uint32_t y0 = 56 + std::uint32_t(p) * 200, y1 = y0 + 200;
    if (r.configs[p].method == "boneless") {
      EXPECT_GT(count(pipeline::stage_colour(2), y0, y1), 100u);  // optimise
      EXPECT_GT(count(pipeline::stage_colour(3), y0, y1), 100u);  // fine
    } else {
      EXPECT_GT(count(pipeline::stage_colour(2), y0, y1), 100u);  // the baseline's solve
      EXPECT_EQ(count(pipeline::stage_colour(3), y0, y1), 0u);
    }
    EXPECT_GT(count(red, y0, y1), 600u);  // a 2-pixel line across the panel
  }
}

}  // namespace
}  // namespace boneless
