// The accuracy harness on a skinned capsule built in code (two joints, the upper one bending),
// (the real samples are in accuracy_real_test.cpp): frame counts, the dropped subset, exact
// agreement where the animation does not move the mesh, error that grows with the motion, and
// the JSON fields the issue asks for.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "meshio/gltf_io.h"
#include "assets/shapes.h"
#include "eval/accuracy.h"
#include "solver/rig.h"

namespace boneless::eval {
namespace {

// Capsule of height 2 along +y; joint 0 at the origin, joint 1 at y = 1, weights blending over
// y in [0.7, 1.3]. The animation rotates joint 1 about z by `angle` at t = 1 (LINEAR from 0).
GltfAsset bending_capsule(double angle_deg) {
  GltfAsset a;
  a.mesh = make_capsule(0.25f, 2.0f, 16, 24, 4);
  a.nodes.resize(3);
  a.nodes[0].mesh = 0;
  a.nodes[0].skin = 0;
  a.nodes[1].children = {2};
  a.nodes[2].parent = 1;
  a.nodes[2].translation = Vec3d(0, 1, 0);
  a.mesh_node = 0;
  a.scene_roots = {0, 1};
  GltfSkin skin;
  skin.joints = {1, 2};
  Mat4d ib = Mat4d::Identity();
  ib(1, 3) = -1;
  skin.inverse_bind_matrices = {Mat4d::Identity(), ib};
  a.skins = {skin};
  for (const Vec3f& p : a.mesh.positions) {
    const float w1 = std::clamp((p.y() - 0.7f) / 0.6f, 0.0f, 1.0f);
    a.joints.push_back({0, 1, 0, 0});
    a.weights.push_back({1 - w1, w1, 0, 0});
  }
  const double h = 0.5 * angle_deg * M_PI / 180.0;
  GltfSampler s;
  s.input = {0, 1};
  s.output = {0, 0, 0, 1, 0, 0, float(std::sin(h)), float(std::cos(h))};
  s.components = 4;
  GltfAnimation anim;
  anim.samplers = {s};
  anim.channels = {GltfChannel{0, 2, GltfPath::kRotation}};
  a.animations = {anim};
  return a;
}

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

TEST(Accuracy, ErrorGrowsWithTheBendAndIsMeasuredAgainstTheTruth) {
  AccuracyOptions opt;
  opt.markers = 16;
  opt.fps = 4;
  const AccuracyReport small = run_accuracy(bending_capsule(20), opt, "capsule");
  const AccuracyReport large = run_accuracy(bending_capsule(70), opt, "capsule");
  // The first frame is the rest pose: exact. Later frames bend: the truth moves, markers follow.
  EXPECT_LT(small.frames.front().boneless.max_pct, 1e-4);
  EXPECT_GT(large.frames.back().laplacian.mean_pct, small.frames.back().laplacian.mean_pct);
  EXPECT_GT(large.frames.back().laplacian.mean_pct, 0.01);
  // Neither method can be worse than not moving at all by more than the motion itself: the
  // tip moves about 1.2 units (48 % of height) at 70 degrees.
  EXPECT_LT(large.boneless.max_error_pct, 48.0);
  EXPECT_GT(large.frames.back().truth_energy, 0.0);  // the bend changes the local shape
  for (const FrameAccuracy& f : large.frames) {
    EXPECT_LE(f.boneless.mean_pct, f.boneless.max_pct);
    EXPECT_GE(f.boneless.energy, 0.0);
  }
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
