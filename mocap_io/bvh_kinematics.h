// Forward kinematics of a BVH skeleton: world transform of every joint (and End Site) for one
// motion row. local_j = T(OFFSET_j + p_j) * R_j, with p_j the joint's position channels (zero
// when it has none) and R_j the product, in the order listed, of its rotation channels
// (degrees, right-handed, R = R_first * R_second * R_third). world_j = world_parent * local_j.
// A ROOT's OFFSET is added to its position channels like any joint's (see bvh_reader.h).
#pragma once

#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "mocap_io/bvh_reader.h"

namespace boneless::mocap {

// Fills world[j] for every joint of `info` (End Sites included) from one row of channel values
// (`channels.size()` must equal info.channel_count; BONELESS_ASSERT otherwise).
void forward_kinematics(const BvhInfo& info, std::span<const double> channels, std::vector<Eigen::Isometry3d>& world);

// World positions only (translation of each world transform).
void joint_world_positions(const BvhInfo& info, std::span<const double> channels, std::vector<Vec3d>& positions);

// The rest pose: every channel 0.
std::vector<Eigen::Isometry3d> rest_pose(const BvhInfo& info);

}  // namespace boneless::mocap
