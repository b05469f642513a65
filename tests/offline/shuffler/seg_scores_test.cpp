// Rand Index error and cut discrepancy (Chen et al. 2009) against hand-computed values.
#include <gtest/gtest.h>

#include "offline/shuffler/seg_scores.h"
#include "test_shapes.h"

namespace boneless::shuffler {
namespace {

TEST(SegScores, RandIndexOfIdenticalOrRenamedIsZero) {
  std::vector<std::uint32_t> a = {0, 0, 1, 1, 2, 2, 2};
  std::vector<std::uint32_t> b = {5, 5, 3, 3, 9, 9, 9};
  EXPECT_DOUBLE_EQ(rand_index_error(a, a), 0.0);
  EXPECT_DOUBLE_EQ(rand_index_error(a, b), 0.0);
}

TEST(SegScores, RandIndexCountsDisagreeingPairs) {
  // 4 faces, 6 pairs: (2,3) together in a only; (0,2), (1,2) together in b only.
  std::vector<std::uint32_t> a = {0, 0, 1, 1}, b = {0, 0, 0, 1};
  EXPECT_DOUBLE_EQ(rand_index_error(a, b), 3.0 / 6.0);
  // One segment against all-different: every pair disagrees.
  std::vector<std::uint32_t> one = {0, 0, 0, 0}, all = {0, 1, 2, 3};
  EXPECT_DOUBLE_EQ(rand_index_error(one, all), 1.0);
}

TEST(SegScores, CutDiscrepancyIsZeroForTheSameCutAndGrowsWithDistance) {
  // A 1 x 1 x 6 bar of cubes; cut between cube 2 and 3, or between 3 and 4.
  std::vector<std::array<int, 3>> cells;
  for (int i = 0; i < 6; ++i) cells.push_back({i, 0, 0});
  Mesh bar = test::make_polycube(cells, 2);
  std::vector<std::uint32_t> cut_a(bar.triangles.size()), cut_b(bar.triangles.size()), cut_c(bar.triangles.size());
  for (std::size_t f = 0; f < bar.triangles.size(); ++f) {
    // The x of the triangle's centroid decides the side.
    float x = (bar.positions[bar.triangles[f][0]].x() + bar.positions[bar.triangles[f][1]].x() +
               bar.positions[bar.triangles[f][2]].x()) / 3;
    cut_a[f] = x < 3.0f;
    cut_b[f] = x < 4.0f;
    cut_c[f] = x < 5.0f;
  }
  EXPECT_DOUBLE_EQ(cut_discrepancy(bar.positions, bar.triangles, cut_a, cut_a), 0.0);
  double one = cut_discrepancy(bar.positions, bar.triangles, cut_a, cut_b);
  double two = cut_discrepancy(bar.positions, bar.triangles, cut_a, cut_c);
  EXPECT_GT(one, 0.0);
  EXPECT_GT(two, 1.5 * one);
  // The cut loops are 1 apart along the bar (edges run along it): DCD = 1 each way, over the
  // mean radius of the bar.
  Vec3d centre(3, 0.5, 0.5);
  double radius_lower = 0.5, radius_upper = 3.6;
  EXPECT_GT(one, 2.0 / radius_upper);
  EXPECT_LT(one, 2.0 / radius_lower);
  (void)centre;
}

}  // namespace
}  // namespace boneless::shuffler
