// The base mesh (one triangle per patch) and points on it. Every base triangle is drawn as the
// same equilateral triangle P0 = (0,0), P1 = (1,0), P2 = (1/2, sqrt(3)/2); a chart around a base
// triangle unfolds it with its three neighbours (the "planar equilateral triangle E" of chapter
// 3.1.2, figure 3.3), in which smoothing moves vertices and the maps locate points.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/types.h"

namespace boneless::crossparam {

using Vec2d = Eigen::Matrix<double, 2, 1>;

// A point of the base domain: a base triangle and barycentric weights on its corners.
struct BaseLoc {
  std::uint32_t tri = kInvalidIndex;
  Vec3d w = Vec3d::Zero();
};

struct BaseMesh {
  std::vector<std::array<std::uint32_t, 3>> tri;       // feature indices, counter-clockwise
  std::vector<std::array<std::uint32_t, 3>> neighbor;  // across edge k (corner k to k+1)

  // Fills `neighbor`; the triangles must form a closed manifold triangulation (BONELESS_ASSERT).
  void build_adjacency();
  // Weights of `p` on the corners of triangle x when p lies in x's closure (its non-zero weights
  // sit on corners of x); nullopt otherwise.
  std::optional<Vec3d> express_in(const BaseLoc& p, std::uint32_t x) const;
};

// Corner positions of the canonical equilateral triangle.
const std::array<Vec2d, 3>& equilateral();

// Barycentric weights of q in the 2D triangle (a, b, c).
Vec3d barycentric(const Vec2d& q, const Vec2d& a, const Vec2d& b, const Vec2d& c);

// The chart around base triangle `center`: the centre triangle at the canonical position and
// neighbour j unfolded across edge j. Region 0 is the centre, region 1 + j the neighbour j.
class Chart {
 public:
  Chart(const BaseMesh& base, std::uint32_t center);

  std::uint32_t center() const { return tri_[0]; }
  std::uint32_t region_triangle(int r) const { return tri_[r]; }
  // Chart positions of the corners of region r's triangle, in that triangle's own corner order.
  const std::array<Vec2d, 3>& corners(int r) const { return corners_[r]; }

  // Bit r set when p lies in the closure of region r.
  unsigned regions_of(const BaseLoc& p) const;
  // Chart position of p expressed in region r (which must contain it).
  Vec2d position(const BaseLoc& p, int r) const;
  // The region holding chart point q (weights >= -eps) and the location there; nullopt when q
  // falls outside the four triangles.
  std::optional<BaseLoc> locate(const Vec2d& q, double eps = 1e-12) const;

 private:
  const BaseMesh* base_;
  std::array<std::uint32_t, 4> tri_;
  std::array<std::array<Vec2d, 3>, 4> corners_;
};

// Signed area of the 2D triangle (a, b, c), positive when counter-clockwise.
inline double signed_area(const Vec2d& a, const Vec2d& b, const Vec2d& c) {
  return 0.5 * ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
}

}  // namespace boneless::crossparam
