// Retargeting: Umeyama recovers a known similarity, unit conversion, up-axis detection,
// gap filling (short gaps interpolated, long ones left invalid), the whole chain; motion transfer
// onto the character's proportions (mocap_io/motion_transfer.h).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdio>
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

// A torso and a two-bone arm. The character's arm bones are 0.30 and 0.25 long; the subject's
// 1.4 times longer (another person's proportions). The subject swings the arm at the shoulder,
// bends the elbow and twists the forearm; frame 0 is the rest pose of both.
struct Arm {
  std::vector<Vec3d> character, subject_rest;
  std::vector<int> segment;  // 0 torso, 1 upper arm, 2 forearm
  static constexpr std::int64_t kFrames = 80;
  Arm() {
    for (int i = 0; i < 6; ++i) {  // torso markers
      const Vec3d p(i % 2 ? 0.12 : -0.12, 1.0 + 0.1 * (i / 2), i % 3 == 0 ? 0.08 : -0.06);
      character.push_back(p), subject_rest.push_back(p), segment.push_back(0);
    }
    const Vec3d shoulder(0.2, 1.3, 0.0);
    const Vec3d radial[3] = {Vec3d(0, 0.04, 0), Vec3d(0, 0, 0.04), Vec3d(0, -0.03, -0.02)};
    for (int bone = 1; bone <= 2; ++bone)
      for (int m = 0; m < 3; ++m) {
        const double t = 0.2 + 0.3 * m;
        const double upper = bone == 1 ? t : 1.0, fore = bone == 1 ? 0.0 : t;
        character.push_back(shoulder + Vec3d(0.30 * upper + 0.25 * fore, 0, 0) + radial[m]);
        subject_rest.push_back(shoulder + 1.4 * Vec3d(0.30 * upper + 0.25 * fore, 0, 0) + radial[m]);
        segment.push_back(bone);
      }
  }
  // The shoulder's rotation at frame k, and the elbow's relative to the upper arm.
  static Mat3d shoulder_rotation(std::int64_t k) {
    return Eigen::AngleAxisd(0.9 * std::sin(0.08 * double(k)), Vec3d::UnitZ()).toRotationMatrix();
  }
  static Mat3d elbow_rotation(std::int64_t k) {
    return Eigen::AngleAxisd(1.3 * double(k) / kFrames, Vec3d(0, 0.3, 1).normalized()) *
           Eigen::AngleAxisd(0.6 * std::sin(0.05 * double(k)), Vec3d::UnitX()).toRotationMatrix();
  }
  // The subject at frame k (a rigid motion `whole` applied after the arm's pose).
  std::vector<Vec3d> subject(std::int64_t k, const Eigen::Isometry3d& whole = Eigen::Isometry3d::Identity(),
                             double proportion = 1.4) const {
    const Vec3d shoulder(0.2, 1.3, 0.0), elbow_rest = shoulder + Vec3d(proportion * 0.30, 0, 0);
    const Mat3d ra = shoulder_rotation(k), rb = elbow_rotation(k);
    const Vec3d elbow = shoulder + ra * (elbow_rest - shoulder);
    std::vector<Vec3d> out;
    for (std::size_t i = 0; i < character.size(); ++i) {
      const Vec3d r = proportion == 1.4 ? subject_rest[i] : character[i];
      Vec3d p = r;
      if (segment[i] == 1) p = shoulder + ra * (r - shoulder);
      if (segment[i] == 2) p = elbow + ra * rb * (r - elbow_rest);
      out.push_back(whole * p);
    }
    return out;
  }
};

MarkerSample sample_of(const std::vector<Vec3d>& p, const std::vector<std::uint8_t>& valid = {}) {
  MarkerSample s;
  for (const Vec3d& v : p) s.positions.push_back(v.cast<float>());
  s.valid = valid.empty() ? std::vector<std::uint8_t>(p.size(), 1) : valid;
  return s;
}

