// The local-frame fold counter: nothing counts under rigid motions, smooth bends or a
// non-uniform stretch; a vertex pushed through the surface inverts exactly the triangles around
// it; a collapsed triangle counts; degenerate rest triangles never count.
#include <gtest/gtest.h>

#include <cmath>

#include "assets/shapes.h"
#include "eval/fold_count.h"

namespace boneless::eval {
namespace {

TEST(FoldCount, RigidMotionAndStretchFoldNothing) {
  const Mesh m = make_icosphere(3);
  const FoldCounter fc(m.positions, m.triangles);
  const Eigen::Matrix3f r = Eigen::AngleAxisf(2.5f, Vec3f(1, 2, 3).normalized()).toRotationMatrix();
  std::vector<Vec3f> p;
  for (const Vec3f& v : m.positions) p.push_back(r * v + Vec3f(4, -1, 2));
  EXPECT_TRUE(fc.inverted(p).empty());
  for (Vec3f& v : p) v = Vec3f(3 * v.x(), 0.5f * v.y(), v.z());
  EXPECT_TRUE(fc.inverted(p).empty());
}

TEST(FoldCount, CapsuleBentByNinetyDegreesFoldsNothing) {
  const Mesh m = make_capsule(0.2f, 2.0f, 24, 40, 6);
  const FoldCounter fc(m.positions, m.triangles);
  // Bend about the z axis along y: angle grows linearly with height (a smooth articulated bend).
  std::vector<Vec3f> p;
  float lo = 1e9f, hi = -1e9f;
  for (const Vec3f& v : m.positions) lo = std::min(lo, v.y()), hi = std::max(hi, v.y());
  for (const Vec3f& v : m.positions) {
    const float a = 1.5708f * (v.y() - lo) / (hi - lo);
    p.push_back(Eigen::AngleAxisf(a, Vec3f::UnitZ()) * v);
  }
  EXPECT_TRUE(fc.inverted(p).empty());
}

TEST(FoldCount, VertexDraggedPastItsRingInvertsExactlyTheTurnedTriangles) {
  // A flat 8 x 8 grid; one interior vertex dragged 1.6 cells along +x, over its neighbour. The
  // triangles whose signed area in the plane turned negative are the inverted ones.
  const int n = 8;
  std::vector<Vec3f> rest;
  std::vector<Tri> tris;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) rest.push_back(Vec3f(float(i), float(j), 0));
  auto id = [&](int i, int j) { return std::uint32_t(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      tris.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      tris.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  const FoldCounter fc(rest, tris);
  std::vector<Vec3f> p = rest;
  p[id(4, 4)].x() += 1.6f;
  std::vector<std::uint32_t> expected;
  for (std::uint32_t f = 0; f < tris.size(); ++f) {
    const Vec3f a = p[tris[f][0]], b = p[tris[f][1]], c = p[tris[f][2]];
    if ((b - a).cross(c - a).z() < 0) expected.push_back(f);
  }
  ASSERT_FALSE(expected.empty());
  EXPECT_EQ(fc.inverted(p), expected);
}

TEST(FoldCount, CollapsedTriangleCountsDegenerateRestDoesNot) {
  const std::vector<Vec3f> rest = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}};
  const std::vector<Tri> tris = {{0, 1, 2}, {0, 1, 3}};  // the second is degenerate (collinear)
  const FoldCounter fc(rest, tris);
  std::vector<Vec3f> p = rest;
  EXPECT_TRUE(fc.inverted(p).empty());
  p[2] = Vec3f(0.5f, 0, 0);  // the first collapses onto its base
  const auto inv = fc.inverted(p);
  ASSERT_EQ(inv.size(), 1u);
  EXPECT_EQ(inv[0], 0u);
}

}  // namespace
}  // namespace boneless::eval
