// The bundled default character's skeleton: the joints that shape the generated humanoid
// (make_humanoid builds its surface from capsules along these bones), the named landmark
// markers that ride on its bones, and a procedural walk cycle. The walk drives the demo clip
// (written as a C3D file by the demo) and gives tests a known, articulated motion.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/types.h"

namespace boneless {

struct HumanoidJoint {
  std::string name;
  int parent;  // -1 for the root (pelvis)
  Vec3f rest;  // world position in the rest pose (A-pose, feet on y = 0, facing +z)
};

struct HumanoidPart {  // a tapered capsule of the surface, carried by one joint
  Vec3f a, b;
  float ra, rb;
  int joint;
};

struct HumanoidLandmark {  // a Plug-in-Gait-like marker near the skin, carried by one joint
  std::string name;
  int joint;
  Vec3f rest;
};

const std::vector<HumanoidJoint>& humanoid_joints();
const std::vector<HumanoidPart>& humanoid_parts();
const std::vector<HumanoidLandmark>& humanoid_landmark_points();

// World transform of every joint (index as humanoid_joints) at time t seconds of a walk at
// about 1.2 m/s along +z with a 1.1 s stride; joint frames are the identity in the rest pose,
// so a point p carried by joint j moves to pose[j] * (p - rest_j).
std::vector<Eigen::Isometry3f> humanoid_walk_pose(double t);

// Landmark marker positions (humanoid_landmark_points order) at time t of the walk.
std::vector<Vec3f> humanoid_walk_markers(double t);

}  // namespace boneless
