// BVH reader and forward kinematics on generated files: a matrix of channel layouts x rotation
// orders checked against an independent evaluator, syntax variants, and malformed files.
#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>

#include "bvh_reference.h"
#include "core/error.h"
#include "mocap_io/bvh_kinematics.h"
#include "mocap_io/bvh_reader.h"
#include "mocap_io/bvh_stream.h"
#include "mocap_io/retarget.h"
#include "test_util.h"

namespace boneless::mocap {
namespace {

const char* kOrders[6] = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};

std::string rot(char a) { return std::string(1, a) + "rotation"; }
std::string pos(char a) { return std::string(1, a) + "position"; }

// Channel list of a joint: layout 0 position first, 1 rotation first, 2 interleaved,
// 3 rotation only (no position channels).
std::string channels(int layout, const char* order, bool with_pos) {
  std::vector<std::string> c;
  const std::string r[3] = {rot(order[0]), rot(order[1]), rot(order[2])};
  const std::string p[3] = {pos('X'), pos('Y'), pos('Z')};
  if (!with_pos || layout == 3) c = {r[0], r[1], r[2]};
  else if (layout == 0) c = {p[0], p[1], p[2], r[0], r[1], r[2]};
  else if (layout == 1) c = {r[0], r[1], r[2], p[0], p[1], p[2]};
  else c = {r[0], p[0], r[1], p[1], r[2], p[2]};
  std::string s = "CHANNELS " + std::to_string(c.size());
  for (const auto& x : c) s += " " + x;
  return s;
}

// Root (non-zero OFFSET), a chain of two, a branch with position channels, End Sites.
std::string generated_bvh(int layout, int order, int frames, std::uint32_t seed, const std::string& eol = "\n") {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(-180, 180), off(-5, 5);
  std::ostringstream o;
  o.precision(10);
  int ch = 0;
  auto joint = [&](int j, bool with_pos) {
    const std::string c = channels(layout, kOrders[(order + j) % 6], with_pos);
    ch += (with_pos && layout != 3) ? 6 : 3;
    return c;
  };
  o << "HIERARCHY" << eol << "ROOT Hips" << eol << "{" << eol << "  OFFSET 1.5 -2 3.25" << eol << "  " << joint(0, true) << eol;
  o << "  JOINT Spine" << eol << "  {" << eol << "    OFFSET 0 " << off(rng) << " 1" << eol << "    " << joint(1, false) << eol;
  o << "    JOINT Neck" << eol << "    {" << eol << "      OFFSET " << off(rng) << " 4 0" << eol << "      " << joint(2, false) << eol;
  o << "      End Site" << eol << "      {" << eol << "        OFFSET 0 2 0.5" << eol << "      }" << eol << "    }" << eol << "  }" << eol;
  o << "  JOINT Left Up Leg" << eol << "  {" << eol << "    OFFSET 2 -1 0" << eol << "    " << joint(3, true) << eol;
  o << "    End Site" << eol << "    {" << eol << "      OFFSET 0 -5 0" << eol << "    }" << eol << "  }" << eol << "}" << eol;
  o << "MOTION" << eol << "Frames: " << frames << eol << "Frame Time: 0.0333333" << eol;
  for (int f = 0; f < frames; ++f) {
    for (int c = 0; c < ch; ++c) o << (c ? " " : "") << (f == 0 ? 0.0 : angle(rng));
    o << eol;
  }
  return o.str();
}

std::vector<std::uint8_t> bytes_of(const std::string& s) { return {s.begin(), s.end()}; }

void expect_matches_reference(BvhReader& r, const std::string& text, double tol) {
  const reference::Clip ref = reference::parse(text);
  ASSERT_EQ(ref.joints.size(), r.info().joints.size());
  ASSERT_EQ(static_cast<std::int64_t>(ref.rows.size()), r.info().frames);
  std::vector<double> values;
  std::vector<Vec3d> world;
  for (std::int64_t k = 0; k < r.info().frames; ++k) {
    r.read_channels(k, values);
    joint_world_positions(r.info(), values, world);
    const auto expect = reference::world_positions(ref, static_cast<std::size_t>(k));
    for (std::size_t j = 0; j < world.size(); ++j)
      ASSERT_LE((world[j] - expect[j]).norm(), tol) << "frame " << k << " joint " << j;
  }
}

TEST(BvhKinematics, ChannelLayoutTimesRotationOrderMatrix) {
  for (int layout = 0; layout < 4; ++layout)
    for (int order = 0; order < 6; ++order) {
      SCOPED_TRACE("layout " + std::to_string(layout) + " order " + kOrders[order]);
      const std::string text = generated_bvh(layout, order, 25, static_cast<std::uint32_t>(layout * 10 + order));
      BvhReader r(memory_source(bytes_of(text)));
      ASSERT_EQ(r.info().joint_indices().size(), 4u);
      ASSERT_EQ(r.info().joints.size(), 6u);
      EXPECT_EQ(r.info().joints[4].name, "Left Up Leg");
      EXPECT_EQ(r.info().joints[4].channels.size(), layout == 3 ? 3u : 6u);
      expect_matches_reference(r, text, 1e-9);
    }
}

TEST(BvhKinematics, RestPoseIsTheSumOfOffsets) {
  const std::string text = generated_bvh(0, 0, 3, 1);
  BvhReader r(memory_source(bytes_of(text)));
  const auto rest = rest_pose(r.info());
  // Frame 0 is all zeros: every joint at the sum of its chain's offsets (root OFFSET included).
  EXPECT_LE((rest[0].translation() - Vec3d(1.5, -2, 3.25)).norm(), 1e-12);
  const Vec3d leg = rest[0].translation() + r.info().joints[4].offset;
  EXPECT_LE((rest[4].translation() - leg).norm(), 1e-12);
  std::vector<double> values;
  std::vector<Vec3d> world;
  r.read_channels(0, values);
  joint_world_positions(r.info(), values, world);
  for (std::size_t j = 0; j < world.size(); ++j) EXPECT_LE((world[j] - rest[j].translation()).norm(), 1e-12);
}

TEST(BvhKinematics, SingleAxisRotationsAreRightHanded) {
  // A 90 degree Z rotation of the root turns the child offset (1, 0, 0) into (0, 1, 0).
  const std::string text =
      "HIERARCHY\nROOT R\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\nJOINT C\n{\nOFFSET 1 0 0\nCHANNELS 3 Zrotation Xrotation "
      "Yrotation\nEnd Site\n{\nOFFSET 1 0 0\n}\n}\n}\nMOTION\nFrames: 1\nFrame Time: 0.01\n90 0 0 0 0 0\n";
  BvhReader r(memory_source(bytes_of(text)));
  std::vector<double> v;
  std::vector<Vec3d> w;
  r.read_channels(0, v);
  joint_world_positions(r.info(), v, w);
  EXPECT_LE((w[1] - Vec3d(0, 1, 0)).norm(), 1e-12);
  EXPECT_LE((w[2] - Vec3d(0, 2, 0)).norm(), 1e-12);
}

TEST(BvhReader, SyntaxVariants) {
  // CRLF, tabs, scientific notation, '+' signs, names with spaces and ':', '{' on the name line,
  // a header frame count that disagrees with the rows, a trailing row without line end.
  const std::string text =
      "HIERARCHY\r\nROOT\tmixamorig:Hips {\r\n\tOFFSET 0 1e1 -2.5E-1\r\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation "
      "Yrotation\r\n\tJOINT Left Arm:1\r\n\t{\r\n\t\tOFFSET +1 0 0\r\n\t\tCHANNELS 3 Zrotation Yrotation Xrotation\r\n\t\tEnd Site\r\n\t\t{\r\n\t\t\tOFFSET 1 0 "
      "0\r\n\t\t}\r\n\t}\r\n}\r\nMOTION\r\nFrames: 5\r\nFrame Time:\t8.3333e-3\r\n1 2 3 10 20 30 1e0 -2.5e+1 3\r\n\r\n4 5 6 0 0 0 0 0 0";
  BvhReader r(memory_source(bytes_of(text)));
  const BvhInfo& I = r.info();
  ASSERT_EQ(I.joints.size(), 3u);
  EXPECT_EQ(I.joints[0].name, "mixamorig:Hips");
  EXPECT_EQ(I.joints[1].name, "Left Arm:1");
  EXPECT_EQ(I.joints[1].parent, 0);
  EXPECT_TRUE(I.joints[2].end_site);
  EXPECT_EQ(I.joints[0].offset, Vec3d(0, 10, -0.25));
  EXPECT_EQ(I.stated_frames, 5);
  EXPECT_EQ(I.frames, 2);
  EXPECT_FALSE(I.warnings.empty());
  EXPECT_NEAR(I.frame_time, 8.3333e-3, 1e-12);
  std::vector<double> v;
  r.read_channels(0, v);
  EXPECT_EQ(v[7], -25.0);
  r.read_channels(1, v);
  EXPECT_EQ(v[0], 4.0);
  EXPECT_EQ(r.line_of(1), 20);
  expect_matches_reference(r, text, 1e-9);
}

TEST(BvhReader, MalformedFilesFailNamingTheLine) {
  const std::string head = "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 3 Xrotation Yrotation Zrotation\n}\nMOTION\n";
  const std::pair<std::string, std::string> cases[] = {
      {"", "line"},
      {"HIERARCHY\n", "line"},
      {"HIERARCHY\nJOINT A\n{\n}\nMOTION\n", "line 2"},
      {"HIERARCHY\nROOT A\n{\nOFFSET 0 0\n}\n", "line 5"},
      {"HIERARCHY\nROOT A\n{\nCHANNELS 2 Xrotation Wrotation\n}\n", "line 4"},
      {"HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\n", "line"},
      {"HIERARCHY\nROOT A\n{\n}\n}\nMOTION\n", "line 5"},
      {head + "Frames: x\nFrame Time: 0.1\n", "line 8"},
      {head + "Frames: 2\nFrame Time: 0.1\n1 2 3\n1 2\n3 4 5\n", "line 11"},
      {head + "Frames: 2\nFrame Time: 0.1\n1 2 3 4\n1 2 3\n", "line 10"},
      {head + "Frames: 1\n", "line"},
  };
  for (const auto& [text, where] : cases) {
    SCOPED_TRACE(text);
    try {
      BvhReader r(memory_source(bytes_of(text), "gen.bvh"));
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "gen.bvh");
      EXPECT_NE(std::string(e.what()).find(where), std::string::npos) << e.what();
    }
  }
  // A non-number in a row is found when the row is read, naming line and frame.
  BvhReader r(memory_source(bytes_of(head + "Frames: 2\nFrame Time: 0.1\n1 2 3\n1 nan? 3\n"), "gen.bvh"));
  std::vector<double> v;
  r.read_channels(0, v);
  try {
    r.read_channels(1, v);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 11, frame 1"), std::string::npos) << e.what();
  }
}

