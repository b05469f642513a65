// Weighted farthest-point sampling of marker vertices on the surface (edge-graph geodesics,
// Dijkstra). The dissertation (chapter 6, "marker placement") places markers by hand at bony
// landmarks and extremities; this picks vertices with the same intent automatically.
#include "offline/markers/marker_suggest.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "core/error.h"

namespace boneless::markers {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Undirected edge graph in compressed rows (each edge once per direction, sorted, no repeats).
struct Graph {
  std::vector<std::uint32_t> offsets, adj;
  std::vector<double> len;
};

Graph build_graph(std::span<const Vec3f> pos, std::span<const Tri> tris) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  edges.reserve(tris.size() * 6);
  for (const Tri& t : tris)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      if (a == b) continue;
      edges.push_back({a, b});
      edges.push_back({b, a});
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  Graph g;
  g.offsets.assign(pos.size() + 1, 0);
  for (const auto& e : edges) ++g.offsets[e.first + 1];
  for (std::size_t i = 0; i < pos.size(); ++i) g.offsets[i + 1] += g.offsets[i];
  g.adj.resize(edges.size());
  g.len.resize(edges.size());
  for (std::size_t i = 0; i < edges.size(); ++i) {
    g.adj[i] = edges[i].second;
    g.len[i] = (pos[edges[i].first] - pos[edges[i].second]).cast<double>().norm();
  }
  return g;
}

// Lowers dist[] by Dijkstra from `sources` (dist 0); only improvements propagate, so repeated
// calls maintain the distance to the nearest source of all calls.
void dijkstra(const Graph& g, std::span<const std::uint32_t> sources, std::vector<double>& dist) {
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
  for (std::uint32_t s : sources) {
    dist[s] = 0;
    q.push({0.0, s});
  }
  while (!q.empty()) {
    auto [d, v] = q.top();
    q.pop();
    if (d > dist[v]) continue;
    for (std::uint32_t e = g.offsets[v]; e < g.offsets[v + 1]; ++e) {
      const double nd = d + g.len[e];
      const std::uint32_t w = g.adj[e];
      if (nd < dist[w]) {
        dist[w] = nd;
        q.push({nd, w});
      }
    }
  }
}

}  // namespace

