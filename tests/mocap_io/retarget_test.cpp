// Retargeting: Umeyama recovers a known similarity, unit conversion, up-axis detection,
// gap filling (short gaps interpolated, long ones left invalid), the whole chain.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "core/error.h"
#include "marker_test_stream.h"
#include "mocap_io/retarget.h"

namespace boneless::mocap {
namespace {

using test_util::FunctionStream;

// A standing "body": 20 points, 1.7 units tall along `up`, about 0.5 wide.
std::vector<Vec3d> body_points(int up) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> w(-0.25, 0.25), h(0.0, 1.7);
  std::vector<Vec3d> p;
  for (int i = 0; i < 20; ++i) {
    Vec3d v(w(rng), w(rng), w(rng));
    v[up] = i < 2 ? (i == 0 ? 0.0 : 1.7) : (i < 4 ? 0.05 : 0.8 + 0.9 * (h(rng) / 1.7));  // feet low, most markers up high
    p.push_back(v);
  }
  return p;
}

Similarity known_similarity() {
  Similarity s;
  s.scale = 2.75;
  s.rotation = Eigen::AngleAxisd(0.7, Vec3d(1, -2, 0.5).normalized()).toRotationMatrix();
  s.translation = Vec3d(10, -3, 4.5);
  return s;
}

TEST(Umeyama, RecoversAKnownSimilarity) {
  const auto rest = body_points(1);
  const Similarity s = known_similarity();
  std::vector<Vec3d> moved;
  for (const auto& p : rest) moved.push_back(s.apply(p));
  // fit maps `moved` back onto `rest`: the inverse similarity.
  const auto fit = fit_similarity(moved, rest, true);
  ASSERT_TRUE(fit);
  EXPECT_NEAR(fit->scale, 1.0 / s.scale, 1e-6);
  EXPECT_LE((fit->rotation - s.rotation.transpose()).norm(), 1e-6);
  for (std::size_t i = 0; i < rest.size(); ++i) EXPECT_LE((fit->apply(moved[i]) - rest[i]).norm(), 1e-6);
  // And the forward direction.
  const auto fwd = fit_similarity(rest, moved, true);
  ASSERT_TRUE(fwd);
  EXPECT_NEAR(fwd->scale, s.scale, 1e-6);
  EXPECT_LE((fwd->rotation - s.rotation).norm(), 1e-6);
  EXPECT_LE((fwd->translation - s.translation).norm(), 1e-6);
  // inverse() undoes the similarity.
  for (const auto& p : rest) EXPECT_LE((s.inverse().apply(s.apply(p)) - p).norm(), 1e-9);
  // Rigid fit: scale stays 1.
  const auto rigid = fit_similarity(rest, moved, false);
  ASSERT_TRUE(rigid);
  EXPECT_EQ(rigid->scale, 1.0);
}

TEST(Umeyama, DegenerateInputsAreRefused) {
  std::vector<Vec3d> line = {Vec3d(0, 0, 0), Vec3d(1, 1, 1), Vec3d(2, 2, 2), Vec3d(3, 3, 3)};
  EXPECT_FALSE(fit_similarity(line, line, true));
  std::vector<Vec3d> two = {Vec3d(0, 0, 0), Vec3d(1, 0, 0)};
  EXPECT_FALSE(fit_similarity(two, two, true));
}

TEST(Units, KnownUnitsConvertToMetres) {
  EXPECT_DOUBLE_EQ(*meters_per_unit("mm"), 0.001);
  EXPECT_DOUBLE_EQ(*meters_per_unit("MM  "), 0.001);
  EXPECT_DOUBLE_EQ(*meters_per_unit(std::string("mm\0\0", 4)), 0.001);
  EXPECT_DOUBLE_EQ(*meters_per_unit("cm"), 0.01);
  EXPECT_DOUBLE_EQ(*meters_per_unit("m"), 1.0);
  EXPECT_DOUBLE_EQ(*meters_per_unit("mete"), 1.0);
  EXPECT_DOUBLE_EQ(*meters_per_unit("in"), 0.0254);
  EXPECT_FALSE(meters_per_unit(""));
  EXPECT_FALSE(meters_per_unit("furlong"));
}

TEST(Units, RetargeterConvertsMillimetresToMetres) {
  const auto pts = body_points(1);
  std::vector<std::string> labels;
  for (std::size_t i = 0; i < pts.size(); ++i) labels.push_back("m" + std::to_string(i));
  FunctionStream s(labels, 5, 100, "mm", [&](std::int64_t k, MarkerFrame& f) {
    for (std::size_t i = 0; i < pts.size(); ++i) f.positions[i] = (1000.0 * (pts[i] + Vec3d(0.01 * k, 0, 0))).cast<float>();
  });
  RetargetOptions o;
  o.align = false;
  o.up_axis = SignedAxis{1, 1};
  Retargeter r(s, {{"m0", Vec3f::Zero()}, {"m5", Vec3f::Zero()}}, o);
  EXPECT_DOUBLE_EQ(r.unit_scale(), 0.001);
  RetargetFrame f;
  r.read(3, f);
  EXPECT_LE((f.targets[1].cast<double>() - (pts[5] + Vec3d(0.03, 0, 0))).norm(), 1e-6);
}

TEST(UpAxis, DetectsZUpOnAWalkAlongX) {
  // A Z-up body walking 20 m along X: the clip's largest extent is X, each frame's is Z.
  const auto pts = body_points(2);
  std::vector<std::string> labels(pts.size(), "m");
  FunctionStream s(labels, 400, 100, "m", [&](std::int64_t k, MarkerFrame& f) {
    for (std::size_t i = 0; i < pts.size(); ++i) {
      f.positions[i] = (pts[i] + Vec3d(0.05 * k, 0.1 * std::sin(0.05 * k), 0)).cast<float>();
      f.valid[i] = (k + static_cast<std::int64_t>(i)) % 7 != 0;
    }
  });
  EXPECT_EQ(detect_up_axis(s), (SignedAxis{2, 1}));
  // Upside down (-Z up) and Y up are told apart too.
  FunctionStream flipped(labels, 50, 100, "m", [&](std::int64_t k, MarkerFrame& f) {
    for (std::size_t i = 0; i < pts.size(); ++i) f.positions[i] = Vec3f(pts[i].x() + 0.05f * k, pts[i].y(), -pts[i].z());
  });
  EXPECT_EQ(detect_up_axis(flipped), (SignedAxis{2, -1}));
  const auto ypts = body_points(1);
  FunctionStream yup(labels, 50, 100, "m", [&](std::int64_t, MarkerFrame& f) {
    for (std::size_t i = 0; i < ypts.size(); ++i) f.positions[i] = ypts[i].cast<float>();
  });
  EXPECT_EQ(detect_up_axis(yup), (SignedAxis{1, 1}));
  EXPECT_EQ(parse_axis("-z"), (SignedAxis{2, -1}));
  EXPECT_EQ(parse_axis("Y"), (SignedAxis{1, 1}));
  EXPECT_FALSE(parse_axis("w"));
}

TEST(GapFill, ShortGapInterpolatedLongGapLeftInvalid) {
  // Marker 0 moves linearly; invalid in frames 10..13 (4 frames) and 30..59 (30 frames).
  FunctionStream s({"a", "b"}, 100, 100, "m", [](std::int64_t k, MarkerFrame& f) {
    f.positions[0] = Vec3f(static_cast<float>(k), 2.0f * static_cast<float>(k), 1.0f);
    f.positions[1] = Vec3f(0, 0, 0);
    f.valid[0] = !((k >= 10 && k <= 13) || (k >= 30 && k < 60));
  });
  GapFiller g(s, 5);
  MarkerFrame f;
  std::vector<std::uint8_t> filled;
  for (std::int64_t k = 0; k < 100; ++k) {
    g.read(k, f, &filled);
    if (k >= 10 && k <= 13) {
      ASSERT_TRUE(f.valid[0]) << k;
      ASSERT_TRUE(filled[0]);
      EXPECT_LE((f.positions[0] - Vec3f(k, 2.0f * k, 1)).norm(), 1e-4) << k;
    } else if (k >= 30 && k < 60) {
      EXPECT_FALSE(f.valid[0]) << k;
      EXPECT_FALSE(filled[0]);
    } else {
      EXPECT_TRUE(f.valid[0]);
      EXPECT_FALSE(filled[0]);
    }
    EXPECT_TRUE(f.valid[1]);
  }
  // Sequential reading reads each frame about once (window cache), not once per look-up.
  EXPECT_LT(s.reads, 140);
  // A gap at the clip's start has no left neighbour: stays invalid.
  FunctionStream start({"a"}, 20, 100, "m", [](std::int64_t k, MarkerFrame& f) { f.valid[0] = k >= 2; });
  GapFiller g2(start, 5);
  g2.read(0, f);
  EXPECT_FALSE(f.valid[0]);
}

// Labels m0, m1, ... bound to the rest points themselves.
std::pair<std::vector<std::string>, std::vector<MarkerAnchor>> bind_on_rest(const std::vector<Vec3d>& rest) {
  std::pair<std::vector<std::string>, std::vector<MarkerAnchor>> out;
  for (std::size_t i = 0; i < rest.size(); ++i) {
    out.first.push_back("m" + std::to_string(i));
    out.second.push_back({out.first.back(), rest[i].cast<float>()});
  }
  return out;
}

TEST(Retargeter, AlignsFirstFullyValidFrameOntoRestVertices) {
  // Rest vertices (model, metres, Y up); the capture is the same body in mm, Z up, moved by a
  // similarity and walking; marker 3 is invalid for the first 5 frames.
  const auto rest = body_points(1);
  const Similarity s = known_similarity();
  const auto [labels, bind] = bind_on_rest(rest);
  const Mat3d y_to_z = Eigen::AngleAxisd(M_PI / 2, Vec3d::UnitX()).toRotationMatrix();  // +Y -> +Z
  FunctionStream cap(labels, 50, 100, "mm", [&](std::int64_t k, MarkerFrame& f) {
    for (std::size_t i = 0; i < rest.size(); ++i) {
      const Vec3d model = rest[i] + Vec3d(0.02 * k, 0, 0);
      f.positions[i] = (1000.0 * (y_to_z * (s.scale * (s.rotation * model)))).cast<float>();
      f.valid[i] = !(i == 3 && k < 5);
    }
  });
  Retargeter r(cap, bind);
  EXPECT_EQ(r.alignment_frame(), 5);
  RetargetFrame f;
  r.read(5, f);
  // The aligned frame lands on the rest vertices...
  for (std::size_t i = 0; i < rest.size(); ++i) EXPECT_LE((f.targets[i].cast<double>() - rest[i]).norm(), 1e-4);
  // ...and the motion after it is carried over in model space (metres, Y up).
  r.read(25, f);
  for (std::size_t i = 0; i < rest.size(); ++i) EXPECT_LE((f.targets[i].cast<double>() - (rest[i] + Vec3d(0.4, 0, 0))).norm(), 1e-4);
  // Marker 3 at frame 0 lies at the clip's start: no left neighbour, stays invalid.
  r.read(0, f);
  EXPECT_FALSE(f.valid[3]);
  EXPECT_THROW(Retargeter(cap, {{"nope", Vec3f::Zero()}}), InputError);
}

TEST(Retargeter, AlignsTheGivenFrameOntoRestVertices) {
  // The body stands in the mesh's pose only from frame 20 on (the frame `boneless map --scan`
  // fitted); before it, one marker is 0.3 units off. Aligned on frame 20, that frame lands on the
  // rest vertices; aligned on the default (frame 0), it does not. A frame outside the clip is an
  // error, and a given frame is used even when it has invalid markers.
  const auto rest = body_points(1);
  const auto [labels, bind] = bind_on_rest(rest);
  FunctionStream cap(labels, 30, 100, "m", [&](std::int64_t k, MarkerFrame& f) {
    for (std::size_t i = 0; i < rest.size(); ++i) {
      const Vec3d off = (i == 2 && k < 20) ? Vec3d(0.3, 0.0, 0.0) : Vec3d::Zero();
      f.positions[i] = (rest[i] + off).cast<float>();
      f.valid[i] = !(i == 5 && k == 25);
    }
  });
  auto worst_at_20 = [&](const RetargetOptions& o) {
    Retargeter r(cap, bind, o);
    RetargetFrame f;
    r.read(20, f);
    double worst = 0;
    for (std::size_t i = 0; i < rest.size(); ++i) worst = std::max(worst, (f.targets[i].cast<double>() - rest[i]).norm());
    return std::pair{worst, r.alignment_frame()};
  };
  RetargetOptions o;
  o.up_axis = SignedAxis{1, 1};
  EXPECT_EQ(worst_at_20(o).second, 0);
  EXPECT_GT(worst_at_20(o).first, 1e-3);
  o.align_frame = 20;
  EXPECT_EQ(worst_at_20(o).second, 20);
  EXPECT_LT(worst_at_20(o).first, 1e-5);
  o.align_frame = 25;
  EXPECT_EQ(worst_at_20(o).second, 25);
  o.align_frame = 30;
  EXPECT_THROW(Retargeter(cap, bind, o), InputError);
  o.align_frame = -1;
  EXPECT_THROW(Retargeter(cap, bind, o), InputError);
}

TEST(Retargeter, TrimmedAlignmentIgnoresMarkersFarFromTheirVertex) {
  // 20 markers of one body in metres, Y up; 6 of them bound to vertices 0.3 units away (a limb
  // the map put on another part). Fitted on all, the similarity is pulled off; fitted on the
  // closest 60 %, the 14 good markers land on their vertices.
  const auto rest = body_points(1);
  std::vector<std::string> labels;
  std::vector<MarkerAnchor> bind;
  for (std::size_t i = 0; i < rest.size(); ++i) {
    labels.push_back("m" + std::to_string(i));
    Vec3d off = Vec3d::Zero();
    if (i % 3 == 1) off = Vec3d(0.3, -0.2, 0.1) * (i % 2 ? 1.0 : -1.0);
    bind.push_back({labels.back(), (rest[i] + off).cast<float>()});
  }
  const Similarity s = known_similarity();
  FunctionStream cap(labels, 3, 100, "m", [&](std::int64_t, MarkerFrame& f) {
    for (std::size_t i = 0; i < rest.size(); ++i) f.positions[i] = s.inverse().apply(rest[i]).cast<float>();
  });
  auto worst_good = [&](const RetargetOptions& o) {
    Retargeter r(cap, bind, o);
    RetargetFrame f;
    r.read(0, f);
    double worst = 0;
    for (std::size_t i = 0; i < rest.size(); ++i)
      if (i % 3 != 1) worst = std::max(worst, (f.targets[i].cast<double>() - rest[i]).norm());
    return worst;
  };
  RetargetOptions all, trimmed;
  all.up_axis = trimmed.up_axis = SignedAxis{1, 1};
  trimmed.align_keep = 0.6;
  EXPECT_GT(worst_good(all), 0.02);
  EXPECT_LT(worst_good(trimmed), 1e-4);
}

}  // namespace
}  // namespace boneless::mocap