TEST(BvhStream, SkinPointAtAFrameRidesItsJoint) {
  const std::string text = generated_bvh(0, 2, 12, 5);
  test_util::TempDir dir;
  {
    std::ofstream(dir / "g.bvh", std::ios::binary) << text;
  }
  BvhMarkerStream s(dir / "g.bvh");
  ASSERT_TRUE(s.has_joint("Neck"));
  EXPECT_FALSE(s.has_joint("Nope"));
  const Vec3d p(2.5, -1, 7);
  s.add_skin_point_at_frame("Neck", p, 3, "chin");
  EXPECT_THROW(s.add_skin_point_at_frame("Neck", p, 12, "late"), InputError);
  const std::size_t neck = 2, chin = 4;
  ASSERT_EQ(s.labels()[chin], "chin");
  EXPECT_LE((s.read(3).positions[chin].cast<double>() - p).norm(), 1e-4);
  const double reach = (p - s.read(3).positions[neck].cast<double>()).norm();
  for (std::int64_t k = 0; k < s.frame_count(); ++k) {
    const MarkerFrame f = s.read(k);
    EXPECT_NEAR((f.positions[chin] - f.positions[neck]).norm(), reach, 1e-4) << "frame " << k;
  }
}

TEST(BvhStream, BindToSkinPutsWellMappedJointsOnTheirVertices) {
  // Three joints mapped onto vertices 0.1 units from them, one (the leg) 3 units off, as a
  // T-posed arm mapped onto an A-posed mesh would be.
  const std::string text = generated_bvh(0, 1, 10, 9);
  test_util::TempDir dir;
  {
    std::ofstream(dir / "g.bvh", std::ios::binary) << text;
  }
  BvhMarkerStream s(dir / "g.bvh");
  const MarkerFrame rest_pose = s.read(0);
  const std::vector<std::string> joints = {"Hips", "Spine", "Neck", "Left Up Leg"};
  std::vector<MarkerAnchor> bind;
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const Vec3f off = j == 3 ? Vec3f(3, 0, 0) : Vec3f(0.1f, -0.05f * float(j), 0.05f);
    bind.push_back({joints[j], rest_pose.positions[j] + off});
  }
  RetargetOptions o;
  o.up_axis = SignedAxis{1, 1};
  o.unit_scale = 1.0;
  o.align_keep = 0.75;
  const std::vector<MarkerAnchor> skin = bind_to_skin(s, bind, o);
  ASSERT_EQ(skin.size(), 4u);
  for (std::size_t j = 0; j < 3; ++j) EXPECT_EQ(skin[j].label, joints[j] + "@skin");
  EXPECT_EQ(skin[3].label, "Left Up Leg");  // too far: stays on the joint
  Retargeter r(s, skin, o);
  RetargetFrame f;
  r.read(0, f);
  std::vector<double> reach(3);
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_LE((f.targets[j] - bind[j].rest).norm(), 1e-4) << joints[j];
    reach[j] = (f.targets[j].cast<double>() - r.transform().apply(rest_pose.positions[j].cast<double>())).norm();
    EXPECT_GT(reach[j], 0.01) << joints[j] << ": the target is the skin vertex, not the joint";
  }
  // Later frames: each skin point keeps its distance to its joint (it rides on it).
  for (std::int64_t k = 1; k < s.frame_count(); ++k) {
    r.read(k, f);
    const MarkerFrame raw = s.read(k);
    for (std::size_t j = 0; j < 3; ++j) {
      const double d = (f.targets[j].cast<double>() - r.transform().apply(raw.positions[j].cast<double>())).norm();
      EXPECT_NEAR(d, reach[j], 1e-4) << joints[j] << " frame " << k;
    }
  }
}

