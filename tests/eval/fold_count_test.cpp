// The fold counter (eval/fold_count.h) and the tests' own judge (support/fold_judge.h) on
// hand-built folds whose truth comes from the geometry alone: nothing counts under rigid motions,
// a non-uniform stretch, smooth bends, a 180-degree twist or dimples; a vertex dragged past its
// ring in a plane, or pushed through a sphere, inverts exactly the turned triangles; a collapsed
// triangle counts; degenerate rest triangles never count; a flap folded over as a whole is seen
// only at its crease (a known limit).
#include <gtest/gtest.h>

#include <cmath>

#include "assets/shapes.h"
#include "eval/fold_count.h"
#include "support/fold_judge.h"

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


// Hand-built folds, each with its truth computed from the geometry alone, judged by both the
// product's counter and the tests' own (tests/support/fold_judge.h).
struct Judged {
  std::vector<std::uint32_t> product, judge;
};

Judged judge_both(std::span<const Vec3f> rest, std::span<const Vec3f> deformed, std::span<const Tri> tris) {
  return {FoldCounter(rest, tris).inverted(deformed), test::inverted_by_neighbour_vote(rest, deformed, tris)};
}

// A flat n x m grid in the z = 0 plane, two triangles per cell, counter-clockwise from +z.
struct Grid {
  int nx = 0, ny = 0;
  std::vector<Vec3f> p;
  std::vector<Tri> tris;
  std::uint32_t id(int i, int j) const { return std::uint32_t(j * (nx + 1) + i); }
};

Grid make_grid(int nx, int ny) {
  Grid g;
  g.nx = nx, g.ny = ny;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) g.p.push_back(Vec3f(float(i), float(j), 0));
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      g.tris.push_back({g.id(i, j), g.id(i + 1, j), g.id(i + 1, j + 1)});
      g.tris.push_back({g.id(i, j), g.id(i + 1, j + 1), g.id(i, j + 1)});
    }
  return g;
}

// Triangles whose signed area seen from +z is negative: the truth for a grid moved in its plane.
std::vector<std::uint32_t> turned_in_plane(const Grid& g, std::span<const Vec3f> p) {
  std::vector<std::uint32_t> out;
  for (std::uint32_t f = 0; f < g.tris.size(); ++f) {
    const Vec3f a = p[g.tris[f][0]], b = p[g.tris[f][1]], c = p[g.tris[f][2]];
    if ((b - a).cross(c - a).z() < 0) out.push_back(f);
  }
  return out;
}

// Dragged 2.5 cells, past its ring's far side: the turned triangles are the truth, and a triangle
// that does not touch the dragged vertex is not one (a Kabsch fit of each triangle's 6 nearby
// points, the counter before 2026-12-21, also flagged cell (5, 4)'s upper triangle).
TEST(FoldCount, VertexDraggedFarPastItsRingFlagsNoUntouchedTriangle) {
  const Grid g = make_grid(8, 8);
  std::vector<Vec3f> p = g.p;
  p[g.id(4, 4)].x() += 2.5f;
  const auto truth = turned_in_plane(g, p);
  ASSERT_EQ(truth.size(), 2u);
  const Judged j = judge_both(g.p, p, g.tris);
  EXPECT_EQ(j.product, truth);
  EXPECT_EQ(j.judge, truth);
}

// Icosphere vertices pushed through the sphere's centre to the far side: each fan is turned inside
// out. Truth: the triangles whose normal points toward the centre (the sphere is centred at the
// origin, so that is normal . centroid < 0). The counter before 2026-12-21 found 2 of these 17.
TEST(FoldCount, VerticesPushedThroughASphereInvertTheirFans) {
  const Mesh m = make_icosphere(3);
  std::vector<Vec3f> p = m.positions;
  for (std::uint32_t v : {5u, 77u, 300u}) p[v] *= -0.5f;
  std::vector<std::uint32_t> truth;
  for (std::uint32_t f = 0; f < m.triangles.size(); ++f) {
    const Tri& t = m.triangles[f];
    const Vec3f n = (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]);
    if (n.dot(p[t[0]] + p[t[1]] + p[t[2]]) < 0) truth.push_back(f);
  }
  ASSERT_EQ(truth.size(), 17u);  // the three fans: 5 + 6 + 6 triangles
  const Judged j = judge_both(m.positions, p, m.triangles);
  EXPECT_EQ(j.product, truth);
  EXPECT_EQ(j.judge, truth);
}

