// Meshes built in code for the cross-parameterization tests: two differently deformed and
// differently resolved icospheres whose first 12 vertices (the icosahedron's corners) match.
#pragma once

#include <cmath>

#include "assets/shapes.h"
#include "offline/crossparam/crossparam.h"

namespace boneless::test {

inline Mesh deformed_sphere_a() {
  Mesh m = make_icosphere(3);
  for (Vec3f& p : m.positions) p = Vec3f(1.3f * p.x(), 0.8f * p.y(), p.z() + 0.2f * p.x() * p.x());
  return m;
}

inline Mesh deformed_sphere_b() {
  Mesh m = make_icosphere(4);
  for (Vec3f& p : m.positions) {
    const float bump = 1.0f + 0.25f * std::sin(3.0f * p.x()) * std::cos(2.0f * p.y());
    p = Vec3f(0.9f * p.x(), 1.2f * p.y() + 0.3f * p.z() * p.z(), p.z()) * bump;
  }
  return m;
}

inline std::vector<crossparam::FeaturePair> icosahedron_pairs(std::uint32_t count = 12) {
  std::vector<crossparam::FeaturePair> pairs;
  for (std::uint32_t k = 0; k < count; ++k) pairs.push_back({k, k});
  return pairs;
}

}  // namespace boneless::test