TEST(BvhStream, JointsAndSkinPoints) {
  const std::string text = generated_bvh(0, 4, 10, 7);
  test_util::TempDir dir;
  {
    std::ofstream(dir / "g.bvh", std::ios::binary) << text;
  }
  BvhMarkerStream s(dir / "g.bvh");
  EXPECT_EQ(s.marker_count(), 4u);
  EXPECT_NEAR(s.rate(), 30.0, 1e-3);
  EXPECT_EQ(s.units(), "");
  // A skin point attached at the Neck's End Site offset follows the End Site exactly.
  s.add_skin_point("Neck", Vec3d(0, 2, 0.5), "head_top");
  // One given at rest in world coordinates: at frame 0 (all zero) it is where it was put.
  s.add_skin_point_at_rest("Left Up Leg", Vec3d(3, 0, 4), "thigh");
  EXPECT_THROW(s.add_skin_point("Nope", Vec3d::Zero(), "x"), InputError);
  ASSERT_EQ(s.labels().back(), "thigh");
  const reference::Clip ref = reference::parse(text);
  for (std::int64_t k = 0; k < s.frame_count(); ++k) {
    const MarkerFrame f = s.read(k);
    const auto w = reference::world_positions(ref, static_cast<std::size_t>(k));
    EXPECT_LE((f.positions[4].cast<double>() - w[3]).norm(), 1e-4);  // joints: Hips Spine Neck [End] Leg [End]
    EXPECT_LE((f.positions[2].cast<double>() - w[2]).norm(), 1e-4);
    EXPECT_NEAR(f.time, static_cast<double>(k) * 0.0333333, 1e-9);
  }
  EXPECT_LE((s.read(0).positions[5].cast<double>() - Vec3d(3, 0, 4)).norm(), 1e-5);
}

}  // namespace
}  // namespace boneless::mocap
