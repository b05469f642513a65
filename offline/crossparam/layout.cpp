// Common base domain construction, dissertation chapter 3.1.1 (after Kraevoy et al. and Praun
// et al.): pairs of matching paths are added greedily, shortest length sum first, each pair
// legal on both meshes:
//  - intersection: a path runs through free vertices only (vertices on no path and no feature),
//    so it cannot cross an existing path;
//  - cyclical order: both paths leave (and enter) their features in the same sector, i.e. between
//    the same two existing paths, so the rotation of paths around every feature is the same on
//    both meshes;
//  - blocking: the paths first grow a spanning tree of the features (the complement of a tree is
//    one patch, so no feature can land in different patches on the two meshes), and only then
//    split patches by chords between features already on the layout: every split leaves both
//    sides with the same features, which is exactly what the chapter's front propagation tests;
//  - swirls (figure 3.7): a path much longer than the plain shortest distance between its
//    features winds around other paths; such a pair is taken only when no other is left.
// Edges joining two path vertices that are not path edges are split (Steiner vertices,
// figure 3.1 c,d), so every sector has a free vertex and each patch's free vertices stay connected.
#include "offline/crossparam/layout.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <unordered_set>

#include "core/error.h"

namespace boneless::crossparam {
namespace {

constexpr std::uint32_t kNone = kInvalidIndex;
constexpr double kInf = std::numeric_limits<double>::infinity();

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  return std::uint64_t(std::min(a, b)) << 32 | std::max(a, b);
}

// A corner of the layout graph: the sector of feature `feature` that follows path `after`
// counter-clockwise (kNone: the feature has no path yet, its whole one-ring).
struct Corner {
  std::uint32_t feature = kNone;
  std::uint32_t after = kNone;
};

struct Side {
  RefinableMesh* mesh = nullptr;
  std::vector<std::uint32_t> fv;          // feature -> vertex
  std::vector<std::uint32_t> feature_of;  // vertex -> feature or kNone
  std::vector<std::uint32_t> path_of;     // vertex -> layout edge or kNone
  std::unordered_set<std::uint64_t> path_edges;
  std::vector<double> dist;
  std::vector<std::uint32_t> parent, touched;
  std::vector<std::uint32_t> ring;

  bool is_free(std::uint32_t v) const { return feature_of[v] == kNone && path_of[v] == kNone; }
  void grow() {
    const std::size_t n = mesh->vertex_count();
    feature_of.resize(n, kNone);
    path_of.resize(n, kNone);
    dist.resize(n, kInf);
    parent.resize(n, kNone);
  }
  double length(std::uint32_t a, std::uint32_t b) const { return (mesh->position(a) - mesh->position(b)).norm(); }
};

struct Candidate {
  bool swirl = true;
  double cost = kInf;
  Corner from, to;
};

bool better(const Candidate& x, const Candidate& y) {
  if (x.swirl != y.swirl) return !x.swirl;
  return x.cost < y.cost;
}

class Builder {
 public:
  Builder(std::array<RefinableMesh*, 2> meshes, std::array<std::span<const std::uint32_t>, 2> fv,
          const LayoutOptions& options, const std::array<std::string, 2>& names)
      : options_(options), names_(names) {
    n_ = fv[0].size();
    for (int s = 0; s < 2; ++s) {
      Side& side = side_[s];
      side.mesh = meshes[s];
      side.fv.assign(fv[s].begin(), fv[s].end());
      side.grow();
      for (std::uint32_t k = 0; k < n_; ++k) side.feature_of[side.fv[k]] = k;
    }
    adjacent_.assign(n_, {});
    for (int s = 0; s < 2; ++s) {
      double area = 0;
      const RefinableMesh& m = *side_[s].mesh;
      for (const Tri& t : m.triangles())
        area += 0.5 * (m.position(t[1]) - m.position(t[0])).cross(m.position(t[2]) - m.position(t[0])).norm();
      scale_[s] = area > 0 ? std::sqrt(area) : 1.0;
    }
    for (int s = 0; s < 2; ++s) {
      plain_distances(s);
      for (std::uint32_t k = 0; k < n_; ++k) refine_around(s, side_[s].fv[k]);
    }
  }

  Layout run();

