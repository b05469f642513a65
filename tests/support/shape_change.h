// Neutral shape metrics for judging "better" between deformers without the decoder's own
// objective G: the mean relative change of edge lengths and the mean change of dihedral angles
// (radians) of a deformed mesh against its rest mesh, over every edge (dihedrals: interior edges
// with two triangles). The same quantities as benchmarks/arap_comparison_benchmark.cpp reports,
// computed here with no product code.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <span>
#include <utility>
#include <vector>

namespace boneless::test {

struct ShapeChange {
  double edge = 0.0;      // mean |l - l0| / l0 over edges
  double dihedral = 0.0;  // mean |theta - theta0| over interior edges, radians
};

class ShapeChangeMeter {
 public:
  ShapeChangeMeter(std::span<const Eigen::Vector3f> rest, std::span<const std::array<std::uint32_t, 3>> tris)
      : tris_(tris.begin(), tris.end()) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::uint32_t>> edge_tris;
    for (std::uint32_t f = 0; f < tris_.size(); ++f)
      for (int k = 0; k < 3; ++k) {
        const auto e = std::minmax(tris_[f][k], tris_[f][(k + 1) % 3]);
        edge_tris[{e.first, e.second}].push_back(f);
      }
    for (const auto& [e, fs] : edge_tris) {
      edges_.push_back(e);
      if (fs.size() == 2) pairs_.push_back({fs[0], fs[1]}), pair_edges_.push_back(e);
    }
    lengths0_ = lengths(rest);
    angles0_ = angles(rest);
  }

  ShapeChange measure(std::span<const Eigen::Vector3f> deformed) const {
    ShapeChange m;
    const auto l = lengths(deformed);
    const auto a = angles(deformed);
    for (std::size_t e = 0; e < l.size(); ++e) m.edge += std::abs(l[e] - lengths0_[e]) / std::max(1e-12, lengths0_[e]);
    for (std::size_t d = 0; d < a.size(); ++d) m.dihedral += std::abs(a[d] - angles0_[d]);
    m.edge /= double(std::max<std::size_t>(1, l.size()));
    m.dihedral /= double(std::max<std::size_t>(1, a.size()));
    return m;
  }

 private:
  std::vector<double> lengths(std::span<const Eigen::Vector3f> p) const {
    std::vector<double> out;
    for (const auto& [a, b] : edges_) out.push_back((p[a].cast<double>() - p[b].cast<double>()).norm());
    return out;
  }
  // Angle between the two triangles' normals at each interior edge (0 when flat).
  std::vector<double> angles(std::span<const Eigen::Vector3f> p) const {
    std::vector<double> out;
    auto normal = [&](std::uint32_t f) {
      const auto& t = tris_[f];
      const Eigen::Vector3d a = p[t[0]].cast<double>(), b = p[t[1]].cast<double>(), c = p[t[2]].cast<double>();
      return Eigen::Vector3d((b - a).cross(c - a));
    };
    for (const auto& [f, g] : pairs_) {
      const Eigen::Vector3d n = normal(f), m = normal(g);
      out.push_back(std::atan2(n.cross(m).norm(), n.dot(m)));
    }
    return out;
  }

  std::vector<std::array<std::uint32_t, 3>> tris_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges_, pairs_, pair_edges_;
  std::vector<double> lengths0_, angles0_;
};

}  // namespace boneless::test
