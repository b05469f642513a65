// A skinned, animated capsule built in code (tests of the accuracy harness and of skinned
// subdivision): two joints, the upper one bending.
#pragma once

#include <algorithm>
#include <cmath>

#include "assets/shapes.h"
#include "meshio/gltf_io.h"

namespace boneless::test {

// Capsule of height 2 along +y; joint 0 at the origin, joint 1 at y = 1, weights blending over
// y in [0.7, 1.3]. The animation rotates joint 1 about z by `angle` at t = 1 (LINEAR from 0).
inline GltfAsset bending_capsule(double angle_deg) {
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

}  // namespace boneless::test