// The same vertices pushed in to 70 % and 40 % of the radius: dimples, not folds (every normal
// still points away from the centre).
TEST(FoldCount, DimplesAreNotFolds) {
  const Mesh m = make_icosphere(3);
  for (float depth : {0.7f, 0.4f}) {
    std::vector<Vec3f> p = m.positions;
    for (std::uint32_t v : {5u, 77u, 300u}) p[v] *= depth;
    for (const Tri& t : m.triangles)
      ASSERT_GT((p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]).dot(p[t[0]] + p[t[1]] + p[t[2]]), 0.0f);
    const Judged j = judge_both(m.positions, p, m.triangles);
    EXPECT_TRUE(j.product.empty()) << "depth " << depth << ": " << j.product.size();
    EXPECT_TRUE(j.judge.empty()) << "depth " << depth << ": " << j.judge.size();
  }
}

// A capsule bent 170 degrees and one twisted 180 degrees about its axis (a forearm turned over):
// articulation, not folds.
TEST(FoldCount, CapsuleBentByOneSeventyOrTwistedByOneEightyFoldsNothing) {
  const Mesh m = make_capsule(0.2f, 2.0f, 24, 40, 6);
  float lo = 1e9f, hi = -1e9f;
  for (const Vec3f& v : m.positions) lo = std::min(lo, v.y()), hi = std::max(hi, v.y());
  std::vector<Vec3f> bent, twisted;
  for (const Vec3f& v : m.positions) {
    const float s = (v.y() - lo) / (hi - lo);
    bent.push_back(Eigen::AngleAxisf(2.967f * s, Vec3f::UnitZ()) * v);
    twisted.push_back(Eigen::AngleAxisf(3.1416f * s, Vec3f::UnitY()) * v);
  }
  for (const auto* p : {&bent, &twisted}) {
    const Judged j = judge_both(m.positions, *p, m.triangles);
    EXPECT_TRUE(j.product.empty()) << j.product.size();
    EXPECT_TRUE(j.judge.empty()) << j.judge.size();
  }
}

// What no local count sees: a strip two or three cells wide folded 175 degrees back over the grid
// along a crease. Truth (signed area from +z): the whole strip. Inside it every triangle agrees
// with its neighbours, so only triangles at the ends of the crease can be counted; asserted: no
// triangle outside the strip and the crease's column is reported, and most of the strip is missed
// (a known limit, named in README's "Known limits").
TEST(FoldCount, FlapFoldedOverAsAWholeIsSeenOnlyAtItsCrease) {
  for (int width : {2, 3}) {
    const Grid g = make_grid(8, 6);
    const float crease = float(8 - width);
    std::vector<Vec3f> p = g.p;
    const double a = 175.0 * M_PI / 180.0;
    for (std::size_t k = 0; k < p.size(); ++k) {
      const float d = g.p[k].x() - crease;
      if (d > 0) p[k] = Vec3f(crease + d * float(std::cos(a)), g.p[k].y(), d * float(std::sin(a)));
    }
    const auto truth = turned_in_plane(g, p);
    ASSERT_EQ(truth.size(), std::size_t(2 * width * 6));
    const Judged j = judge_both(g.p, p, g.tris);
    for (const auto* found : {&j.product, &j.judge}) {
      for (std::uint32_t f : *found) EXPECT_GE(int(f / 2) % g.nx, int(crease) - 1) << "width " << width << ", triangle " << f;
      EXPECT_LT(found->size(), truth.size() / 4) << "width " << width << ": the flap is seen; update README's limit";
    }
    std::cout << "[ flap " << width << " cell(s) wide, folded 175 deg ] inverted " << truth.size()
              << ", counted " << j.product.size() << " (judge " << j.judge.size() << ")\n";
  }
}

}  // namespace
}  // namespace boneless::eval
