// The incremental hull: contains its points, exact on a cube, undo restores it exactly.
#include <gtest/gtest.h>

#include <random>

#include "offline/shuffler/convex_hull.h"

namespace boneless::shuffler {
namespace {

// Every point is inside (within tol) and every face's neighbours point back.
void expect_valid(const ConvexHull& h, const std::vector<Vec3d>& pts, double tol) {
  for (const Vec3d& p : pts) EXPECT_LE(h.max_plane_distance(p), tol);
  const auto& f = h.faces();
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (!f[i].alive) continue;
    for (int k = 0; k < 3; ++k) {
      std::uint32_t g = f[i].nb[k];
      ASSERT_LT(g, f.size());
      ASSERT_TRUE(f[g].alive);
      bool back = false;
      for (int m = 0; m < 3; ++m)
        back |= f[g].nb[m] == i && f[g].v[m] == f[i].v[(k + 1) % 3] && f[g].v[(m + 1) % 3] == f[i].v[k];
      EXPECT_TRUE(back) << "face " << i << " edge " << k;
    }
  }
}

TEST(ConvexHull, CubeHasItsAreaAndVolume) {
  std::vector<Vec3d> pts;
  for (int i = 0; i < 8; ++i) pts.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  pts.emplace_back(0.5, 0.5, 0.5);  // inside: ignored
  ConvexHull h(1e-12);
  ASSERT_TRUE(h.build(pts));
  EXPECT_NEAR(h.volume(), 1.0, 1e-12);
  EXPECT_NEAR(h.area(), 6.0, 1e-12);
  EXPECT_NEAR((h.centroid() - Vec3d(0.5, 0.5, 0.5)).norm(), 0.0, 1e-12);
  expect_valid(h, pts, 1e-12);
  // From the centre along +x the boundary is 0.5 away, through a face of the x = 1 side.
  std::uint32_t exit = kInvalidIndex;
  EXPECT_NEAR(h.exit_distance(Vec3d(0.5, 0.5, 0.5), Vec3d::UnitX(), &exit), 0.5, 1e-12);
  ASSERT_NE(exit, kInvalidIndex);
  EXPECT_NEAR(h.faces()[exit].normal.x(), 1.0, 1e-12);
}

TEST(ConvexHull, RandomPointsAreInsideAndUndoIsExact) {
  std::mt19937 rng(7);
  std::normal_distribution<double> nd;
  std::vector<Vec3d> pts;
  for (int i = 0; i < 3000; ++i) pts.emplace_back(nd(rng), nd(rng), nd(rng));
  ConvexHull h(1e-12);
  ASSERT_TRUE(h.init_tetrahedron(Vec3d(0, 0, 0), Vec3d(0.1, 0, 0), Vec3d(0, 0.1, 0), Vec3d(0, 0, 0.1)));
  std::vector<Vec3d> inside = {Vec3d(0, 0, 0), Vec3d(0.1, 0, 0), Vec3d(0, 0.1, 0), Vec3d(0, 0, 0.1)};
  for (std::size_t i = 0; i < pts.size(); i += 3) {
    double volume = h.volume(), area = h.area();
    std::size_t faces = h.faces().size(), alive = h.alive_count();
    h.begin_tentative();
    for (int k = 0; k < 3; ++k) h.insert(pts[(i * 7 + k * 11) % pts.size()] * 1.5);
    h.rollback();
    EXPECT_EQ(h.faces().size(), faces);
    EXPECT_EQ(h.alive_count(), alive);
    EXPECT_DOUBLE_EQ(h.volume(), volume);
    EXPECT_DOUBLE_EQ(h.area(), area);
    h.begin_tentative();
    for (std::size_t k = i; k < std::min(i + 3, pts.size()); ++k) {
      h.insert(pts[k]);
      inside.push_back(pts[k]);
    }
    h.commit();
    h.compact();
  }
  expect_valid(h, inside, 1e-9);
  // The same points built at once give the same volume.
  ConvexHull whole(1e-12);
  ASSERT_TRUE(whole.build(inside));
  EXPECT_NEAR(whole.volume(), h.volume(), 1e-9 * whole.volume());
}

TEST(ConvexHull, CoplanarPointsHaveNoHull) {
  std::vector<Vec3d> pts;
  for (int i = 0; i < 20; ++i) pts.emplace_back(i % 5, i / 5, 0.0);
  ConvexHull h(1e-9);
  EXPECT_FALSE(h.build(pts));
  EXPECT_TRUE(h.empty());
}

}  // namespace
}  // namespace boneless::shuffler
