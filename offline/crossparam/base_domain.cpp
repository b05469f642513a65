// Base mesh adjacency and the equilateral charts of dissertation chapter 3.1.2 (figure 3.3).
#include "offline/crossparam/base_domain.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/error.h"

namespace boneless::crossparam {

void BaseMesh::build_adjacency() {
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::pair<std::uint32_t, int>> directed;
  for (std::uint32_t t = 0; t < tri.size(); ++t)
    for (int k = 0; k < 3; ++k) directed[{tri[t][k], tri[t][(k + 1) % 3]}] = {t, k};
  neighbor.assign(tri.size(), {kInvalidIndex, kInvalidIndex, kInvalidIndex});
  for (std::uint32_t t = 0; t < tri.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const auto it = directed.find({tri[t][(k + 1) % 3], tri[t][k]});
      BONELESS_ASSERT(it != directed.end(), "base mesh must be closed and consistently oriented");
      neighbor[t][k] = it->second.first;
    }
}

std::optional<Vec3d> BaseMesh::express_in(const BaseLoc& p, std::uint32_t x) const {
  if (p.tri == x) return p.w;
  Vec3d out = Vec3d::Zero();
  for (int i = 0; i < 3; ++i) {
    if (p.w[i] == 0.0) continue;
    const std::uint32_t v = tri[p.tri][i];
    int j = 0;
    while (j < 3 && tri[x][j] != v) ++j;
    if (j == 3) return std::nullopt;
    out[j] += p.w[i];
  }
  return out;
}

const std::array<Vec2d, 3>& equilateral() {
  static const std::array<Vec2d, 3> p{Vec2d(0, 0), Vec2d(1, 0), Vec2d(0.5, std::sqrt(3.0) / 2)};
  return p;
}

Vec3d barycentric(const Vec2d& q, const Vec2d& a, const Vec2d& b, const Vec2d& c) {
  const double area = signed_area(a, b, c);
  const double wa = signed_area(q, b, c) / area, wb = signed_area(a, q, c) / area;
  return Vec3d(wa, wb, 1.0 - wa - wb);
}

Chart::Chart(const BaseMesh& base, std::uint32_t center) : base_(&base) {
  const auto& p = equilateral();
  const auto& c = base.tri[center];
  tri_[0] = center;
  corners_[0] = p;
  for (int j = 0; j < 3; ++j) {
    const std::uint32_t x = base.neighbor[center][j];
    tri_[1 + j] = x;
    const Vec2d reflected = p[j] + p[(j + 1) % 3] - p[(j + 2) % 3];
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t v = base.tri[x][i];
      corners_[1 + j][i] = v == c[j] ? p[j] : v == c[(j + 1) % 3] ? p[(j + 1) % 3] : reflected;
    }
  }
}

unsigned Chart::regions_of(const BaseLoc& p) const {
  unsigned mask = 0;
  for (int r = 0; r < 4; ++r)
    if (base_->express_in(p, tri_[r])) mask |= 1u << r;
  return mask;
}

Vec2d Chart::position(const BaseLoc& p, int r) const {
  const auto w = base_->express_in(p, tri_[r]);
  BONELESS_ASSERT(w.has_value(), "point is not in the chart region");
  const auto& c = corners_[r];
  return (*w)[0] * c[0] + (*w)[1] * c[1] + (*w)[2] * c[2];
}

std::optional<BaseLoc> Chart::locate(const Vec2d& q, double eps) const {
  for (int r = 0; r < 4; ++r) {
    const auto& c = corners_[r];
    Vec3d w = barycentric(q, c[0], c[1], c[2]);
    if (w.minCoeff() < -eps) continue;
    w = w.cwiseMax(0.0);
    w /= w.sum();
    return BaseLoc{tri_[r], w};
  }
  return std::nullopt;
}

}  // namespace boneless::crossparam