std::vector<std::uint32_t> suggest_marker_vertices(std::span<const Vec3f> positions, std::span<const Tri> triangles,
                                                   const SuggestOptions& options) {
  if (options.count == 0) return {};
  if (triangles.empty()) throw InputError("", "", "cannot suggest markers: the mesh has no triangles");
  const std::size_t n = positions.size();
  const Graph g = build_graph(positions, triangles);

  // Largest component by triangle count (components by BFS on the edge graph).
  std::vector<std::uint32_t> comp(n, kInvalidIndex);
  std::uint32_t ncomp = 0;
  std::vector<std::uint32_t> stack;
  for (std::uint32_t s = 0; s < n; ++s) {
    if (comp[s] != kInvalidIndex || g.offsets[s] == g.offsets[s + 1]) continue;
    comp[s] = ncomp;
    stack.assign(1, s);
    while (!stack.empty()) {
      const std::uint32_t v = stack.back();
      stack.pop_back();
      for (std::uint32_t e = g.offsets[v]; e < g.offsets[v + 1]; ++e)
        if (comp[g.adj[e]] == kInvalidIndex) comp[g.adj[e]] = ncomp, stack.push_back(g.adj[e]);
    }
    ++ncomp;
  }
  std::vector<std::size_t> comp_tris(ncomp, 0);
  for (const Tri& t : triangles) ++comp_tris[comp[t[0]]];
  const std::uint32_t main = std::uint32_t(std::max_element(comp_tris.begin(), comp_tris.end()) - comp_tris.begin());
  std::vector<std::uint32_t> members;
  for (std::uint32_t v = 0; v < n; ++v)
    if (comp[v] == main) members.push_back(v);
  if (members.size() < options.count)
    throw InputError("", "", "cannot suggest " + std::to_string(options.count) + " markers: the largest surface part has " +
                                 std::to_string(members.size()) + " vertices");

  // Extremity: geodesic distance from the vertex nearest the component's area centroid.
  Vec3d centroid = Vec3d::Zero();
  double area = 0;
  std::vector<Vec3d> vnormal(n, Vec3d::Zero());
  for (const Tri& t : triangles) {
    const Vec3d a = positions[t[0]].cast<double>(), b = positions[t[1]].cast<double>(), c = positions[t[2]].cast<double>();
    const Vec3d cr = (b - a).cross(c - a);
    for (int k = 0; k < 3; ++k) vnormal[t[k]] += cr;
    if (comp[t[0]] != main) continue;
    centroid += 0.5 * cr.norm() * (a + b + c) / 3.0;
    area += 0.5 * cr.norm();
  }
  centroid = area > 0 ? Vec3d(centroid / area) : positions[members[0]].cast<double>();
  std::uint32_t centre = members[0];
  double best = kInf;
  for (std::uint32_t v : members) {
    const double d = (positions[v].cast<double>() - centroid).squaredNorm();
    if (d < best) best = d, centre = v;
  }
  std::vector<double> from_centre(n, kInf);
  dijkstra(g, std::span<const std::uint32_t>(&centre, 1), from_centre);
  double max_geo = 0;
  for (std::uint32_t v : members) max_geo = std::max(max_geo, from_centre[v]);

  // Curvature: mean normal deviation over the one-ring, normalised by its 95th percentile.
  for (Vec3d& nv : vnormal)
    if (nv.norm() > 0) nv.normalize();
  std::vector<double> curv(n, 0.0);
  for (std::uint32_t v : members) {
    double sum = 0;
    const std::uint32_t deg = g.offsets[v + 1] - g.offsets[v];
    for (std::uint32_t e = g.offsets[v]; e < g.offsets[v + 1]; ++e) sum += 1.0 - vnormal[v].dot(vnormal[g.adj[e]]);
    curv[v] = deg ? sum / deg : 0.0;
  }
  std::vector<double> sorted;
  for (std::uint32_t v : members) sorted.push_back(curv[v]);
  std::sort(sorted.begin(), sorted.end());
  const double p95 = sorted[std::min(sorted.size() - 1, std::size_t(0.95 * double(sorted.size())))];

  std::vector<double> weight(n, 0.0);
  for (std::uint32_t v : members) {
    const double e = max_geo > 0 ? from_centre[v] / max_geo : 0.0;
    const double c = p95 > 0 ? std::min(1.0, curv[v] / p95) : 0.0;
    weight[v] = 1.0 + options.extremity_weight * e + options.curvature_weight * c;
  }

  // Farthest-point sampling: first the best-scored extremity, then argmax of distance * weight.
  std::vector<std::uint32_t> chosen;
  std::vector<double> dist(n, kInf);
  std::vector<std::uint8_t> taken(n, 0);
  auto pick = [&](auto&& score) {
    std::uint32_t arg = kInvalidIndex;
    double top = -1;
    for (std::uint32_t v : members) {
      if (taken[v]) continue;
      const double s = score(v);
      if (s > top) top = s, arg = v;
    }
    return arg;
  };
  std::uint32_t first = pick([&](std::uint32_t v) { return from_centre[v] * weight[v]; });
  chosen.push_back(first);
  taken[first] = 1;
  dijkstra(g, std::span<const std::uint32_t>(&first, 1), dist);
  while (chosen.size() < options.count) {
    const std::uint32_t v = pick([&](std::uint32_t u) { return dist[u] * weight[u]; });
    BONELESS_ASSERT(v != kInvalidIndex, "component ran out of vertices");
    chosen.push_back(v);
    taken[v] = 1;
    dijkstra(g, std::span<const std::uint32_t>(&v, 1), dist);
  }
  return chosen;
}

std::vector<std::uint32_t> suggest_markers(const Mesh& mesh, const SuggestOptions& options) {
  const WeldedMesh w = weld(mesh);
  std::vector<std::uint32_t> ids = suggest_marker_vertices(w.positions, w.triangles, options);
  for (std::uint32_t& v : ids) v = w.map.welded_to_file[v];
  return ids;
}

std::vector<std::string> suggested_marker_names(std::size_t count) {
  const int width = std::max(2, int(std::to_string(count).size()));
  std::vector<std::string> names;
  for (std::size_t i = 0; i < count; ++i) {
    const std::string digits = std::to_string(i + 1);
    names.push_back("M" + std::string(std::size_t(std::max(0, width - int(digits.size()))), '0') + digits);
  }
  return names;
}

}  // namespace boneless::markers
