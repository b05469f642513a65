// Princeton Segmentation Benchmark scores (Chen et al. 2009, sections 4.1-4.3): Rand Index
// error from the contingency table, cut discrepancy by multi-source Dijkstra over mesh edges.
#include "offline/shuffler/seg_scores.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <unordered_map>

#include "core/error.h"

namespace boneless::shuffler {
namespace {

double pairs(double n) { return n * (n - 1) / 2; }

struct Edge {
  std::uint32_t a, b, fa, fb;
  double length;
};

std::vector<Edge> interior_edges(std::span<const Vec3f> positions, std::span<const Tri> triangles) {
  std::unordered_map<std::uint64_t, std::uint32_t> first;
  first.reserve(triangles.size() * 2);
  std::vector<Edge> edges;
  for (std::uint32_t f = 0; f < triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      std::uint32_t u = triangles[f][k], v = triangles[f][(k + 1) % 3];
      if (u == v) continue;
      std::uint64_t key = (std::uint64_t(std::min(u, v)) << 32) | std::max(u, v);
      auto [it, fresh] = first.try_emplace(key, f);
      if (!fresh && it->second != kInvalidIndex) {
        edges.push_back({u, v, it->second, f, (positions[u] - positions[v]).cast<double>().norm()});
        it->second = kInvalidIndex;
      }
    }
  return edges;
}

}  // namespace

double rand_index_error(std::span<const std::uint32_t> a, std::span<const std::uint32_t> b) {
  BONELESS_ASSERT(a.size() == b.size(), "labellings of different meshes");
  const std::size_t n = a.size();
  if (n < 2) return 0;
  std::unordered_map<std::uint32_t, double> ca, cb;
  std::unordered_map<std::uint64_t, double> cab;
  for (std::size_t i = 0; i < n; ++i) {
    ca[a[i]] += 1;
    cb[b[i]] += 1;
    cab[(std::uint64_t(a[i]) << 32) | b[i]] += 1;
  }
  double same_a = 0, same_b = 0, same_both = 0;
  for (auto& [k, c] : ca) same_a += pairs(c);
  for (auto& [k, c] : cb) same_b += pairs(c);
  for (auto& [k, c] : cab) same_both += pairs(c);
  return (same_a + same_b - 2 * same_both) / pairs(static_cast<double>(n));
}

double cut_discrepancy(std::span<const Vec3f> positions, std::span<const Tri> triangles,
                       std::span<const std::uint32_t> a, std::span<const std::uint32_t> b) {
  BONELESS_ASSERT(a.size() == triangles.size() && b.size() == triangles.size(), "labellings of different meshes");
  std::vector<Edge> edges = interior_edges(positions, triangles);
  // Average radius: area-weighted mean distance of the triangles' centroids from the centroid.
  Vec3d centre = Vec3d::Zero();
  double total = 0;
  std::vector<double> area(triangles.size());
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    Vec3d p = positions[triangles[f][0]].cast<double>(), q = positions[triangles[f][1]].cast<double>(),
          r = positions[triangles[f][2]].cast<double>();
    area[f] = 0.5 * (q - p).cross(r - p).norm();
    centre += area[f] * (p + q + r) / 3.0;
    total += area[f];
  }
  if (!(total > 0)) return 0;
  centre /= total;
  double radius = 0;
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    Vec3d c = (positions[triangles[f][0]] + positions[triangles[f][1]] + positions[triangles[f][2]]).cast<double>() / 3.0;
    radius += area[f] * (c - centre).norm();
  }
  radius /= total;
  std::vector<std::vector<std::pair<std::uint32_t, double>>> adj(positions.size());
  for (const Edge& e : edges) {
    adj[e.a].push_back({e.b, e.length});
    adj[e.b].push_back({e.a, e.length});
  }
  auto distances_to_cuts = [&](std::span<const std::uint32_t> labels, bool& any) {
    std::vector<double> d(positions.size(), std::numeric_limits<double>::infinity());
    using Item = std::pair<double, std::uint32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
    any = false;
    for (const Edge& e : edges)
      if (labels[e.fa] != labels[e.fb]) {
        any = true;
        for (std::uint32_t v : {e.a, e.b})
          if (d[v] > 0) {
            d[v] = 0;
            q.push({0.0, v});
          }
      }
    while (!q.empty()) {
      auto [dv, v] = q.top();
      q.pop();
      if (dv > d[v]) continue;
      for (auto [w, len] : adj[v])
        if (dv + len < d[w]) {
          d[w] = dv + len;
          q.push({d[w], w});
        }
    }
    return d;
  };
  auto directed = [&](std::span<const std::uint32_t> from, const std::vector<double>& to_dist) {
    double sum = 0, len = 0;
    for (const Edge& e : edges)
      if (from[e.fa] != from[e.fb]) {
        double da = to_dist[e.a], db = to_dist[e.b];
        if (!std::isfinite(da) || !std::isfinite(db)) continue;  // another component without cuts
        sum += e.length * 0.5 * (da + db);
        len += e.length;
      }
    return len > 0 ? sum / len : 0.0;
  };
  bool any_a = false, any_b = false;
  std::vector<double> da = distances_to_cuts(a, any_a), db = distances_to_cuts(b, any_b);
  if (!any_a && !any_b) return 0;
  if (any_a != any_b) return std::numeric_limits<double>::quiet_NaN();
  return (directed(a, db) + directed(b, da)) / radius;
}

SegScores score_against(std::span<const Vec3f> positions, std::span<const Tri> triangles,
                        std::span<const std::uint32_t> candidate,
                        const std::vector<std::vector<std::uint32_t>>& references) {
  SegScores s;
  for (const auto& ref : references) {
    s.rand_index_error += rand_index_error(candidate, ref);
    double cd = cut_discrepancy(positions, triangles, candidate, ref);
    if (std::isfinite(cd)) {
      s.cut_discrepancy += cd;
      ++s.cut_pairs;
    }
    ++s.references;
  }
  if (s.references) s.rand_index_error /= static_cast<double>(s.references);
  if (s.cut_pairs) s.cut_discrepancy /= static_cast<double>(s.cut_pairs);
  return s;
}

}  // namespace boneless::shuffler
