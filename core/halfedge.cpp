// Halfedge connectivity and topology report (Euler characteristic, boundary loops,
// components, genus) of an indexed triangle mesh.
#include "core/halfedge.h"

#include <algorithm>
#include <numeric>

#include "core/error.h"

namespace boneless {

namespace {

struct DirectedEdge {
  std::uint64_t key;  // min vertex << 32 | max vertex
  std::uint32_t halfedge;
};

std::uint32_t find_root(std::vector<std::uint32_t>& parent, std::uint32_t x) {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}

}  // namespace

HalfedgeMesh::HalfedgeMesh(std::size_t vertex_count, std::span<const Tri> triangles) {
  face_count_ = triangles.size();
  const std::size_t interior = 3 * face_count_;
  BONELESS_ASSERT(interior < kInvalidIndex / 2, "mesh too large for 32-bit halfedge indices");
  to_.resize(interior);
  next_.resize(interior);
  prev_.resize(interior);
  opp_.assign(interior, kInvalidIndex);
  for (std::size_t f = 0; f < face_count_; ++f) {
    const Tri& t = triangles[f];
    BONELESS_ASSERT(t[0] != t[1] && t[1] != t[2] && t[0] != t[2], "triangle with a repeated corner");
    for (int k = 0; k < 3; ++k) {
      std::uint32_t h = static_cast<std::uint32_t>(3 * f + k);
      BONELESS_ASSERT(t[k] < vertex_count, "triangle index out of range");
      to_[h] = t[(k + 1) % 3];
      next_[h] = static_cast<std::uint32_t>(3 * f + (k + 1) % 3);
      prev_[h] = static_cast<std::uint32_t>(3 * f + (k + 2) % 3);
    }
  }

  // Pair halfedges by sorting them on their undirected edge.
  std::vector<DirectedEdge> edges(interior);
  for (std::uint32_t h = 0; h < interior; ++h) {
    std::uint64_t a = to_[prev_[h]], b = to_[h];
    edges[h] = {std::min(a, b) << 32 | std::max(a, b), h};
  }
  std::sort(edges.begin(), edges.end(), [](const DirectedEdge& x, const DirectedEdge& y) {
    return x.key != y.key ? x.key < y.key : x.halfedge < y.halfedge;
  });
  TopologyReport& r = report_;
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].key == edges[i].key) ++j;
    ++r.edges;
    const std::size_t count = j - i;
    if (count == 2) {
      std::uint32_t h0 = edges[i].halfedge, h1 = edges[i + 1].halfedge;
      if (to_[h0] != to_[h1]) {
        opp_[h0] = h1;
        opp_[h1] = h0;
      } else {
        ++r.orientation_conflicts;
      }
    } else if (count > 2) {
      ++r.non_manifold_edges;
    } else {
      ++r.boundary_edges;
    }
    i = j;
  }

  // A boundary halfedge opposite every unpaired interior one (runs the other way).
  for (std::uint32_t h = 0; h < interior; ++h) {
    if (opp_[h] != kInvalidIndex) continue;
    std::uint32_t b = static_cast<std::uint32_t>(to_.size());
    to_.push_back(to_[prev_[h]]);
    opp_[h] = b;
    opp_.push_back(h);
    next_.push_back(kInvalidIndex);
    prev_.push_back(kInvalidIndex);
  }

  // Outgoing halfedge per vertex; boundary vertices get the interior halfedge whose
  // opposite is a boundary halfedge (start of the open fan, counter-clockwise order).
  vertex_out_.assign(vertex_count, kInvalidIndex);
  boundary_vertex_.assign(vertex_count, 0);
  for (std::uint32_t h = 0; h < interior; ++h) {
    std::uint32_t v = from_vertex(h);
    if (vertex_out_[v] == kInvalidIndex) vertex_out_[v] = h;
    if (is_boundary_halfedge(opp_[h])) {
      boundary_vertex_[v] = 1;
      boundary_vertex_[to_[h]] = 1;
    }
  }
  for (std::uint32_t h = 0; h < interior; ++h) {
    // Prefer, per boundary vertex, the fan start: interior h out of v whose opposite is boundary.
    std::uint32_t v = from_vertex(h);
    if (is_boundary_halfedge(opp_[h]) && !is_boundary_halfedge(opp_[vertex_out_[v]])) vertex_out_[v] = h;
  }

  // Link boundary halfedges into loops: b runs v -> u; the next boundary halfedge leaves u.
  // Rotate counter-clockwise around u from the interior halfedge u -> v (= opposite of b)
  // until the incoming edge's opposite is a boundary halfedge.
  for (std::uint32_t b = static_cast<std::uint32_t>(interior); b < to_.size(); ++b) {
    std::uint32_t out = opp_[b];  // u -> v, interior
    std::uint32_t guard = 0;
    std::uint32_t limit = static_cast<std::uint32_t>(interior) + 1;
    while (!is_boundary_halfedge(opp_[prev_[out]]) && guard++ < limit) out = opp_[prev_[out]];
    std::uint32_t nb = opp_[prev_[out]];  // u -> w, boundary
    next_[b] = nb;
    if (prev_[nb] == kInvalidIndex) prev_[nb] = b;
  }
  for (std::uint32_t b = static_cast<std::uint32_t>(interior); b < to_.size(); ++b)
    if (prev_[b] == kInvalidIndex) prev_[b] = b;  // only at non-manifold junctions

  // Manifold vertices: one fan reaches every triangle on the vertex.
  std::vector<std::uint32_t> incident(vertex_count, 0);
  for (std::uint32_t h = 0; h < interior; ++h) ++incident[from_vertex(h)];
  manifold_vertex_.assign(vertex_count, 1);
  std::vector<std::uint32_t> ring;
  for (std::uint32_t v = 0; v < vertex_count; ++v) {
    if (incident[v] == 0) {
      ++r.unreferenced_vertices;
      continue;
    }
    one_ring(v, ring);
    std::size_t fan_faces = is_boundary_vertex(v) ? ring.size() - 1 : ring.size();
    if (fan_faces != incident[v]) {
      manifold_vertex_[v] = 0;
      ++r.non_manifold_vertices;
    }
  }

  r.vertices = vertex_count;
  r.faces = face_count_;
  r.boundary_loops = boundary_loops().size();
  face_components(&r.components);
  r.euler_characteristic = static_cast<long>(vertex_count - r.unreferenced_vertices) - static_cast<long>(r.edges) +
                           static_cast<long>(r.faces);
  if (r.components == 1 && r.is_manifold() && r.is_oriented()) {
    long twice_genus = 2 - r.euler_characteristic - static_cast<long>(r.boundary_loops);
    if (twice_genus >= 0 && twice_genus % 2 == 0) r.genus = twice_genus / 2;
  }
}

