// Local-frame fold count for deformed meshes (used by the accuracy harness and the mapping tests
// to show "no flipped triangles", issue 6). Each triangle's rest normal is carried into the
// deformed pose by the best rotation of its neighbourhood (Kabsch algorithm) and compared with
// the deformed normal.
#include "eval/fold_count.h"

#include <Eigen/SVD>
#include <algorithm>
#include <map>

#include "core/error.h"

namespace boneless::eval {

namespace {

Vec3d tri_normal(std::span<const Vec3f> p, const Tri& t) {
  const Vec3d a = p[t[0]].cast<double>(), b = p[t[1]].cast<double>(), c = p[t[2]].cast<double>();
  return (b - a).cross(c - a);
}

}  // namespace

FoldCounter::FoldCounter(std::span<const Vec3f> rest, std::span<const Tri> triangles)
    : tris_(triangles.begin(), triangles.end()), rest_(rest.begin(), rest.end()) {
  // Edge -> the triangles on it, to find each edge's opposite corner.
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::uint32_t>> edge_tris;
  for (std::uint32_t f = 0; f < tris_.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const auto e = std::minmax(tris_[f][k], tris_[f][(k + 1) % 3]);
      edge_tris[{e.first, e.second}].push_back(f);
    }
  rest_normal_.resize(tris_.size());
  points_.resize(tris_.size());
  for (std::uint32_t f = 0; f < tris_.size(); ++f) {
    const Tri& t = tris_[f];
    const Vec3d n = tri_normal(rest_, t);
    rest_normal_[f] = n.norm() > 0 ? Vec3d(n.normalized()) : Vec3d::Zero();
    auto& pts = points_[f];
    pts.fill(kInvalidIndex);
    for (int k = 0; k < 3; ++k) pts[std::size_t(k)] = t[k];
    for (int k = 0; k < 3; ++k) {
      const auto e = std::minmax(t[k], t[(k + 1) % 3]);
      for (std::uint32_t g : edge_tris[{e.first, e.second}]) {
        if (g == f) continue;
        for (int c = 0; c < 3; ++c)
          if (tris_[g][c] != e.first && tris_[g][c] != e.second) pts[std::size_t(3 + k)] = tris_[g][c];
        break;  // one neighbour per edge is enough
      }
    }
  }
}

std::vector<std::uint32_t> FoldCounter::inverted(std::span<const Vec3f> deformed) const {
  BONELESS_ASSERT(deformed.size() == rest_.size(), "deformed mesh must have the rest mesh's vertex count");
  std::vector<std::uint32_t> out;
  for (std::uint32_t f = 0; f < tris_.size(); ++f) {
    if (rest_normal_[f].isZero()) continue;
    const Vec3d n = tri_normal(deformed, tris_[f]);
    if (!(n.norm() > 0)) {
      out.push_back(f);
      continue;
    }
    // Kabsch on the neighbourhood, centred.
    const auto& pts = points_[f];
    Vec3d cr = Vec3d::Zero(), cd = Vec3d::Zero();
    int m = 0;
    for (std::uint32_t v : pts)
      if (v != kInvalidIndex) cr += rest_[v].cast<double>(), cd += deformed[v].cast<double>(), ++m;
    cr /= m;
    cd /= m;
    Mat3d h = Mat3d::Zero();
    for (std::uint32_t v : pts)
      if (v != kInvalidIndex) h += (deformed[v].cast<double>() - cd) * (rest_[v].cast<double>() - cr).transpose();
    Eigen::JacobiSVD<Mat3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Mat3d d = Mat3d::Identity();
    if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) d(2, 2) = -1;
    const Mat3d r = svd.matrixU() * d * svd.matrixV().transpose();
    if ((r * rest_normal_[f]).dot(n) < 0) out.push_back(f);
  }
  return out;
}

}  // namespace boneless::eval
