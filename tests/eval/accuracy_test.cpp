// The accuracy harness on a skinned capsule built in code (two joints, the upper one bending),
// (the real samples are in accuracy_real_test.cpp): frame counts, the dropped subset, exact
// agreement where the animation does not move the mesh, error that grows with the motion, and
// the JSON fields the issue asks for.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>

#include "core/error.h"
#include "meshio/gltf_io.h"
#include "assets/shapes.h"
#include "eval/accuracy.h"
#include "solver/rig.h"
#include "support/bending_capsule.h"

namespace boneless::eval {
namespace {

using test::bending_capsule;

// Bounds on the decoder's error for the 70 degree bend with 16 markers: twice the values
// measured on 2026-12-21 (printed by the test: mean 0.41 %, max 3.8 % of the height, the
// Laplacian baseline 0.67 % and 6.3 %). Not moving at all is 57 % at the tip.
constexpr double kBentMaxPct = 7.5, kBentMeanPct = 0.82;

TEST(Accuracy, StillAnimationIsReproducedExactly) {
  const GltfAsset a = bending_capsule(0.0);
  AccuracyOptions opt;
  opt.markers = 12;
  opt.fps = 10;
  const AccuracyReport r = run_accuracy(a, opt, "capsule");
  EXPECT_EQ(r.frames.size(), 11u);  // 0, 0.1, ..., 1.0
  EXPECT_EQ(r.markers, 12u);
  EXPECT_NEAR(r.height, 2.5, 1e-5);
  EXPECT_LT(r.boneless.max_error_pct, 1e-4);
  EXPECT_LT(r.laplacian.max_error_pct, 1e-4);
  EXPECT_LT(r.boneless.max_energy, 1e-12);
  EXPECT_EQ(r.frames_fell_back, 0u);
}

// The capsule's pose at time t, computed here from the rest position alone (the weights depend
// on y only): joint 1 turns by t * angle about z around (0, 1, 0) (LINEAR rotation keys are
// slerped: the angle grows linearly), joint 0 stays; linear blend of the two.
Vec3d bent(const Vec3d& p, double angle_deg, double t) {
  const double w1 = std::clamp((p.y() - 0.7) / 0.6, 0.0, 1.0);
  const Vec3d c(0, 1, 0);
  const Vec3d turned = Eigen::AngleAxisd(t * angle_deg * M_PI / 180.0, Vec3d::UnitZ()) * (p - c) + c;
  return (1 - w1) * p + w1 * turned;
}

// An extra baseline built from this file's own skinning: `shift` added to every vertex of its
// independently computed truth, or the rest pose when `rest` is set. Times follow the frames
// (fps 4 over [0, 1]).
ExtraBaseline own_pose(double angle_deg, Vec3d shift, bool rest) {
  ExtraBaseline e;
  e.name = "own";
  e.make = [=](const solver::Rig& rig, std::span<const std::uint8_t>) -> BaselineSolve {
    auto frame = std::make_shared<int>(0);
    const std::vector<Vec3d> restpos = rig.welded_positions;
    return [=](std::span<const Vec3f>) {
      const double t = double((*frame)++) / 4.0;
      std::vector<Vec3d> x(restpos.size());
      for (std::size_t w = 0; w < x.size(); ++w) x[w] = rest ? restpos[w] : bent(restpos[w], angle_deg, t) + shift;
      return x;
    };
  };
  return e;
}

TEST(Accuracy, HarnessErrorAgreesWithAnIndependentRecomputation) {
  AccuracyOptions opt;
  opt.markers = 16;
  opt.fps = 4;
  opt.laplacian = false;
  const double angle = 70;
  // The harness's truth against this file's: a baseline returning our pose has no error.
  opt.extra = own_pose(angle, Vec3d::Zero(), false);
  const AccuracyReport exact = run_accuracy(bending_capsule(angle), opt, "capsule");
  ASSERT_EQ(exact.frames.size(), 5u);
  EXPECT_LT(exact.extra.max_error_pct, 1e-4);
  // Every vertex 5 cm off: mean and max are both 0.05 / 2.5 = 2 % of the height in every frame.
  opt.extra = own_pose(angle, Vec3d(0.03, 0.0, -0.04), false);
  const AccuracyReport shifted = run_accuracy(bending_capsule(angle), opt, "capsule");
  for (const FrameAccuracy& f : shifted.frames) {
    EXPECT_NEAR(f.extra.mean_pct, 2.0, 1e-4) << f.time;
    EXPECT_NEAR(f.extra.max_pct, 2.0, 1e-4) << f.time;
  }
  // Not moving at all: the error is the pose's own displacement, frame by frame.
  opt.extra = own_pose(angle, Vec3d::Zero(), true);
  const AccuracyReport still = run_accuracy(bending_capsule(angle), opt, "capsule");
  const Mesh capsule = make_capsule(0.25f, 2.0f, 16, 24, 4);
  for (const FrameAccuracy& f : still.frames) {
    double mx = 0, sum = 0;
    std::set<std::array<float, 3>> seen;  // welded: each distinct position once
    for (const Vec3f& p : capsule.positions) {
      if (!seen.insert({p.x(), p.y(), p.z()}).second) continue;
      const double d = (bent(p.cast<double>(), angle, f.time) - p.cast<double>()).norm();
      mx = std::max(mx, d);
      sum += d;
    }
    EXPECT_NEAR(f.extra.max_pct, 100.0 * mx / 2.5, 1e-3) << f.time;
    EXPECT_NEAR(f.extra.mean_pct, 100.0 * sum / double(seen.size()) / 2.5, 1e-3) << f.time;
  }
  // The tip moves 2 sin(35 deg) * 1.25 = 1.43 units at 70 degrees: 57 % of the height.
  EXPECT_NEAR(still.frames.back().extra.max_pct, 100.0 * 2 * std::sin(35 * M_PI / 180) * 1.25 / 2.5, 0.5);
}

TEST(Accuracy, ErrorGrowsWithTheBendAndIsMeasuredAgainstTheTruth) {
  AccuracyOptions opt;
  opt.markers = 16;
  opt.fps = 4;
  opt.extra = own_pose(70, Vec3d::Zero(), true);
  const AccuracyReport small = run_accuracy(bending_capsule(20), opt, "capsule");
  const AccuracyReport large = run_accuracy(bending_capsule(70), opt, "capsule");
  // The first frame is the rest pose: exact. Later frames bend: the truth moves, markers follow.
  EXPECT_LT(small.frames.front().boneless.max_pct, 1e-4);
  EXPECT_GT(large.frames.back().laplacian.mean_pct, small.frames.back().laplacian.mean_pct);
  EXPECT_GT(large.frames.back().boneless.max_pct, small.frames.back().boneless.max_pct);
  EXPECT_GT(large.frames.back().truth_energy, 0.0);  // the bend changes the local shape
  // Near the measured values (2x; see the printout), and far below not moving at all (the
  // extra baseline keeps the rest pose: 57 % of the height at the tip at 70 degrees).
  std::printf("capsule bent 70 deg, 16 markers: boneless mean %.3f %% max %.3f %%, laplacian mean %.3f %% max %.3f %%, "
              "rest pose max %.2f %%\n",
              large.boneless.mean_error_pct, large.boneless.max_error_pct, large.laplacian.mean_error_pct,
              large.laplacian.max_error_pct, large.extra.max_error_pct);
  EXPECT_LT(large.boneless.max_error_pct, kBentMaxPct);
  EXPECT_LT(large.boneless.mean_error_pct, kBentMeanPct);
  EXPECT_LT(large.boneless.max_error_pct, 0.1 * large.extra.max_error_pct);
  EXPECT_EQ(large.frames_boneless_better_than_extra, large.frames.size() - 1);
}

TEST(Accuracy, WorstVerticesExplainTheMaxError) {
  AccuracyOptions opt;
  opt.markers = 16;
  opt.fps = 4;
  opt.worst = 5;
  const AccuracyReport r = run_accuracy(bending_capsule(70), opt, "capsule");
  ASSERT_EQ(r.worst.size(), 5u);
  EXPECT_DOUBLE_EQ(r.worst[0].max_pct, r.boneless.max_error_pct);  // the worst vertex holds the max
  for (std::size_t i = 1; i < r.worst.size(); ++i) EXPECT_LE(r.worst[i].max_pct, r.worst[i - 1].max_pct);
  for (const WorstVertex& w : r.worst) {
    EXPECT_LT(w.vertex, r.vertices);
    EXPECT_FALSE(w.joint.empty());
    EXPECT_GE(w.height_fraction, 0.0);
    EXPECT_LE(w.height_fraction, 1.0);
    EXPECT_GT(w.marker_distance_pct, 0.0);  // a marker vertex itself has no error
    EXPECT_EQ(w.component_markers, 16u);
  }
  EXPECT_EQ(r.components, 1u);
  EXPECT_EQ(r.components_without_markers, 0u);
}

TEST(Accuracy, DroppedMarkersAreASeededSubset) {
  AccuracyOptions opt;
  opt.markers = 20;
  opt.fps = 2;
  opt.drop_fraction = 0.3;
  const AccuracyReport a = run_accuracy(bending_capsule(40), opt, "capsule");
  const AccuracyReport b = run_accuracy(bending_capsule(40), opt, "capsule");
  EXPECT_EQ(a.dropped.size(), 6u);
  EXPECT_EQ(a.dropped, b.dropped);
  EXPECT_EQ(a.marker_vertices, b.marker_vertices);
  for (std::size_t i = 0; i < a.frames.size(); ++i) EXPECT_DOUBLE_EQ(a.frames[i].boneless.mean_pct, b.frames[i].boneless.mean_pct);
  opt.seed = 7;
  const AccuracyReport c = run_accuracy(bending_capsule(40), opt, "capsule");
  EXPECT_NE(a.dropped, c.dropped);
}

TEST(Accuracy, RejectsBadOptions) {
  const GltfAsset a = bending_capsule(10);
  AccuracyOptions opt;
  opt.markers = 12;
  opt.drop_fraction = 1.0;
  EXPECT_THROW(run_accuracy(a, opt), InputError);
  opt.drop_fraction = 0.9;  // leaves 1 marker
  EXPECT_THROW(run_accuracy(a, opt), InputError);
  opt.drop_fraction = 0;
  opt.animation = 2;
  EXPECT_THROW(run_accuracy(a, opt), InputError);
  opt.animation = 0;
  opt.markers = 100000;
  EXPECT_THROW(run_accuracy(a, opt), InputError);
  GltfAsset still = a;
  still.animations.clear();
  opt.markers = 12;
  EXPECT_THROW(run_accuracy(still, opt), InputError);
}

TEST(Accuracy, JsonHasTheReportedFields) {
  AccuracyOptions opt;
  opt.markers = 12;
  opt.fps = 2;
  const AccuracyReport r = run_accuracy(bending_capsule(30), opt, "capsule");
  const nlohmann::json j = nlohmann::json::parse(accuracy_json(r, true));
  for (const char* method : {"boneless", "laplacian"}) {
    ASSERT_TRUE(j.contains(method)) << method;
    EXPECT_DOUBLE_EQ(j[method]["mean_error_pct"].get<double>(), method == std::string("boneless")
                                                                    ? r.boneless.mean_error_pct
                                                                    : r.laplacian.mean_error_pct);
    EXPECT_TRUE(j[method].contains("max_error_pct"));
  }
  EXPECT_EQ(j["per_frame"].size(), r.frames.size());
  EXPECT_EQ(j["markers"].get<std::size_t>(), 12u);
  EXPECT_FALSE(accuracy_text(r).empty());
}

TEST(Accuracy, ExtraBaselineRunsOnTheSameFramesAndMarkers) {
  AccuracyOptions opt;
  opt.markers = 20;
  opt.fps = 4;
  opt.drop_fraction = 0.3;
  int made = 0, solves = 0;
  std::size_t valid_seen = 0;
  opt.extra.name = "rest";
  // A baseline that ignores the targets and keeps the rest pose: its error is the pose's own
  // displacement, larger than either solver's.
  opt.extra.make = [&](const solver::Rig& rig, std::span<const std::uint8_t> valid) -> BaselineSolve {
    ++made;
    for (std::uint8_t v : valid) valid_seen += v ? 1 : 0;
    EXPECT_EQ(valid.size(), rig.marker_count());
    const std::vector<Vec3d> rest = rig.welded_positions;
    return [&solves, rest](std::span<const Vec3f> targets) {
      ++solves;
      EXPECT_EQ(targets.size(), 20u);
      return rest;
    };
  };
  const AccuracyReport r = run_accuracy(bending_capsule(60), opt, "capsule");
  EXPECT_EQ(made, 1);
  EXPECT_EQ(std::size_t(solves), r.frames.size());
  EXPECT_EQ(valid_seen, 20u - r.dropped.size());
  EXPECT_EQ(r.extra_name, "rest");
  EXPECT_GT(r.extra.mean_error_pct, r.boneless.mean_error_pct);
  EXPECT_EQ(r.frames_boneless_better_than_extra, r.frames.size() - 1);  // all but the unbent first frame
  const nlohmann::json j = nlohmann::json::parse(accuracy_json(r, true));
  ASSERT_TRUE(j.contains("rest"));
  EXPECT_DOUBLE_EQ(j["rest"]["max_error_pct"].get<double>(), r.extra.max_error_pct);
  EXPECT_TRUE(j["per_frame"][0].contains("rest"));
}

}  // namespace
}  // namespace boneless::eval
