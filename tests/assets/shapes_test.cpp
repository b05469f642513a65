#include "assets/shapes.h"

#include <gtest/gtest.h>

#include <set>

#include "core/halfedge.h"

namespace boneless {
namespace {

void expect_closed_genus0(const Mesh& m) {
  HalfedgeMesh he(m.vertex_count(), m.triangles);
  const TopologyReport& r = he.report();
  EXPECT_TRUE(r.is_closed());
  EXPECT_TRUE(r.is_manifold());
  EXPECT_TRUE(r.is_oriented());
  EXPECT_EQ(r.components, 1u);
  EXPECT_EQ(r.unreferenced_vertices, 0u);
  ASSERT_TRUE(r.genus.has_value());
  EXPECT_EQ(*r.genus, 0);
}

// Outward orientation: the signed volume is positive.
double signed_volume(const Mesh& m) {
  double v = 0;
  for (const Tri& t : m.triangles)
    v += m.positions[t[0]].cast<double>().dot(m.positions[t[1]].cast<double>().cross(m.positions[t[2]].cast<double>()));
  return v / 6.0;
}

TEST(Shapes, Icosphere) {
  for (int s = 0; s <= 4; ++s) {
    Mesh m = make_icosphere(s);
    EXPECT_EQ(m.vertex_count(), 10u * (1u << (2 * s)) + 2u);
    expect_closed_genus0(m);
    EXPECT_GT(signed_volume(m), 0.0);
  }
}

TEST(Shapes, MidpointSubdivisionKeepsTopologyVolumeAndVertexIds) {
  const Mesh base = make_capsule(0.5f, 2.0f, 12, 4, 3);
  const Mesh m = subdivide_midpoint(base);
  // V' = V + E, F' = 4F; for a closed mesh E = 3F / 2.
  EXPECT_EQ(m.triangle_count(), 4 * base.triangle_count());
  EXPECT_EQ(m.vertex_count(), base.vertex_count() + 3 * base.triangle_count() / 2);
  expect_closed_genus0(m);
  // The surface is the same piecewise-linear surface: volume and original vertices unchanged.
  EXPECT_NEAR(signed_volume(m), signed_volume(base), 1e-5 * signed_volume(base));
  for (std::size_t v = 0; v < base.vertex_count(); ++v) EXPECT_EQ(m.positions[v], base.positions[v]);
  // An open mesh: boundary edges are split too, the boundary loop doubles its vertex count.
  Mesh open = base;
  open.triangles.pop_back();
  const Mesh o = subdivide_midpoint(open);
  HalfedgeMesh he(o.vertex_count(), o.triangles);
  EXPECT_EQ(he.report().boundary_loops, 1u);
  EXPECT_TRUE(he.report().is_manifold());
}

TEST(Shapes, Capsule) {
  for (int caps : {0, 1, 4}) {
    Mesh m = make_capsule(0.5f, 2.0f, 16, 6, caps);
    expect_closed_genus0(m);
    EXPECT_GT(signed_volume(m), 0.0);
    BoundingBox box = bounding_box(m.positions);
    EXPECT_NEAR(box.max.y(), caps > 0 ? 2.5f : 2.0f, 1e-5f);
  }
}

TEST(Shapes, HumanoidIsClosedManifoldGenusZeroOfRequestedSize) {
  for (std::size_t target : {5000u, 20000u}) {
    Mesh m = make_humanoid(target);
    expect_closed_genus0(m);
    EXPECT_GT(signed_volume(m), 0.0);
    EXPECT_NEAR(double(m.vertex_count()), double(target), 0.15 * double(target));
    BoundingBox box = bounding_box(m.positions);
    EXPECT_NEAR(box.max.y() - box.min.y(), 1.8f, 0.05f);
    EXPECT_NEAR(box.min.y(), 0.0f, 0.03f);
    // No degenerate triangles: every triangle has a measurable area.
    float min_area = 1e9f;
    for (float a : face_areas(m.positions, m.triangles)) min_area = std::min(min_area, a);
    EXPECT_GT(min_area, 0.0f);
  }
}

TEST(Shapes, HumanoidIsDeterministic) {
  Mesh a = make_humanoid(5000), b = make_humanoid(5000);
  ASSERT_EQ(a.vertex_count(), b.vertex_count());
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.triangles, b.triangles);
}

TEST(Shapes, HumanoidLandmarksAreDistinctNamedVertices) {
  Mesh m = make_humanoid(5000);
  auto marks = humanoid_landmarks(m);
  EXPECT_EQ(marks.size(), 40u);
  std::set<std::string> names;
  std::set<std::uint32_t> vertices;
  for (auto& [name, v] : marks) {
    names.insert(name);
    vertices.insert(v);
    EXPECT_LT(v, m.vertex_count());
  }
  EXPECT_EQ(names.size(), marks.size());
  EXPECT_EQ(vertices.size(), marks.size());
  EXPECT_TRUE(names.count("LTOE") && names.count("RFIN") && names.count("HEAD"));
}

}  // namespace
}  // namespace boneless
