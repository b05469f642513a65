// Small vector types used across module boundaries. Eigen fixed-size 3- and 2-vectors have no
// alignment requirement, so they can live in std::vector and std::span without care.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross(); without it cross() is a link error
#include <array>
#include <cstdint>
#include <limits>

namespace boneless {

using Vec2f = Eigen::Matrix<float, 2, 1>;
using Vec3f = Eigen::Matrix<float, 3, 1>;
using Vec3d = Eigen::Matrix<double, 3, 1>;
using Mat3d = Eigen::Matrix<double, 3, 3>;
using Mat4f = Eigen::Matrix<float, 4, 4>;
using Mat4d = Eigen::Matrix<double, 4, 4>;

// Vertex indices of one triangle, counter-clockwise seen from outside.
using Tri = std::array<std::uint32_t, 3>;

constexpr std::uint32_t kInvalidIndex = 0xffffffffu;

struct BoundingBox {
  Vec3f min = Vec3f::Constant(std::numeric_limits<float>::infinity());
  Vec3f max = Vec3f::Constant(-std::numeric_limits<float>::infinity());
  bool empty() const { return !(min.x() <= max.x()); }
  Vec3f extent() const { return empty() ? Vec3f::Zero() : Vec3f(max - min); }
  float diagonal() const { return extent().norm(); }
  Vec3f center() const { return empty() ? Vec3f::Zero() : Vec3f((min + max) * 0.5f); }
  void extend(const Vec3f& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
};

}  // namespace boneless
