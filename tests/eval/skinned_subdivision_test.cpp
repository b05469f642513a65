// Skinned midpoint subdivision (eval/skinned_subdivision.h) on the bending capsule: the same
// connectivity as assets::subdivide_midpoint (an implementation of its own), midpoints halfway
// in the rest pose, weights that are the ends' mean, and a subdivided character whose skinned
// pose matches the coarse one's: each coarse vertex lands where it did, each midpoint between
// two ends of equal weights halfway between their skinned positions.
#include <gtest/gtest.h>

#include "assets/shapes.h"
#include "eval/gltf_skinning.h"
#include "eval/skinned_subdivision.h"
#include "support/bending_capsule.h"

namespace boneless::eval {
namespace {

TEST(SkinnedSubdivision, ConnectivityIsTheMidpointSubdivisions) {
  const GltfAsset a = test::bending_capsule(60);
  const GltfAsset s = subdivide_skinned(a);
  const Mesh want = subdivide_midpoint(a.mesh);
  ASSERT_EQ(s.mesh.positions.size(), want.positions.size());
  ASSERT_EQ(s.mesh.triangles, want.triangles);
  for (std::size_t v = 0; v < want.positions.size(); ++v) EXPECT_EQ(s.mesh.positions[v], want.positions[v]) << v;
  EXPECT_EQ(s.joints.size(), s.mesh.vertex_count());
  EXPECT_EQ(s.weights.size(), s.mesh.vertex_count());
  int times = 0;
  const GltfAsset big = subdivide_skinned_to(a, 4 * a.mesh.vertex_count(), &times);
  EXPECT_EQ(times, 2);
  EXPECT_GE(big.mesh.vertex_count(), 4 * a.mesh.vertex_count());
  EXPECT_EQ(big.mesh.triangle_count(), 16 * a.mesh.triangle_count());
}

TEST(SkinnedSubdivision, MidpointWeightsAreTheEndsMean) {
  const GltfAsset a = test::bending_capsule(60);
  const GltfAsset s = subdivide_skinned(a);
  // Find each midpoint's ends from the rest positions: the edge whose mean it is.
  std::size_t checked = 0;
  for (const Tri& t : a.mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t p = t[std::size_t(k)], q = t[std::size_t((k + 1) % 3)];
      const Vec3f mid = 0.5f * (a.mesh.positions[p] + a.mesh.positions[q]);
      for (std::size_t v = a.mesh.vertex_count(); v < s.mesh.vertex_count(); ++v) {
        if (s.mesh.positions[v] != mid) continue;
        // The capsule's joint lists are {0, 1}: weight of joint j at vertex v.
        auto weight = [](const GltfAsset& g, std::size_t v, std::uint16_t j) {
          float w = 0;
          for (int i = 0; i < 4; ++i)
            if (g.joints[v][std::size_t(i)] == j) w += g.weights[v][std::size_t(i)];
          return w;
        };
        for (std::uint16_t j : {std::uint16_t(0), std::uint16_t(1)})
          EXPECT_NEAR(weight(s, v, j), 0.5f * (weight(a, p, j) + weight(a, q, j)), 1e-6f) << v;
        ++checked;
        break;
      }
    }
  EXPECT_EQ(checked, 3 * a.mesh.triangle_count());
}

TEST(SkinnedSubdivision, TheDenseCharacterMovesWithTheCoarseOne) {
  const GltfAsset a = test::bending_capsule(60);
  const GltfAsset s = subdivide_skinned(subdivide_skinned(a));
  const SkinnedCharacter coarse(a), dense(s);
  const std::vector<Vec3f> pc = coarse.pose(0, 1.0), pd = dense.pose(0, 1.0);
  for (std::size_t v = 0; v < a.mesh.vertex_count(); ++v) EXPECT_LT((pd[v] - pc[v]).norm(), 1e-5f) << v;
  // Below the blend (y < 0.7) and above it (y > 1.3) all weights agree: a midpoint there is
  // the mean of its ends' poses, so the dense pose is the coarse one's piecewise-linear refinement.
  const GltfAsset once = subdivide_skinned(a);
  const SkinnedCharacter one(once);
  const std::vector<Vec3f> p1 = one.pose(0, 1.0);
  std::size_t rigid = 0, moved = 0;
  for (const Tri& t : a.mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t p = t[std::size_t(k)], q = t[std::size_t((k + 1) % 3)];
      const float y0 = a.mesh.positions[p].y(), y1 = a.mesh.positions[q].y();
      if (!((y0 < 0.7f && y1 < 0.7f) || (y0 > 1.3f && y1 > 1.3f))) continue;
      const Vec3f mid = 0.5f * (a.mesh.positions[p] + a.mesh.positions[q]);
      for (std::size_t v = a.mesh.vertex_count(); v < once.mesh.vertex_count(); ++v)
        if (once.mesh.positions[v] == mid) {
          EXPECT_LT((p1[v] - 0.5f * (pc[p] + pc[q])).norm(), 1e-5f) << v;
          ++rigid;
          moved += (p1[v] - mid).norm() > 0.1f;
          break;
        }
    }
  EXPECT_GT(rigid, 1000u);
  EXPECT_GT(moved, 300u);  // the bent half did move
}

}  // namespace
}  // namespace boneless::eval
