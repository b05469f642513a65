// The chapter-7 segmentation on shapes built in code: blocks meeting at a concave crease split
// there, convex shapes stay whole, separate components are separate parts, and the
// convexity error (eq. 7.1) is 0 for convex parts.
#include <gtest/gtest.h>

#include <algorithm>

#include "assets/shapes.h"
#include "offline/shuffler/convexity.h"
#include "offline/shuffler/seg_scores.h"
#include "offline/shuffler/segment.h"
#include "test_shapes.h"

namespace boneless::shuffler {
namespace {

double diagonal(const Mesh& m) { return bounding_box(m.positions).diagonal(); }

std::vector<std::uint32_t> all_faces(const Mesh& m) {
  std::vector<std::uint32_t> f(m.triangles.size());
  for (std::uint32_t i = 0; i < f.size(); ++i) f[i] = i;
  return f;
}

// An L: a 4 x 1 x 1 bar along x and a 1 x 3 x 1 bar standing on its first cube.
Mesh make_l(std::vector<std::uint32_t>& truth) {
  std::vector<std::array<int, 3>> cells;
  for (int x = 0; x < 4; ++x) cells.push_back({x, 0, 0});
  for (int y = 1; y < 4; ++y) cells.push_back({0, y, 0});
  Mesh m = test::make_polycube(cells, 4);
  truth.resize(m.triangles.size());
  for (std::size_t f = 0; f < truth.size(); ++f) truth[f] = m.face_labels[f] < 4 ? 0 : 1;
  return m;
}

TEST(Convexity, ConvexPartsHaveZeroError) {
  Mesh sphere = make_icosphere(3);
  EXPECT_LT(convexity_error(sphere.positions, sphere.triangles, all_faces(sphere)).error, 1e-9 * diagonal(sphere));
  Mesh box = test::make_polycube({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, 3);  // a 2 x 2 x 1 slab
  EXPECT_LT(convexity_error(box.positions, box.triangles, all_faces(box)).error, 1e-9 * diagonal(box));
}

TEST(Convexity, AnLIsNotConvex) {
  std::vector<std::uint32_t> truth;
  Mesh l = make_l(truth);
  PartConvexity c = convexity_error(l.positions, l.triangles, all_faces(l));
  EXPECT_GT(c.error, 0.01 * diagonal(l));
  // The notch faces look at the hull's diagonal face from up to 3 units away.
  EXPECT_GT(c.max_distance, 1.0);
  EXPECT_LT(c.max_distance, 3.0 * std::sqrt(2.0) + 1e-6);
}

TEST(Segment, AnLOfTwoBlocksSplitsAtItsCrease) {
  std::vector<std::uint32_t> truth;
  Mesh l = make_l(truth);
  Segmentation s = segment(l.positions, l.triangles);
  ASSERT_EQ(s.labels.size(), l.triangles.size());
  EXPECT_EQ(s.part_count, 2u);
  // The shared corner cube belongs to either bar: score against both readings.
  std::vector<std::uint32_t> other = truth;
  for (std::size_t f = 0; f < other.size(); ++f)
    if (l.face_labels[f] == 0) other[f] = 1;
  EXPECT_LT(std::min(rand_index_error(s.labels, truth), rand_index_error(s.labels, other)), 0.05);
  for (auto& e : convexity_errors(l.positions, l.triangles, s.labels, s.part_count))
    EXPECT_LT(e.error, 0.05 * diagonal(l));
}

TEST(Segment, ConvexShapesStayWhole) {
  Mesh sphere = make_icosphere(3);
  Segmentation s = segment(sphere.positions, sphere.triangles);
  EXPECT_EQ(s.part_count, 1u);
  EXPECT_LT(s.max_error, 1e-3);
  Mesh box = test::make_polycube({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, 4);
  EXPECT_EQ(segment(box.positions, box.triangles).part_count, 1u);
}

TEST(Segment, TwoSeparateBoxesAreTwoParts) {
  Mesh a = test::make_polycube({{0, 0, 0}}, 4);
  Mesh b = test::make_polycube({{3, 0, 0}, {3, 1, 0}}, 4);
  std::vector<std::uint32_t> truth(a.triangles.size(), 0);
  auto offset = static_cast<std::uint32_t>(a.positions.size());
  a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
  for (Tri t : b.triangles) {
    for (auto& v : t) v += offset;
    a.triangles.push_back(t);
    truth.push_back(1);
  }
  Segmentation s = segment(a.positions, a.triangles);
  EXPECT_EQ(s.part_count, 2u);
  EXPECT_DOUBLE_EQ(rand_index_error(s.labels, truth), 0.0);
}

TEST(Segment, DegenerateTrianglesKeepFileOrderAndEmptyMeshIsEmpty) {
  std::vector<std::uint32_t> truth;
  Mesh l = make_l(truth);
  l.triangles.insert(l.triangles.begin() + 5, Tri{0, 0, 1});  // a repeated corner
  Segmentation s = segment(l.positions, l.triangles);
  ASSERT_EQ(s.labels.size(), l.triangles.size());
  EXPECT_EQ(s.part_count, 2u);
  EXPECT_EQ(s.labels[5], s.labels[4]);
  EXPECT_TRUE(segment({}, {}).labels.empty());
}

TEST(Segment, TheGrowingLoopAloneMeetsTheBound) {
  // Without merging and settling, every grown part is within D_max (up to the hull's
  // epsilon and the per-unit sampling, both a fraction of D_max).
  std::vector<std::uint32_t> truth;
  Mesh l = make_l(truth);
  SegmentOptions opt;
  int rounds = 0;
  std::vector<std::uint32_t> parts = grow_convex_parts(l.positions, l.triangles, opt, &rounds);
  std::size_t count = *std::max_element(parts.begin(), parts.end()) + 1;
  EXPECT_GE(count, 2u);
  EXPECT_GE(rounds, 1);
  for (auto& e : convexity_errors(l.positions, l.triangles, parts, count))
    EXPECT_LT(e.error, 2 * opt.dmax * diagonal(l));
}

}  // namespace
}  // namespace boneless::shuffler
