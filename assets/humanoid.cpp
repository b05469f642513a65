// Skeleton, surface parts, landmarks and a procedural walk of the generated humanoid.
#include "assets/humanoid.h"

#include <cmath>
#include <numbers>

namespace boneless {

namespace {
constexpr float kArmDrop = 0.7f;  // arms 40 degrees below horizontal (A-pose)

Vec3f arm_dir(float side) { return Vec3f(side * std::cos(kArmDrop), -std::sin(kArmDrop), 0); }
Vec3f arm_up(float side) { return Vec3f(side * std::sin(kArmDrop), std::cos(kArmDrop), 0); }
}  // namespace

const std::vector<HumanoidJoint>& humanoid_joints() {
  static const std::vector<HumanoidJoint> joints = [] {
    std::vector<HumanoidJoint> j = {{"pelvis", -1, {0, 0.98f, 0}},     {"spine", 0, {0, 1.16f, 0.005f}},
                                    {"chest", 1, {0, 1.38f, 0}},        {"neck", 2, {0, 1.52f, 0}},
                                    {"head", 3, {0, 1.64f, 0.01f}},     {"head_end", 4, {0, 1.78f, 0.015f}}};
    for (float side : {1.0f, -1.0f}) {
      std::string s = side > 0 ? "l_" : "r_";
      const int base = int(j.size());
      Vec3f shoulder(side * 0.19f, 1.42f, 0), elbow = shoulder + arm_dir(side) * 0.29f;
      Vec3f wrist = elbow + arm_dir(side) * 0.26f;
      j.push_back({s + "clavicle", 2, {side * 0.05f, 1.42f, 0}});
      j.push_back({s + "shoulder", base, shoulder});
      j.push_back({s + "elbow", base + 1, elbow});
      j.push_back({s + "wrist", base + 2, wrist});
      j.push_back({s + "hand_end", base + 3, wrist + arm_dir(side) * 0.09f});
      j.push_back({s + "hip", 0, {side * 0.09f, 0.94f, 0}});
      j.push_back({s + "knee", base + 5, {side * 0.10f, 0.52f, 0.01f}});
      j.push_back({s + "ankle", base + 6, {side * 0.10f, 0.09f, -0.01f}});
      j.push_back({s + "toe", base + 7, {side * 0.11f, 0.035f, 0.17f}});
    }
    return j;
  }();
  return joints;
}

namespace {
int joint_index(const std::string& name) {
  const auto& j = humanoid_joints();
  for (std::size_t i = 0; i < j.size(); ++i)
    if (j[i].name == name) return int(i);
  return -1;
}
Vec3f rest(const std::string& name) { return humanoid_joints()[joint_index(name)].rest; }
}  // namespace

const std::vector<HumanoidPart>& humanoid_parts() {
  static const std::vector<HumanoidPart> parts = [] {
    std::vector<HumanoidPart> p = {
        {{0, 0.98f, 0}, {0, 1.16f, 0.005f}, 0.15f, 0.14f, joint_index("pelvis")},
        {{0, 1.16f, 0.005f}, {0, 1.38f, 0}, 0.14f, 0.16f, joint_index("spine")},
        {{0, 1.38f, 0}, {0, 1.52f, 0}, 0.09f, 0.055f, joint_index("chest")},
        {{0, 1.50f, 0}, {0, 1.58f, 0.005f}, 0.055f, 0.05f, joint_index("neck")},
        {{0, 1.64f, 0.01f}, {0, 1.70f, 0.015f}, 0.095f, 0.085f, joint_index("head")}};
    for (std::string s : {"l_", "r_"}) {
      p.push_back({rest(s + "clavicle"), rest(s + "shoulder"), 0.07f, 0.06f, joint_index(s + "clavicle")});
      p.push_back({rest(s + "shoulder"), rest(s + "elbow"), 0.055f, 0.042f, joint_index(s + "shoulder")});
      p.push_back({rest(s + "elbow"), rest(s + "wrist"), 0.04f, 0.03f, joint_index(s + "elbow")});
      p.push_back({rest(s + "wrist"), rest(s + "hand_end"), 0.033f, 0.025f, joint_index(s + "wrist")});
      p.push_back({rest(s + "hip"), rest(s + "knee"), 0.085f, 0.055f, joint_index(s + "hip")});
      p.push_back({rest(s + "knee"), rest(s + "ankle"), 0.05f, 0.035f, joint_index(s + "knee")});
      p.push_back({rest(s + "ankle") + Vec3f(0, -0.03f, -0.03f), rest(s + "toe"), 0.04f, 0.03f, joint_index(s + "ankle")});
    }
    return p;
  }();
  return parts;
}

const std::vector<HumanoidLandmark>& humanoid_landmark_points() {
  static const std::vector<HumanoidLandmark> marks = [] {
    std::vector<HumanoidLandmark> m = {
        {"HEAD", joint_index("head"), {0, 1.80f, 0.01f}},      {"LFHD", joint_index("head"), {0.05f, 1.72f, 0.09f}},
        {"RFHD", joint_index("head"), {-0.05f, 1.72f, 0.09f}}, {"LBHD", joint_index("head"), {0.05f, 1.70f, -0.08f}},
        {"RBHD", joint_index("head"), {-0.05f, 1.70f, -0.08f}}, {"C7", joint_index("neck"), {0, 1.52f, -0.06f}},
        {"T10", joint_index("spine"), {0, 1.25f, -0.14f}},     {"CLAV", joint_index("chest"), {0, 1.45f, 0.1f}},
        {"STRN", joint_index("chest"), {0, 1.3f, 0.16f}},      {"RBAK", joint_index("chest"), {-0.1f, 1.32f, -0.13f}},
        {"LASI", joint_index("pelvis"), {0.1f, 1.0f, 0.12f}},  {"RASI", joint_index("pelvis"), {-0.1f, 1.0f, 0.12f}},
        {"LPSI", joint_index("pelvis"), {0.05f, 1.02f, -0.14f}}, {"RPSI", joint_index("pelvis"), {-0.05f, 1.02f, -0.14f}}};
    for (float side : {1.0f, -1.0f}) {
      std::string s = side > 0 ? "L" : "R", j = side > 0 ? "l_" : "r_";
      Vec3f shoulder = rest(j + "shoulder"), elbow = rest(j + "elbow"), wrist = rest(j + "wrist");
      Vec3f dir = arm_dir(side), up = arm_up(side);
      m.push_back({s + "SHO", joint_index(j + "clavicle"), shoulder + up * 0.07f});
      m.push_back({s + "UPA", joint_index(j + "shoulder"), shoulder + dir * 0.15f + Vec3f(0, 0, -0.05f)});
      m.push_back({s + "ELB", joint_index(j + "shoulder"), elbow + Vec3f(0, 0, -0.045f)});
      m.push_back({s + "FRM", joint_index(j + "elbow"), elbow + dir * 0.13f + up * 0.035f});
      m.push_back({s + "WRA", joint_index(j + "elbow"), wrist + Vec3f(0, 0, 0.03f)});
      m.push_back({s + "WRB", joint_index(j + "elbow"), wrist + Vec3f(0, 0, -0.03f)});
      m.push_back({s + "FIN", joint_index(j + "wrist"), wrist + dir * 0.1f});
      m.push_back({s + "THI", joint_index(j + "hip"), Vec3f(side * 0.17f, 0.75f, 0.02f)});
      m.push_back({s + "KNE", joint_index(j + "hip"), Vec3f(side * 0.10f, 0.52f, 0.07f)});
      m.push_back({s + "TIB", joint_index(j + "knee"), Vec3f(side * 0.14f, 0.30f, 0.01f)});
      m.push_back({s + "ANK", joint_index(j + "knee"), Vec3f(side * 0.14f, 0.09f, -0.01f)});
      m.push_back({s + "HEE", joint_index(j + "ankle"), Vec3f(side * 0.10f, 0.05f, -0.08f)});
      m.push_back({s + "TOE", joint_index(j + "ankle"), Vec3f(side * 0.11f, 0.04f, 0.2f)});
    }
    return m;
  }();
  return marks;
}

std::vector<Eigen::Isometry3f> humanoid_walk_pose(double t) {
  const auto& joints = humanoid_joints();
  const float phase = float(2 * std::numbers::pi * t / 1.1);
  // Flexion about the body's left-right axis; positive swings a limb forward (+z).
  auto flex = [](float a) { return Eigen::AngleAxisf(-a, Vec3f::UnitX()); };
  auto yaw = [](float a) { return Eigen::AngleAxisf(a, Vec3f::UnitY()); };
  std::vector<Eigen::Matrix3f> local(joints.size(), Eigen::Matrix3f::Identity());
  local[joint_index("pelvis")] = yaw(0.08f * std::sin(phase)).toRotationMatrix();
  local[joint_index("chest")] = yaw(-0.12f * std::sin(phase)).toRotationMatrix();
  local[joint_index("head")] = yaw(0.04f * std::sin(phase)).toRotationMatrix();
  for (int k = 0; k < 2; ++k) {
    const std::string j = k == 0 ? "l_" : "r_";
    const float p = phase + (k == 0 ? 0.0f : float(std::numbers::pi));
    local[joint_index(j + "hip")] = flex(0.42f * std::sin(p)).toRotationMatrix();
    local[joint_index(j + "knee")] = flex(-(0.4f - 0.35f * std::cos(p + 0.9f))).toRotationMatrix();
    local[joint_index(j + "ankle")] = flex(0.15f * std::sin(p - 0.5f)).toRotationMatrix();
    local[joint_index(j + "shoulder")] = flex(-0.35f * std::sin(p)).toRotationMatrix();
    local[joint_index(j + "elbow")] = flex(0.35f + 0.2f * std::sin(p + float(std::numbers::pi))).toRotationMatrix();
  }
  std::vector<Eigen::Isometry3f> pose(joints.size());
  for (std::size_t i = 0; i < joints.size(); ++i) {
    Eigen::Isometry3f parent = Eigen::Isometry3f::Identity();
    Vec3f offset = joints[i].rest;
    if (joints[i].parent >= 0) {
      parent = pose[joints[i].parent];
      offset = joints[i].rest - joints[joints[i].parent].rest;
    }
    Eigen::Isometry3f l = Eigen::Isometry3f::Identity();
    l.translate(offset);
    l.rotate(local[i]);
    pose[i] = parent * l;
  }
  // Root motion: forward at 1.2 m/s, bobbing, feet kept on the ground (lowest heel/toe at rest height).
  std::vector<Vec3f> feet;
  for (const auto& m : humanoid_landmark_points())
    if (m.name.ends_with("HEE") || m.name.ends_with("TOE")) feet.push_back(pose[m.joint] * (m.rest - joints[m.joint].rest));
  float lowest = 1e9f;
  for (const Vec3f& f : feet) lowest = std::min(lowest, f.y());
  Eigen::Isometry3f root = Eigen::Isometry3f::Identity();
  root.translate(Vec3f(0, 0.04f - lowest, float(1.2 * t)));
  for (Eigen::Isometry3f& p : pose) p = root * p;
  return pose;
}

std::vector<Vec3f> humanoid_walk_markers(double t) {
  const auto pose = humanoid_walk_pose(t);
  const auto& joints = humanoid_joints();
  std::vector<Vec3f> out;
  for (const auto& m : humanoid_landmark_points()) out.push_back(pose[m.joint] * (m.rest - joints[m.joint].rest));
  return out;
}

}  // namespace boneless