// Largest relative change of a same-bone marker distance from the character's rest.
double worst_bone_length_error(const Arm& arm, std::span<const Vec3f> q) {
  double worst = 0;
  for (std::size_t i = 0; i < q.size(); ++i)
    for (std::size_t j = i + 1; j < q.size(); ++j)
      if (arm.segment[i] == arm.segment[j]) {
        const double r = (arm.character[i] - arm.character[j]).norm();
        worst = std::max(worst, std::abs((q[i] - q[j]).cast<double>().norm() - r) / r);
      }
  return worst;
}

// Angle between the forearm's direction (first to last marker) in q and the character's forearm
// turned by the subject's shoulder and elbow rotations at frame k.
double forearm_angle(const Arm& arm, std::span<const Vec3f> q, std::int64_t k) {
  const Vec3d a = (q[11] - q[9]).cast<double>().normalized();
  const Vec3d b = (Arm::shoulder_rotation(k) * Arm::elbow_rotation(k) * (arm.character[11] - arm.character[9])).normalized();
  return std::acos(std::clamp(a.dot(b), -1.0, 1.0));
}

TEST(MotionTransfer, CarriesTheSubjectsMotionWithTheCharactersBoneLengths) {
  const Arm arm;
  std::vector<MarkerSample> samples;
  for (std::int64_t k = 0; k < Arm::kFrames; k += 4) samples.push_back(sample_of(arm.subject(k)));
  std::vector<Vec3f> rest;
  for (const Vec3d& r : arm.character) rest.push_back(r.cast<float>());
  MotionTransfer transfer(rest, sample_of(arm.subject(0)), samples);
  // The calibrated neighbours of an arm marker are on its own bone first (they moved rigidly).
  for (std::size_t i = 6; i < 12; ++i) {
    EXPECT_EQ(arm.segment[transfer.neighbours(i)[0]], arm.segment[i]) << i;
    EXPECT_EQ(arm.segment[transfer.neighbours(i)[1]], arm.segment[i]) << i;
  }
  double worst_raw = 0, worst = 0, worst_angle = 0, worst_raw_angle = 0, worst_rest = 0;
  for (std::int64_t k = 0; k < Arm::kFrames; ++k) {
    const std::vector<Vec3d> subject = arm.subject(k);
    std::vector<Vec3f> q;
    for (const Vec3d& p : subject) q.push_back(p.cast<float>());
    worst_raw = std::max(worst_raw, worst_bone_length_error(arm, q));
    worst_raw_angle = std::max(worst_raw_angle, forearm_angle(arm, q, k));
    ASSERT_TRUE(transfer.apply(q, std::vector<std::uint8_t>(q.size(), 1)));
    worst = std::max(worst, worst_bone_length_error(arm, q));
    worst_angle = std::max(worst_angle, forearm_angle(arm, q, k));
    if (k == 0) {
      // In the calibration frame the targets are the rest anchors, up to a translation (the
      // subject's longer arm moves the markers' mean; the Retargeter's alignment centres it).
      const Vec3d shift = q[0].cast<double>() - arm.character[0];
      for (std::size_t i = 0; i < q.size(); ++i)
        worst_rest = std::max(worst_rest, (q[i].cast<double>() - arm.character[i] - shift).norm());
    }
  }
  std::printf("[ motion transfer ] bone length error raw %.3f, transferred %.4f; forearm direction off by %.3f rad "
              "(raw markers %.3f)\n", worst_raw, worst, worst_angle, worst_raw_angle);
  // Raw, the subject's bones are 40 % too long for the character; transferred, they keep the
  // character's length (the joint's bending is shared with the pairs across it: 2.5 % measured)
  // while the forearm points where the subject's does (0.12 rad measured: the same sharing).
  EXPECT_GT(worst_raw, 0.3);
  EXPECT_LT(worst, 0.04);
  EXPECT_LT(worst_angle, 0.2);
  EXPECT_LT(worst_rest, 1e-2);  // the weak pull toward the subject's longer arm: 0.005 measured
}

