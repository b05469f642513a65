// The marker suggester: distinct, deterministic, well spread (the weighted farthest-point
// covering bound holds), extremities covered, limited to the main surface part.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <queue>
#include <set>

#include "core/error.h"
#include "assets/humanoid.h"
#include "assets/shapes.h"
#include "offline/markers/marker_suggest.h"

namespace boneless::markers {
namespace {

// Edge-graph geodesic distances from one source, written independently of the suggester.
std::vector<double> geodesic_from(const Mesh& m, std::uint32_t src) {
  std::vector<std::vector<std::pair<std::uint32_t, double>>> adj(m.vertex_count());
  for (const Tri& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = t[k], b = t[(k + 1) % 3];
      double l = (m.positions[a] - m.positions[b]).cast<double>().norm();
      adj[a].push_back({b, l});
      adj[b].push_back({a, l});
    }
  std::vector<double> d(m.vertex_count(), std::numeric_limits<double>::infinity());
  std::priority_queue<std::pair<double, std::uint32_t>, std::vector<std::pair<double, std::uint32_t>>, std::greater<>> q;
  d[src] = 0;
  q.push({0, src});
  while (!q.empty()) {
    auto [dv, v] = q.top();
    q.pop();
    if (dv > d[v]) continue;
    for (auto [w, l] : adj[v])
      if (dv + l < d[w]) d[w] = dv + l, q.push({d[w], w});
  }
  return d;
}

TEST(MarkerSuggest, DistinctDeterministicAndWellSpread) {
  const Mesh sphere = make_icosphere(3);  // 642 vertices, all welded already
  SuggestOptions opt;
  opt.count = 24;
  auto a = suggest_markers(sphere, opt);
  auto b = suggest_markers(sphere, opt);
  ASSERT_EQ(a.size(), 24u);
  EXPECT_EQ(a, b);
  EXPECT_EQ(std::set<std::uint32_t>(a.begin(), a.end()).size(), a.size());
  // Weighted FPS bound: covering radius <= (max weight / min weight) * min pairwise separation,
  // weights within [1, 1 + extremity + curvature].
  std::vector<double> nearest(sphere.vertex_count(), std::numeric_limits<double>::infinity());
  double min_sep = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < a.size(); ++i) {
    auto d = geodesic_from(sphere, a[i]);
    for (std::size_t v = 0; v < d.size(); ++v) nearest[v] = std::min(nearest[v], d[v]);
    for (std::size_t j = 0; j < a.size(); ++j)
      if (j != i) min_sep = std::min(min_sep, d[a[j]]);
  }
  const double cover = *std::max_element(nearest.begin(), nearest.end());
  EXPECT_LE(cover, (1.0 + opt.extremity_weight + opt.curvature_weight) * min_sep + 1e-9);
  // And on a sphere the spread is close to uniform: 24 caps of radius r cover 4 pi when
  // r is about sqrt(4/24) * 1.2; allow a factor of 1.6 over that.
  EXPECT_LT(cover, 1.6 * 1.2 * std::sqrt(4.0 / 24.0));
  EXPECT_GT(min_sep, 0.25 * std::sqrt(4.0 / 24.0));
}

TEST(MarkerSuggest, CoversHumanoidExtremities) {
  const Mesh h = make_humanoid(6000);
  SuggestOptions opt;
  opt.count = 20;
  auto ids = suggest_markers(h, opt);
  ASSERT_EQ(ids.size(), 20u);
  // Head top, finger tips and toes each get a marker within 12 cm (the figure is 1.8 tall).
  for (const char* name : {"HEAD", "LFIN", "RFIN", "LTOE", "RTOE"}) {
    Vec3f at;
    for (const auto& l : humanoid_landmark_points())
      if (l.name == name) at = l.rest;
    float best = 1e9f;
    for (auto v : ids) best = std::min(best, (h.positions[v] - at).norm());
    EXPECT_LT(best, 0.12f) << name;
  }
}

TEST(MarkerSuggest, IgnoresSmallComponentsAndRejectsTooMany) {
  Mesh m = make_icosphere(2, 1.0f);  // 162 vertices
  const Mesh small = make_icosphere(1, 0.1f);  // 42 vertices, far away
  const std::uint32_t off = std::uint32_t(m.vertex_count());
  for (const Vec3f& p : small.positions) m.positions.push_back(p + Vec3f(10, 0, 0));
  for (const Tri& t : small.triangles) m.triangles.push_back({t[0] + off, t[1] + off, t[2] + off});
  SuggestOptions opt;
  opt.count = 30;
  for (auto v : suggest_markers(m, opt)) EXPECT_LT(v, off);
  opt.count = 163;
  EXPECT_THROW(suggest_markers(m, opt), InputError);
  opt.count = 0;
  EXPECT_TRUE(suggest_markers(m, opt).empty());
  EXPECT_THROW(suggest_markers(Mesh{}, SuggestOptions{}), InputError);
}

TEST(MarkerSuggest, FileVerticesOfASplitMeshMapToDistinctWeldedVertices) {
  // Split every vertex of a sphere into one copy per triangle (as a non-indexed file would).
  const Mesh s = make_icosphere(2);
  Mesh split;
  for (const Tri& t : s.triangles) {
    const std::uint32_t base = std::uint32_t(split.positions.size());
    for (int k = 0; k < 3; ++k) split.positions.push_back(s.positions[t[k]]);
    split.triangles.push_back({base, base + 1, base + 2});
  }
  SuggestOptions opt;
  opt.count = 12;
  auto ids = suggest_markers(split, opt);
  std::set<std::tuple<float, float, float>> where;
  for (auto v : ids) where.insert({split.positions[v].x(), split.positions[v].y(), split.positions[v].z()});
  EXPECT_EQ(where.size(), ids.size());
  EXPECT_EQ(suggested_marker_names(3), (std::vector<std::string>{"M01", "M02", "M03"}));
  EXPECT_EQ(suggested_marker_names(120)[119], "M120");
}

}  // namespace
}  // namespace boneless::markers
