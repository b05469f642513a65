// Forward kinematics for BVH skeletons (composition of per-channel elementary rotations).
#include "mocap_io/bvh_kinematics.h"

#include <cmath>

#include "core/error.h"

namespace boneless::mocap {
namespace {

// Elementary rotation about axis a (0 x, 1 y, 2 z) by `deg` degrees.
Mat3d axis_rotation(int a, double deg) {
  const double r = deg * (M_PI / 180.0), c = std::cos(r), s = std::sin(r);
  Mat3d m = Mat3d::Identity();
  const int i = (a + 1) % 3, j = (a + 2) % 3;
  m(i, i) = c;
  m(i, j) = -s;
  m(j, i) = s;
  m(j, j) = c;
  return m;
}

}  // namespace

void forward_kinematics(const BvhInfo& info, std::span<const double> channels, std::vector<Eigen::Isometry3d>& world) {
  BONELESS_ASSERT(channels.size() == info.channel_count, "channel row size differs from the skeleton's channel count");
  world.resize(info.joints.size());
  for (std::size_t j = 0; j < info.joints.size(); ++j) {
    const BvhJoint& joint = info.joints[j];
    Vec3d t = joint.offset;
    Mat3d r = Mat3d::Identity();
    for (std::size_t c = 0; c < joint.channels.size(); ++c) {
      const double v = channels[static_cast<std::size_t>(joint.first_channel) + c];
      const int k = static_cast<int>(joint.channels[c]);
      if (k < 3) t[k] += v;
      else r = r * axis_rotation(k - 3, v);
    }
    Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
    local.linear() = r;
    local.translation() = t;
    world[j] = joint.parent < 0 ? local : world[static_cast<std::size_t>(joint.parent)] * local;
  }
}

void joint_world_positions(const BvhInfo& info, std::span<const double> channels, std::vector<Vec3d>& positions) {
  thread_local std::vector<Eigen::Isometry3d> world;
  forward_kinematics(info, channels, world);
  positions.resize(world.size());
  for (std::size_t j = 0; j < world.size(); ++j) positions[j] = world[j].translation();
}

std::vector<Eigen::Isometry3d> rest_pose(const BvhInfo& info) {
  std::vector<double> zero(info.channel_count, 0.0);
  std::vector<Eigen::Isometry3d> world;
  forward_kinematics(info, zero, world);
  return world;
}

}  // namespace boneless::mocap
