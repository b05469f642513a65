// Small meshes built in code for the pyramid tests: an icosphere, a bent grid with a
// boundary, a non-manifold "book" (three sheets on one edge), and a capsule (a limb).
#pragma once

#include <cmath>
#include <vector>

#include "assets/shapes.h"
#include "core/mesh.h"
#include "core/types.h"

namespace boneless::test {

struct TestMesh {
  std::vector<Vec3d> positions;
  std::vector<Tri> triangles;
};

inline TestMesh to_test_mesh(const Mesh& m) {
  const WeldedMesh w = weld(m);
  TestMesh t;
  for (const Vec3f& p : w.positions) t.positions.push_back(p.cast<double>());
  t.triangles = w.triangles;
  return t;
}

inline TestMesh sphere_mesh(int subdivisions = 2) { return to_test_mesh(make_icosphere(subdivisions, 1.0f)); }

inline TestMesh capsule_mesh() { return to_test_mesh(make_capsule(0.2f, 2.0f, 12, 16, 4)); }

// An n x n grid over [0,1]^2 lifted onto a bump (so rings are not planar), with a boundary.
inline TestMesh grid_mesh(int n = 8) {
  TestMesh t;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double x = double(i) / n, y = double(j) / n;
      t.positions.emplace_back(x, y, 0.3 * std::sin(3.0 * x) * std::cos(2.0 * y));
    }
  auto id = [n](int i, int j) { return std::uint32_t(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      t.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      t.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return t;
}

// Three fans of two triangles each glued on the edge 0-1 (a non-manifold edge), plus one
// vertex on no triangle.
inline TestMesh book_mesh() {
  TestMesh t;
  t.positions = {{0, 0, 0}, {0, 0, 1}};
  for (int s = 0; s < 3; ++s) {
    const double a = 2.0944 * s;
    const Vec3d d(std::cos(a), std::sin(a), 0.0);
    t.positions.push_back(0.8 * d + Vec3d(0, 0, 0.2));
    t.positions.push_back(1.0 * d + Vec3d(0.1 * d.y(), 0, 0.9));
    const std::uint32_t p = std::uint32_t(t.positions.size() - 2), q = p + 1;
    t.triangles.push_back({0, p, q});
    t.triangles.push_back({0, q, 1});
  }
  t.positions.emplace_back(5, 5, 5);  // unreferenced
  return t;
}

inline double rms_distance(const std::vector<Vec3d>& a, const std::vector<Vec3d>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]).squaredNorm();
  return std::sqrt(s / double(a.size()));
}

}  // namespace boneless::test
