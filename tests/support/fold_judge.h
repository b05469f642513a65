// The tests' own fold count: an independent judge of "no inverted triangles", sharing no code
// with the product's counter (eval/fold_count.h, a per-triangle Kabsch fit of 3-6 points) nor
// with core's normals. A triangle is inverted when most of the triangles that share a vertex
// with it, among those whose normal agreed with its own at rest (positive dot product), now
// point against it (negative dot product), or when it collapsed to zero area. Triangles that are
// degenerate at rest are never counted; those that agreed with none of their neighbours at rest
// (a scan's spike) only when they collapse.
//
// What it sees, shown on hand-built folds in tests/eval/fold_count_test.cpp: a triangle or a
// small cluster turned against the surface around it. What it cannot see, like every local
// count: a flap folded over as a whole (its inside agrees with itself; only the crease shows).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace boneless::test {

namespace fold_judge_detail {

template <class Point, class Triangle>
std::vector<std::uint32_t> vote(std::span<const Point> rest, std::span<const Point> deformed,
                                std::span<const Triangle> tris) {
  using V = Eigen::Vector3d;
  auto normal = [&](std::span<const Point> p, const Triangle& t) {
    const V a = p[t[0]].template cast<double>(), b = p[t[1]].template cast<double>(),
            c = p[t[2]].template cast<double>();
    return V((b - a).cross(c - a));
  };
  // Vertex -> triangles on it.
  std::vector<std::vector<std::uint32_t>> on_vertex(rest.size());
  for (std::uint32_t f = 0; f < tris.size(); ++f)
    for (int k = 0; k < 3; ++k) on_vertex[tris[f][k]].push_back(f);
  std::vector<V> n0(tris.size()), n1(tris.size());
  for (std::size_t f = 0; f < tris.size(); ++f) n0[f] = normal(rest, tris[f]), n1[f] = normal(deformed, tris[f]);
  std::vector<std::uint32_t> out, near;
  for (std::uint32_t f = 0; f < tris.size(); ++f) {
    if (!(n0[f].squaredNorm() > 0.0)) continue;
    near.clear();
    for (int k = 0; k < 3; ++k)
      for (std::uint32_t g : on_vertex[tris[f][k]])
        if (g != f) near.push_back(g);
    std::sort(near.begin(), near.end());
    near.erase(std::unique(near.begin(), near.end()), near.end());
    std::size_t agreed = 0, against = 0;
    for (std::uint32_t g : near) {
      if (!(n0[f].dot(n0[g]) > 0.0)) continue;
      ++agreed;
      against += n1[f].dot(n1[g]) < 0.0;
    }
    if (!(n1[f].squaredNorm() > 0.0) || (agreed > 0 && 2 * against > agreed)) out.push_back(f);
  }
  return out;
}

}  // namespace fold_judge_detail

using JudgeTri = std::array<std::uint32_t, 3>;

// Ids (ascending) of the triangles of `deformed` that the neighbour vote finds inverted.
// `rest` and `deformed` have the same vertex count; `tris` index both.
inline std::vector<std::uint32_t> inverted_by_neighbour_vote(std::span<const Eigen::Vector3f> rest,
                                                             std::span<const Eigen::Vector3f> deformed,
                                                             std::span<const JudgeTri> tris) {
  return fold_judge_detail::vote(rest, deformed, tris);
}
inline std::vector<std::uint32_t> inverted_by_neighbour_vote(std::span<const Eigen::Vector3d> rest,
                                                             std::span<const Eigen::Vector3d> deformed,
                                                             std::span<const JudgeTri> tris) {
  return fold_judge_detail::vote(rest, deformed, tris);
}

// The number of triangles inverted_by_neighbour_vote finds.
inline std::size_t count_inverted(std::span<const Eigen::Vector3f> rest, std::span<const Eigen::Vector3f> deformed,
                                  std::span<const JudgeTri> tris) {
  return inverted_by_neighbour_vote(rest, deformed, tris).size();
}

}  // namespace boneless::test