TEST(MotionTransfer, ARigidMotionOfTheSameProportionsIsKeptAndInvalidMarkersStayFinite) {
  const Arm arm;
  std::vector<MarkerSample> samples;
  for (std::int64_t k = 0; k < Arm::kFrames; k += 4) samples.push_back(sample_of(arm.subject(k, Eigen::Isometry3d::Identity(), 1.0)));
  std::vector<Vec3f> rest;
  for (const Vec3d& r : arm.character) rest.push_back(r.cast<float>());
  MotionTransfer transfer(rest, sample_of(arm.subject(0, Eigen::Isometry3d::Identity(), 1.0)), samples);
  for (const double angle : {0.0, 1.1, 2.9}) {
    const Eigen::Isometry3d whole = Eigen::Translation3d(0.5, -0.2, angle) * Eigen::AngleAxisd(angle, Vec3d(1, 2, 3).normalized());
    const std::vector<Vec3d> subject = arm.subject(0, whole, 1.0);
    std::vector<Vec3f> q;
    for (const Vec3d& p : subject) q.push_back(p.cast<float>());
    ASSERT_TRUE(transfer.apply(q, std::vector<std::uint8_t>(q.size(), 1)));
    // A rigid motion of the character's own proportions is reachable and kept.
    for (std::size_t i = 0; i < q.size(); ++i) EXPECT_LE((q[i].cast<double>() - subject[i]).norm(), 1e-4) << angle << " " << i;
    // A forearm marker lost (and its position garbage): the others still follow, all finite.
    std::vector<std::uint8_t> valid(q.size(), 1);
    valid[10] = 0;
    for (std::size_t i = 0; i < q.size(); ++i) q[i] = subject[i].cast<float>();
    q[10] = Vec3f(1e6f, -1e6f, 3e5f);
    ASSERT_TRUE(transfer.apply(q, valid));
    for (std::size_t i = 0; i < q.size(); ++i) {
      ASSERT_TRUE(q[i].allFinite());
      EXPECT_LE((q[i].cast<double>() - subject[i]).norm(), 1e-4) << angle << " " << i;
    }
  }
  // Too few valid markers: the targets are left alone.
  std::vector<Vec3f> q(rest.size(), Vec3f(7, 7, 7));
  std::vector<std::uint8_t> valid(rest.size(), 0);
  valid[0] = valid[1] = 1;
  EXPECT_FALSE(transfer.apply(q, valid));
  EXPECT_EQ(q[5], Vec3f(7, 7, 7));
}

TEST(Retargeter, TransferMotionGivesTargetsTheCharactersProportions) {
  // The arm through the whole chain (mm, Z up): aligned positions keep the subject's bone
  // lengths, transferred ones the character's.
  const Arm arm;
  std::vector<std::string> labels;
  std::vector<MarkerAnchor> bind;
  for (std::size_t i = 0; i < arm.character.size(); ++i) {
    labels.push_back("m" + std::to_string(i));
    bind.push_back({labels.back(), arm.character[i].cast<float>()});
  }
  const Mat3d y_to_z = Eigen::AngleAxisd(M_PI / 2, Vec3d::UnitX()).toRotationMatrix();
  FunctionStream cap(labels, Arm::kFrames, 100, "mm", [&](std::int64_t k, MarkerFrame& f) {
    const std::vector<Vec3d> s = arm.subject(k);
    for (std::size_t i = 0; i < s.size(); ++i) f.positions[i] = (1000.0 * (y_to_z * s[i])).cast<float>();
  });
  RetargetOptions o;
  o.up_axis = SignedAxis{2, 1};
  o.align_frame = 0;
  Retargeter raw(cap, bind, o);
  EXPECT_EQ(raw.motion_transfer(), nullptr);
  o.transfer_motion = true;
  Retargeter moved(cap, bind, o);
  ASSERT_NE(moved.motion_transfer(), nullptr);
  double worst_raw = 0, worst = 0;
  RetargetFrame f;
  for (std::int64_t k = 0; k < Arm::kFrames; k += 7) {
    raw.read(k, f);
    worst_raw = std::max(worst_raw, worst_bone_length_error(arm, f.targets));
    moved.read(k, f);
    worst = std::max(worst, worst_bone_length_error(arm, f.targets));
  }
  EXPECT_GT(worst_raw, 0.15);
  EXPECT_LT(worst, 0.04);
}

}  // namespace
}  // namespace boneless::mocap
