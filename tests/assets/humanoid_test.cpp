#include "assets/humanoid.h"

#include <gtest/gtest.h>

#include "assets/shapes.h"

namespace boneless {
namespace {

TEST(Humanoid, WalkIsRigidPerBoneAndMovesForward) {
  const auto& joints = humanoid_joints();
  const auto& marks = humanoid_landmark_points();
  ASSERT_EQ(marks.size(), 40u);
  for (double t : {0.0, 0.13, 0.5, 1.0, 2.71}) {
    auto pose = humanoid_walk_pose(t);
    ASSERT_EQ(pose.size(), joints.size());
    for (std::size_t j = 0; j < joints.size(); ++j) {
      // Rotations stay rotations; bone lengths are kept.
      EXPECT_NEAR((pose[j].linear() * pose[j].linear().transpose() - Eigen::Matrix3f::Identity()).norm(), 0.0f, 1e-5f);
      if (joints[j].parent < 0) continue;
      float rest = (joints[j].rest - joints[joints[j].parent].rest).norm();
      float now = (pose[j].translation() - pose[joints[j].parent].translation()).norm();
      EXPECT_NEAR(now, rest, 1e-5f) << joints[j].name << " t=" << t;
    }
    auto m = humanoid_walk_markers(t);
    ASSERT_EQ(m.size(), marks.size());
    for (std::size_t k = 0; k < marks.size(); ++k) {
      float rest = (marks[k].rest - joints[marks[k].joint].rest).norm();
      EXPECT_NEAR((m[k] - pose[marks[k].joint].translation()).norm(), rest, 1e-5f);
    }
    // Feet stay on the ground; the figure advances at about 1.2 m/s.
    float lowest = 1e9f;
    for (std::size_t k = 0; k < marks.size(); ++k)
      if (marks[k].name.ends_with("HEE") || marks[k].name.ends_with("TOE")) lowest = std::min(lowest, m[k].y());
    EXPECT_NEAR(lowest, 0.04f, 1e-5f);
    EXPECT_NEAR(pose[0].translation().z(), 1.2 * t, 0.05);
  }
}

TEST(Humanoid, LandmarksLieNearTheSurface) {
  Mesh mesh = make_humanoid(5000);
  auto picked = humanoid_landmarks(mesh);
  const auto& marks = humanoid_landmark_points();
  ASSERT_EQ(picked.size(), marks.size());
  for (std::size_t k = 0; k < marks.size(); ++k) {
    EXPECT_EQ(picked[k].first, marks[k].name);
    EXPECT_LT((mesh.positions[picked[k].second] - marks[k].rest).norm(), 0.05f) << marks[k].name;
  }
}

}  // namespace
}  // namespace boneless
