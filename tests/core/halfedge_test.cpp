#include "core/halfedge.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "core/mesh.h"
#include "assets/shapes.h"

namespace boneless {
namespace {

TEST(Halfedge, IcosphereIsClosedGenusZero) {
  Mesh m = make_icosphere(2);
  HalfedgeMesh he(m.vertex_count(), m.triangles);
  const TopologyReport& r = he.report();
  EXPECT_EQ(r.vertices, 162u);
  EXPECT_EQ(r.faces, 320u);
  EXPECT_EQ(r.edges, 480u);
  EXPECT_TRUE(r.is_closed());
  EXPECT_TRUE(r.is_manifold());
  EXPECT_TRUE(r.is_oriented());
  EXPECT_EQ(r.components, 1u);
  EXPECT_EQ(r.euler_characteristic, 2);
  ASSERT_TRUE(r.genus.has_value());
  EXPECT_EQ(*r.genus, 0);
}

TEST(Halfedge, OneRingIsCounterClockwiseAndMatchesTriangles) {
  Mesh m = make_icosphere(1);
  HalfedgeMesh he(m.vertex_count(), m.triangles);
  std::vector<Vec3f> normals = vertex_normals(m.positions, m.triangles);
  for (std::uint32_t v = 0; v < m.vertex_count(); ++v) {
    std::vector<std::uint32_t> ring = he.one_ring(v);
    ASSERT_GE(ring.size(), 5u);
    // Every consecutive pair (v, ring[k], ring[k+1]) must be a triangle of the mesh, in order.
    for (std::size_t k = 0; k < ring.size(); ++k) {
      std::uint32_t a = ring[k], b = ring[(k + 1) % ring.size()];
      bool found = std::any_of(m.triangles.begin(), m.triangles.end(), [&](const Tri& t) {
        for (int c = 0; c < 3; ++c)
          if (t[c] == v && t[(c + 1) % 3] == a && t[(c + 2) % 3] == b) return true;
        return false;
      });
      EXPECT_TRUE(found) << "vertex " << v << " ring step " << k;
      // Counter-clockwise seen from outside: (a - v) x (b - v) points along the normal.
      Vec3f n = (m.positions[a] - m.positions[v]).cross(m.positions[b] - m.positions[v]);
      EXPECT_GT(n.dot(normals[v]), 0.0f);
    }
  }
}

// A square grid of (n+1)^2 vertices: an open disk with one boundary loop.
Mesh grid(int n) {
  Mesh m;
  for (int y = 0; y <= n; ++y)
    for (int x = 0; x <= n; ++x) m.positions.push_back(Vec3f(float(x), float(y), 0));
  auto id = [&](int x, int y) { return std::uint32_t(y * (n + 1) + x); };
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      m.triangles.push_back({id(x, y), id(x + 1, y), id(x + 1, y + 1)});
      m.triangles.push_back({id(x, y), id(x + 1, y + 1), id(x, y + 1)});
    }
  return m;
}

TEST(Halfedge, OpenDiskBoundary) {
  Mesh m = grid(4);
  HalfedgeMesh he(m.vertex_count(), m.triangles);
  const TopologyReport& r = he.report();
  EXPECT_EQ(r.boundary_loops, 1u);
  EXPECT_EQ(r.boundary_edges, 16u);
  EXPECT_EQ(r.euler_characteristic, 1);
  ASSERT_TRUE(r.genus.has_value());
  EXPECT_EQ(*r.genus, 0);
  auto loops = he.boundary_loops();
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0].size(), 16u);
  std::set<std::uint32_t> unique(loops[0].begin(), loops[0].end());
  EXPECT_EQ(unique.size(), 16u);
  // A corner vertex (0,0) has the open fan (1,0) -> (1,1) -> (0,1), counter-clockwise.
  EXPECT_TRUE(he.is_boundary_vertex(0));
  std::vector<std::uint32_t> ring = he.one_ring(0);
  EXPECT_EQ(ring, (std::vector<std::uint32_t>{1, 6, 5}));
  // An interior vertex has a closed ring of six.
  EXPECT_FALSE(he.is_boundary_vertex(6));
  EXPECT_EQ(he.one_ring(6).size(), 6u);
  for (std::uint32_t v = 0; v < m.vertex_count(); ++v) EXPECT_TRUE(he.is_manifold_vertex(v));
}

TEST(Halfedge, CountsComponentsAndUnreferencedVertices) {
  Mesh a = make_icosphere(0);
  Mesh b = make_icosphere(0);
  Mesh m = a;
  std::uint32_t offset = std::uint32_t(m.vertex_count());
  for (const Vec3f& p : b.positions) m.positions.push_back(p + Vec3f(5, 0, 0));
  for (Tri t : b.triangles) m.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  m.positions.push_back(Vec3f(9, 9, 9));  // isolated
  HalfedgeMesh he(m.vertex_count(), m.triangles);
  const TopologyReport& r = he.report();
  EXPECT_EQ(r.components, 2u);
  EXPECT_EQ(r.unreferenced_vertices, 1u);
  EXPECT_EQ(r.euler_characteristic, 4);
  EXPECT_FALSE(r.genus.has_value());  // genus is per component
}

TEST(Halfedge, DetectsNonManifoldEdgeAndVertex) {
  // Three triangles on one edge (0,1).
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  m.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  HalfedgeMesh he(m.vertex_count(), m.triangles);
  EXPECT_EQ(he.report().non_manifold_edges, 1u);
  EXPECT_FALSE(he.report().is_manifold());

  // Two tetrahedra-like fans touching at one vertex (bow tie): vertex 0 is non-manifold.
  Mesh bow;
  bow.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}};
  bow.triangles = {{0, 1, 2}, {0, 3, 4}};
  HalfedgeMesh he2(bow.vertex_count(), bow.triangles);
  EXPECT_EQ(he2.report().non_manifold_vertices, 1u);
  EXPECT_FALSE(he2.is_manifold_vertex(0));
  EXPECT_EQ(he2.report().boundary_loops, 2u);
}

TEST(Halfedge, DetectsOrientationConflict) {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  m.triangles = {{0, 1, 2}, {1, 2, 3}};  // both run 1 -> 2
  HalfedgeMesh he(m.vertex_count(), m.triangles);
  EXPECT_EQ(he.report().orientation_conflicts, 1u);
  EXPECT_FALSE(he.report().is_oriented());
  EXPECT_EQ(he.report().components, 1u);
}

TEST(Halfedge, TorusHasGenusOne) {
  // A torus as a wrapped grid.
  const int nu = 12, nv = 8;
  Mesh m;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      float u = 2 * 3.14159265f * i / nu, v = 2 * 3.14159265f * j / nv;
      m.positions.push_back(Vec3f((2 + std::cos(v)) * std::cos(u), (2 + std::cos(v)) * std::sin(u), std::sin(v)));
    }
  auto id = [&](int i, int j) { return std::uint32_t((i % nu) * nv + (j % nv)); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  HalfedgeMesh he(m.vertex_count(), m.triangles);
  EXPECT_EQ(he.report().euler_characteristic, 0);
  ASSERT_TRUE(he.report().genus.has_value());
  EXPECT_EQ(*he.report().genus, 1);
}

}  // namespace
}  // namespace boneless
