// Test and benchmark scene: the generated humanoid with its 40 landmark markers, each riding
// on its landmark's joint, and marker targets from the procedural walk cycle (assets/humanoid.h).
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "assets/humanoid.h"
#include "assets/shapes.h"
#include "solver/rig.h"

namespace boneless::test {

struct HumanoidScene {
  Mesh mesh;
  std::vector<MarkerBinding> markers;
  std::vector<int> joints;  // joint carrying each marker

  // Marker targets at time t of the walk: each marker vertex moved by its joint's transform.
  std::vector<Vec3f> targets(double t) const {
    const auto pose = humanoid_walk_pose(t);
    const auto& rest = humanoid_joints();
    std::vector<Vec3f> out;
    for (std::size_t k = 0; k < markers.size(); ++k) {
      const int j = joints[k];
      out.push_back(pose[j] * (mesh.positions[markers[k].file_vertex] - rest[j].rest));
    }
    return out;
  }
};

inline HumanoidScene make_humanoid_scene(std::size_t vertices) {
  HumanoidScene s;
  s.mesh = make_humanoid(vertices);
  const auto& points = humanoid_landmark_points();
  for (const auto& [name, v] : humanoid_landmarks(s.mesh)) {
    s.markers.push_back({name, v});
    for (const auto& p : points)
      if (p.name == name) s.joints.push_back(p.joint);
  }
  return s;
}

}  // namespace boneless::test