void HalfedgeMesh::one_ring(std::uint32_t v, std::vector<std::uint32_t>& out) const {
  out.clear();
  const std::uint32_t start = vertex_out_[v];
  if (start == kInvalidIndex) return;
  std::uint32_t h = start;
  const std::size_t limit = face_count_ + 1;
  for (std::size_t guard = 0; guard < limit; ++guard) {
    out.push_back(to_[h]);
    std::uint32_t in = prev_[h];  // w -> v, interior
    std::uint32_t o = opp_[in];   // v -> w
    if (is_boundary_halfedge(o)) {
      out.push_back(from_vertex(in));
      return;
    }
    h = o;
    if (h == start) return;
  }
}

std::vector<std::uint32_t> HalfedgeMesh::one_ring(std::uint32_t v) const {
  std::vector<std::uint32_t> out;
  one_ring(v, out);
  return out;
}

std::vector<std::vector<std::uint32_t>> HalfedgeMesh::boundary_loops() const {
  std::vector<std::vector<std::uint32_t>> loops;
  const std::uint32_t first = static_cast<std::uint32_t>(3 * face_count_);
  std::vector<std::uint8_t> visited(to_.size() - first, 0);
  for (std::uint32_t b = first; b < to_.size(); ++b) {
    if (visited[b - first]) continue;
    std::vector<std::uint32_t> loop;
    std::uint32_t h = b;
    while (h != kInvalidIndex && is_boundary_halfedge(h) && !visited[h - first]) {
      visited[h - first] = 1;
      loop.push_back(to_[h]);
      h = next_[h];
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

std::vector<std::uint32_t> HalfedgeMesh::face_components(std::size_t* count) const {
  std::vector<std::uint32_t> parent(face_count_);
  std::iota(parent.begin(), parent.end(), 0u);
  for (std::uint32_t h = 0; h < 3 * face_count_; ++h) {
    std::uint32_t o = opp_[h];
    if (is_boundary_halfedge(o)) continue;
    std::uint32_t a = find_root(parent, h / 3), b = find_root(parent, o / 3);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
  // Faces on a non-manifold edge or an orientation conflict are joined too: they touch.
  std::vector<DirectedEdge> edges;
  for (std::uint32_t h = 0; h < 3 * face_count_; ++h) {
    if (!is_boundary_halfedge(opp_[h])) continue;
    std::uint64_t a = to_[prev_[h]], b = to_[h];
    edges.push_back({std::min(a, b) << 32 | std::max(a, b), h});
  }
  std::sort(edges.begin(), edges.end(), [](const DirectedEdge& x, const DirectedEdge& y) { return x.key < y.key; });
  for (std::size_t i = 1; i < edges.size(); ++i) {
    if (edges[i].key != edges[i - 1].key) continue;
    std::uint32_t a = find_root(parent, edges[i].halfedge / 3), b = find_root(parent, edges[i - 1].halfedge / 3);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
  std::vector<std::uint32_t> id(face_count_, kInvalidIndex);
  std::uint32_t next_id = 0;
  std::vector<std::uint32_t> root_id(face_count_, kInvalidIndex);
  for (std::uint32_t f = 0; f < face_count_; ++f) {
    std::uint32_t r = find_root(parent, f);
    if (root_id[r] == kInvalidIndex) root_id[r] = next_id++;
    id[f] = root_id[r];
  }
  if (count) *count = next_id;
  return id;
}

}  // namespace boneless
