// Closed test meshes built in code for the shuffler tests: unions of unit cubes (polycubes),
// each cube face split into n x n quads, two triangles each, vertices shared.
#pragma once

#include <array>
#include <map>
#include <set>
#include <tuple>
#include <vector>

#include "core/mesh.h"

namespace boneless::test {

// `cells` are integer cube coordinates; `n` quads per cube edge; `scale` the cube size. The
// union must be a manifold solid (cubes meeting face to face). face_labels receive, per
// triangle, the index in `cells` of the cube it bounds (the ground truth for "two blocks").
inline Mesh make_polycube(const std::vector<std::array<int, 3>>& cells, int n, float scale = 1.0f) {
  std::set<std::array<int, 3>> filled(cells.begin(), cells.end());
  Mesh m;
  std::map<std::array<int, 3>, std::uint32_t> index;  // lattice point (in 1/n units) -> vertex
  auto vertex = [&](std::array<int, 3> p) {
    auto [it, fresh] = index.try_emplace(p, static_cast<std::uint32_t>(m.positions.size()));
    if (fresh) m.positions.emplace_back(p[0] * scale / n, p[1] * scale / n, p[2] * scale / n);
    return it->second;
  };
  for (std::size_t c = 0; c < cells.size(); ++c) {
    const auto& cell = cells[c];
    for (int axis = 0; axis < 3; ++axis)
      for (int side = 0; side < 2; ++side) {
        std::array<int, 3> nb = cell;
        nb[axis] += side ? 1 : -1;
        if (filled.count(nb)) continue;
        int u = (axis + 1) % 3, v = (axis + 2) % 3;
        for (int i = 0; i < n; ++i)
          for (int j = 0; j < n; ++j) {
            auto corner = [&](int di, int dj) {
              std::array<int, 3> p{cell[0] * n, cell[1] * n, cell[2] * n};
              p[axis] += side ? n : 0;
              p[u] += i + di;
              p[v] += j + dj;
              return vertex(p);
            };
            std::uint32_t a = corner(0, 0), b = corner(1, 0), cc = corner(1, 1), d = corner(0, 1);
            // Outward normal along +axis for side 1: (u, v) is counter-clockwise seen from +axis.
            if (side) {
              m.triangles.push_back({a, b, cc});
              m.triangles.push_back({a, cc, d});
            } else {
              m.triangles.push_back({a, cc, b});
              m.triangles.push_back({a, d, cc});
            }
            m.face_labels.push_back(static_cast<std::uint32_t>(c));
            m.face_labels.push_back(static_cast<std::uint32_t>(c));
          }
      }
  }
  return m;
}

}  // namespace boneless::test