 private:
  void plain_distances(int s);
  void refine_around(int s, std::uint32_t v);
  void rotation(int s, std::uint32_t k, std::vector<std::uint32_t>& edges, std::vector<std::size_t>& pos);
  void sector(int s, Corner c, std::vector<std::uint32_t>& out);
  std::vector<Corner> corners_of(std::uint32_t k);
  void dijkstra(int s, Corner c);
  double reach(int s, Corner t, std::uint32_t* last);
  std::vector<std::uint32_t> trace(int s, Corner from, Corner to);
  void consider(Candidate& best, Corner from, Corner to, const std::array<double, 2>& len);
  void insert(const Candidate& c);
  std::vector<std::vector<Corner>> faces();
  std::uint32_t other(std::uint32_t e, std::uint32_t k) const { return edges_[e].a == k ? edges_[e].b : edges_[e].a; }

  LayoutOptions options_;
  std::array<std::string, 2> names_;
  std::size_t n_ = 0;
  std::array<Side, 2> side_;
  std::vector<LayoutEdge> edges_;
  std::vector<std::vector<std::uint32_t>> adjacent_;
  std::array<std::vector<double>, 2> plain_;  // n x n plain shortest distances per mesh
  std::size_t swirl_fallbacks_ = 0;
  std::array<double, 2> scale_{1.0, 1.0};  // sqrt(surface area) per mesh
};

void Builder::plain_distances(int s) {
  Side& side = side_[s];
  plain_[s].assign(n_ * n_, kInf);
  const RefinableMesh& m = *side.mesh;
  std::vector<double> d(m.vertex_count());
  std::vector<std::uint32_t> ring;
  for (std::uint32_t k = 0; k < n_; ++k) {
    std::fill(d.begin(), d.end(), kInf);
    using Item = std::pair<double, std::uint32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
    d[side.fv[k]] = 0;
    q.push({0, side.fv[k]});
    while (!q.empty()) {
      auto [dv, v] = q.top();
      q.pop();
      if (dv > d[v]) continue;
      m.one_ring(v, ring);
      for (std::uint32_t w : ring) {
        const double nd = dv + side.length(v, w);
        if (nd < d[w]) {
          d[w] = nd;
          q.push({nd, w});
        }
      }
    }
    for (std::uint32_t g = 0; g < n_; ++g) plain_[s][k * n_ + g] = d[side.fv[g]];
  }
}

// Splits every edge at v that joins two non-free vertices without being a path edge.
void Builder::refine_around(int s, std::uint32_t v) {
  Side& side = side_[s];
  RefinableMesh& m = *side.mesh;
  for (bool again = true; again;) {
    again = false;
    const std::uint32_t h0 = m.out(v);
    std::uint32_t h = h0;
    do {
      const std::uint32_t w = m.to(h);
      if (!side.is_free(w) && !side.path_edges.count(edge_key(v, w))) {
        m.split_edge(h);
        side.grow();
        again = true;
        break;
      }
      h = m.rotate_ccw(h);
    } while (h != h0);
  }
}

void Builder::rotation(int s, std::uint32_t k, std::vector<std::uint32_t>& edges, std::vector<std::size_t>& pos) {
  Side& side = side_[s];
  side.mesh->one_ring(side.fv[k], side.ring);
  edges.clear();
  pos.clear();
  for (std::size_t i = 0; i < side.ring.size(); ++i) {
    const std::uint32_t w = side.ring[i];
    if (side.is_free(w)) continue;
    BONELESS_ASSERT(side.path_of[w] != kNone && side.path_edges.count(edge_key(side.fv[k], w)),
                    "a feature's non-free neighbour must be on one of its paths");
    edges.push_back(side.path_of[w]);
    pos.push_back(i);
  }
}

void Builder::sector(int s, Corner c, std::vector<std::uint32_t>& out) {
  std::vector<std::uint32_t> edges;
  std::vector<std::size_t> pos;
  rotation(s, c.feature, edges, pos);
  const std::vector<std::uint32_t>& ring = side_[s].ring;
  out.clear();
  if (edges.empty()) {
    out = ring;
    return;
  }
  const auto it = std::find(edges.begin(), edges.end(), c.after);
  BONELESS_ASSERT(it != edges.end(), "corner names a path that does not end at its feature");
  const std::size_t i = std::size_t(it - edges.begin());
  const std::size_t begin = pos[i], end = pos[(i + 1) % edges.size()];
  const std::size_t r = ring.size();
  for (std::size_t j = (begin + 1) % r; j != end; j = (j + 1) % r) out.push_back(ring[j]);
}

std::vector<Corner> Builder::corners_of(std::uint32_t k) {
  std::vector<std::uint32_t> edges;
  std::vector<std::size_t> pos;
  rotation(0, k, edges, pos);
  std::vector<Corner> out;
  if (edges.empty()) out.push_back({k, kNone});
  for (std::uint32_t e : edges) out.push_back({k, e});
  return out;
}

void Builder::dijkstra(int s, Corner c) {
  Side& side = side_[s];
  const RefinableMesh& m = *side.mesh;
  for (std::uint32_t v : side.touched) {
    side.dist[v] = kInf;
    side.parent[v] = kNone;
  }
  side.touched.clear();
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  const std::uint32_t f = side.fv[c.feature];
  std::vector<std::uint32_t> start;
  sector(s, c, start);
  for (std::uint32_t w : start) {
    if (!side.is_free(w)) continue;
    const double d = side.length(f, w);
    if (d < side.dist[w]) {
      if (side.dist[w] == kInf) side.touched.push_back(w);
      side.dist[w] = d;
      side.parent[w] = f;
      q.push({d, w});
    }
  }
  std::vector<std::uint32_t> ring;
  while (!q.empty()) {
    auto [dv, v] = q.top();
    q.pop();
    if (dv > side.dist[v]) continue;
    m.one_ring(v, ring);
    for (std::uint32_t w : ring) {
      if (!side.is_free(w)) continue;
      const double nd = dv + side.length(v, w);
      if (nd < side.dist[w]) {
        if (side.dist[w] == kInf) side.touched.push_back(w);
        side.dist[w] = nd;
        side.parent[w] = v;
        q.push({nd, w});
      }
    }
  }
}

double Builder::reach(int s, Corner t, std::uint32_t* last) {
  Side& side = side_[s];
  std::vector<std::uint32_t> end;
  sector(s, t, end);
  const std::uint32_t g = side.fv[t.feature];
  double best = kInf;
  for (std::uint32_t w : end) {
    if (!side.is_free(w) || side.dist[w] == kInf) continue;
    const double d = side.dist[w] + side.length(w, g);
    if (d < best) {
      best = d;
      if (last) *last = w;
    }
  }
  return best;
}

std::vector<std::uint32_t> Builder::trace(int s, Corner from, Corner to) {
  dijkstra(s, from);
  std::uint32_t w = kNone;
  const double d = reach(s, to, &w);
  BONELESS_ASSERT(d < kInf && w != kNone, "a chosen path must be traceable");
  Side& side = side_[s];
  std::vector<std::uint32_t> path{side.fv[to.feature]};
  for (std::uint32_t v = w; v != side.fv[from.feature]; v = side.parent[v]) path.push_back(v);
  path.push_back(side.fv[from.feature]);
  std::reverse(path.begin(), path.end());
  return path;
}

void Builder::consider(Candidate& best, Corner from, Corner to, const std::array<double, 2>& len) {
  if (!(len[0] < kInf && len[1] < kInf)) return;
  Candidate c;
  c.from = from;
  c.to = to;
  // Lengths in units of each mesh's size; paths of unlike relative length on the two meshes
  // cut unlike patches, so their difference costs extra.
  const double na = len[0] / scale_[0], nb = len[1] / scale_[1];
  c.cost = na + nb + options_.mismatch_weight * std::abs(na - nb);
  c.swirl = false;
  for (int s = 0; s < 2; ++s)
    if (len[s] > options_.swirl_ratio * plain_[s][from.feature * n_ + to.feature]) c.swirl = true;
  if (better(c, best)) best = c;
}

void Builder::insert(const Candidate& c) {
  const std::uint32_t e = static_cast<std::uint32_t>(edges_.size());
  LayoutEdge edge;
  edge.a = c.from.feature;
  edge.b = c.to.feature;
  for (int s = 0; s < 2; ++s) edge.path[s] = trace(s, c.from, c.to);
  if (c.swirl) ++swirl_fallbacks_;
  for (int s = 0; s < 2; ++s) {
    Side& side = side_[s];
    const auto& p = edge.path[s];
    for (std::size_t i = 1; i + 1 < p.size(); ++i) side.path_of[p[i]] = e;
    for (std::size_t i = 0; i + 1 < p.size(); ++i) side.path_edges.insert(edge_key(p[i], p[i + 1]));
  }
  edges_.push_back(edge);
  adjacent_[edge.a].push_back(edge.b);
  adjacent_[edge.b].push_back(edge.a);
  for (int s = 0; s < 2; ++s) {
    // refine_around may split edges at later path vertices, never path edges, so the path stays.
    const auto p = edges_[e].path[s];
    for (std::uint32_t v : p) refine_around(s, v);
  }
  // Both meshes must now show the same cyclic order of paths around the two features.
  for (std::uint32_t k : {edge.a, edge.b}) {
    std::vector<std::uint32_t> r0, r1;
    std::vector<std::size_t> pos;
    rotation(0, k, r0, pos);
    rotation(1, k, r1, pos);
    bool same = r0.size() == r1.size();
    if (same && !r0.empty()) {
      const auto it = std::find(r1.begin(), r1.end(), r0[0]);
      same = it != r1.end();
      if (same) std::rotate(r1.begin(), it, r1.end());
      same = same && r0 == r1;
    }
    BONELESS_ASSERT(same, "paths must keep the same cyclic order on both meshes");
  }
}

// Faces of the (connected) layout graph: each a cycle of corners; the walk runs clockwise
// around its face, so its corners reversed are the counter-clockwise triangle.
std::vector<std::vector<Corner>> Builder::faces() {
  std::vector<std::vector<std::uint32_t>> rot(n_);
  std::vector<std::size_t> pos;
  for (std::uint32_t k = 0; k < n_; ++k) rotation(0, k, rot[k], pos);
  std::vector<std::uint8_t> used(2 * edges_.size(), 0);  // dart 2e: a->b, 2e+1: b->a
  std::vector<std::vector<Corner>> out;
  for (std::uint32_t d0 = 0; d0 < used.size(); ++d0) {
    if (used[d0]) continue;
    std::vector<Corner> face;
    for (std::uint32_t d = d0; !used[d];) {
      used[d] = 1;
      const std::uint32_t e = d / 2;
      const std::uint32_t v = d % 2 ? edges_[e].a : edges_[e].b;
      face.push_back({v, e});
      const auto& r = rot[v];
      const std::size_t i = std::size_t(std::find(r.begin(), r.end(), e) - r.begin());
      const std::uint32_t e2 = r[(i + 1) % r.size()];
      d = 2 * e2 + (edges_[e2].a == v ? 0 : 1);
    }
    out.push_back(std::move(face));
  }
  return out;
}

Layout Builder::run() {
  std::vector<std::uint8_t> in_tree(n_, 0);
  // The first pair: the two features closest on both meshes together.
  {
    Candidate best;
    std::vector<std::array<double, 2>> len(n_ * n_);
    for (int s = 0; s < 2; ++s)
      for (std::uint32_t k = 0; k < n_; ++k) {
        dijkstra(s, {k, kNone});
        for (std::uint32_t g = 0; g < n_; ++g) len[k * n_ + g][s] = g == k ? kInf : reach(s, {g, kNone}, nullptr);
      }
    for (std::uint32_t k = 0; k < n_; ++k)
      for (std::uint32_t g = k + 1; g < n_; ++g) consider(best, {k, kNone}, {g, kNone}, len[k * n_ + g]);
    if (best.cost == kInf)
      throw InputError(names_[0] + "," + names_[1], "", "layout cannot be embedded: no two features can be joined");
    insert(best);
    in_tree[best.from.feature] = in_tree[best.to.feature] = 1;
  }
  // Spanning tree: join the feature outside the tree that is cheapest to reach.
  for (std::size_t added = 2; added < n_; ++added) {
    Candidate best;
    std::vector<std::pair<Corner, std::array<double, 2>>> found;
    for (std::uint32_t g = 0; g < n_; ++g) {
      if (in_tree[g]) continue;
      found.clear();
      for (int s = 0; s < 2; ++s) {
        dijkstra(s, {g, kNone});
        std::size_t i = 0;
        for (std::uint32_t k = 0; k < n_; ++k) {
          if (!in_tree[k]) continue;
          for (const Corner& c : corners_of(k)) {
            if (s == 0) found.push_back({c, {kInf, kInf}});
            found[i++].second[s] = reach(s, c, nullptr);
          }
        }
      }
      for (const auto& [c, len] : found) consider(best, {g, kNone}, c, len);
    }
    if (best.cost == kInf)
      throw InputError(names_[0] + "," + names_[1], "", "layout cannot be embedded: a feature cannot be reached");
    insert(best);
    in_tree[best.from.feature] = 1;
  }
  // Chords: split patches until every patch is a triangle (3n - 6 paths).
  while (edges_.size() < 3 * n_ - 6) {
    Candidate best;
    std::vector<Corner> stuck;
    for (const auto& face : faces()) {
      if (face.size() <= 3) continue;
      Candidate face_best;
      std::vector<std::array<double, 2>> len(face.size() * face.size(), {kInf, kInf});
      for (int s = 0; s < 2; ++s)
        for (std::size_t i = 0; i < face.size(); ++i) {
          dijkstra(s, face[i]);
          for (std::size_t j = i + 1; j < face.size(); ++j) len[i * face.size() + j][s] = reach(s, face[j], nullptr);
        }
      for (std::size_t i = 0; i < face.size(); ++i)
        for (std::size_t j = i + 1; j < face.size(); ++j) {
          const std::uint32_t a = face[i].feature, b = face[j].feature;
          if (a == b) continue;
          if (std::find(adjacent_[a].begin(), adjacent_[a].end(), b) != adjacent_[a].end()) continue;
          consider(face_best, face[i], face[j], len[i * face.size() + j]);
        }
      if (face_best.cost == kInf && stuck.empty()) stuck = face;
      if (better(face_best, best)) best = face_best;
    }
    if (best.cost == kInf || !stuck.empty()) {
      std::string which;
      for (const Corner& c : stuck) which += (which.empty() ? "" : "-") + std::to_string(c.feature);
      throw InputError(names_[0] + "," + names_[1], "",
                       "layout cannot be embedded: no legal pair of paths splits the patch of features " + which +
                           " (the features may lie in a different order on the two meshes)");
    }
    insert(best);
  }

  Layout out;
  out.swirl_fallbacks = swirl_fallbacks_;
  const auto fs = faces();
  BONELESS_ASSERT(fs.size() == 2 * n_ - 4, "a sphere's triangulation has 2n - 4 faces");
  for (int s = 0; s < 2; ++s) out.patch_of[s].assign(side_[s].mesh->vertex_count(), kNone);
  std::vector<std::uint32_t> start, stack, ring;
  for (const auto& face : fs) {
    BONELESS_ASSERT(face.size() == 3, "every patch ends up a triangle");
    const std::uint32_t t = static_cast<std::uint32_t>(out.triangles.size());
    // Walk (v0, v1, v2) entering through edges (e20, e01, e12) is clockwise: reverse it.
    out.triangles.push_back({face[0].feature, face[2].feature, face[1].feature});
    out.triangle_edges.push_back({face[0].after, face[2].after, face[1].after});
    for (int s = 0; s < 2; ++s) {
      Side& side = side_[s];
      auto& patch = out.patch_of[s];
      sector(s, face[0], start);
      stack.clear();
      for (std::uint32_t w : start)
        if (side.is_free(w) && patch[w] == kNone) {
          patch[w] = t;
          stack.push_back(w);
        }
      while (!stack.empty()) {
        const std::uint32_t v = stack.back();
        stack.pop_back();
        side.mesh->one_ring(v, ring);
        for (std::uint32_t w : ring)
          if (side.is_free(w) && patch[w] == kNone) {
            patch[w] = t;
            stack.push_back(w);
          }
      }
    }
  }
  out.edges = std::move(edges_);
  return out;
}

}  // namespace

Layout build_layout(std::array<RefinableMesh*, 2> meshes, std::array<std::span<const std::uint32_t>, 2> feature_vertices,
                    const LayoutOptions& options, const std::array<std::string, 2>& names) {
  Builder builder(meshes, feature_vertices, options, names);
  return builder.run();
}

}  // namespace boneless::crossparam
