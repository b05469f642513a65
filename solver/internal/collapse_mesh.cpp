// Half-edge collapse with the link condition (Dey et al. 1999) for the simplification that
// builds the mean-value hierarchy (dissertation chapter 6, "multiresolution structure").
#include "solver/internal/collapse_mesh.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace boneless::solver {

CollapseMesh::CollapseMesh(std::span<const Vec3d> positions, std::span<const Tri> triangles)
    : positions_(positions.begin(), positions.end()),
      faces_(triangles.begin(), triangles.end()),
      face_alive_(triangles.size(), 1),
      vertex_faces_(positions.size()),
      alive_(positions.size(), 1),
      alive_count_(positions.size()) {
  for (std::uint32_t f = 0; f < faces_.size(); ++f)
    for (std::uint32_t v : faces_[f]) {
      BONELESS_ASSERT(v < positions_.size(), "triangle index out of range");
      vertex_faces_[v].push_back(f);
    }
}

bool CollapseMesh::ring(std::uint32_t v, std::vector<std::uint32_t>& out, bool& boundary) const {
  out.clear();
  boundary = false;
  const auto& faces = vertex_faces_[v];
  const std::size_t nf = faces.size();
  if (nf == 0) return false;
  // Each triangle (v, x, y) contributes the ring step x -> y.
  thread_local std::vector<std::uint32_t> from, to;
  from.resize(nf);
  to.resize(nf);
  for (std::size_t i = 0; i < nf; ++i) {
    const Tri& t = faces_[faces[i]];
    int k = t[0] == v ? 0 : (t[1] == v ? 1 : 2);
    from[i] = t[(k + 1) % 3];
    to[i] = t[(k + 2) % 3];
  }
  // A fan has each vertex at most once as a step start and at most once as a step end.
  std::size_t start = nf;
  for (std::size_t i = 0; i < nf; ++i) {
    bool is_end = false;
    for (std::size_t j = 0; j < nf; ++j) {
      if (j != i && from[j] == from[i]) return false;
      if (to[j] == from[i]) is_end = true;
    }
    if (!is_end) {
      if (start != nf) return false;  // two fan starts: several fans
      start = i;
    }
  }
  boundary = start != nf;
  std::size_t cur = boundary ? start : 0;
  const std::uint32_t first = from[cur];
  out.push_back(first);
  for (std::size_t steps = 0; steps < nf; ++steps) {
    const std::uint32_t next = to[cur];
    if (!boundary && steps + 1 == nf) {
      if (next != first) { out.clear(); return false; }
      break;
    }
    out.push_back(next);
    if (steps + 1 == nf) break;
    std::size_t k = nf;
    for (std::size_t j = 0; j < nf; ++j)
      if (from[j] == next) { k = j; break; }
    if (k == nf) { out.clear(); return false; }  // the walk ended early: more than one fan
    cur = k;
  }
  const std::size_t expect = boundary ? nf + 1 : nf;
  if (out.size() != expect) { out.clear(); return false; }
  for (std::size_t i = 0; i < out.size(); ++i)
    for (std::size_t j = i + 1; j < out.size(); ++j)
      if (out[i] == out[j]) { out.clear(); return false; }
  return true;
}

namespace {
double triangle_quality(const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  const double area2 = (b - a).cross(c - a).norm();  // twice the area
  const double sq = (b - a).squaredNorm() + (c - b).squaredNorm() + (a - c).squaredNorm();
  if (!(sq > 0.0)) return 0.0;
  return 2.0 * std::sqrt(3.0) * area2 / sq;  // 1 for an equilateral triangle
}
}  // namespace

bool CollapseMesh::can_collapse(std::uint32_t v, std::uint32_t u, const CollapseLimits& limits) const {
  if (v == u || !alive_[v] || !alive_[u]) return false;
  thread_local std::vector<std::uint32_t> rv, ru;
  bool bv = false, bu = false;
  if (!ring(v, rv, bv) || !ring(u, ru, bu)) return false;
  auto pos = std::find(rv.begin(), rv.end(), u);
  if (pos == rv.end()) return false;
  if (bv && !(rv.front() == u || rv.back() == u)) return false;  // boundary vertex slides along the boundary
  if (bv && !bu) return false;
  // Vertices opposite the edge uv.
  std::uint32_t opposite[2];
  int n_opposite = 0;
  for (std::uint32_t f : vertex_faces_[v]) {
    const Tri& t = faces_[f];
    if (t[0] != u && t[1] != u && t[2] != u) continue;
    if (n_opposite == 2) return false;
    for (std::uint32_t w : t)
      if (w != u && w != v) opposite[n_opposite++] = w;
  }
  const bool edge_on_boundary = n_opposite == 1;
  if (n_opposite == 0) return false;
  if (!bv && edge_on_boundary) return false;
  // Link condition: the common neighbours of u and v are exactly the opposite vertices.
  int common = 0;
  for (std::uint32_t a : rv) {
    if (a == u) continue;
    if (std::find(ru.begin(), ru.end(), a) == ru.end()) continue;
    bool is_opp = false;
    for (int k = 0; k < n_opposite; ++k) is_opp |= opposite[k] == a;
    if (!is_opp) return false;
    ++common;
  }
  if (common != n_opposite) return false;
  // Valence of u afterwards: union of both rings minus u and v.
  const std::size_t new_valence = ru.size() + rv.size() - 2 - std::size_t(common);
  if (new_valence > limits.max_valence) return false;
  if (new_valence < 3) return false;
  // Moved triangles: no flip, no degeneracy, no duplicate of a triangle of u.
  const Vec3d& pu = positions_[u];
  const Vec3d& pv = positions_[v];
  for (std::uint32_t f : vertex_faces_[v]) {
    const Tri& t = faces_[f];
    if (t[0] == u || t[1] == u || t[2] == u) continue;
    int k = t[0] == v ? 0 : (t[1] == v ? 1 : 2);
    const std::uint32_t a = t[(k + 1) % 3], b = t[(k + 2) % 3];
    const Vec3d& pa = positions_[a];
    const Vec3d& pb = positions_[b];
    const Vec3d n_old = (pa - pv).cross(pb - pv);
    const Vec3d n_new = (pa - pu).cross(pb - pu);
    const double lo = n_old.norm(), ln = n_new.norm();
    if (!(ln > 0.0) || !(lo > 0.0)) return false;
    if (n_old.dot(n_new) < limits.min_normal_cos * lo * ln) return false;
    if (triangle_quality(pu, pa, pb) < limits.min_quality) return false;
    for (std::uint32_t g : vertex_faces_[u]) {
      const Tri& s = faces_[g];
      const bool has_a = s[0] == a || s[1] == a || s[2] == a;
      const bool has_b = s[0] == b || s[1] == b || s[2] == b;
      if (has_a && has_b) return false;
    }
  }
  return true;
}

void CollapseMesh::collapse(std::uint32_t v, std::uint32_t u) {
  auto drop = [&](std::uint32_t w, std::uint32_t f) {
    auto& list = vertex_faces_[w];
    list.erase(std::find(list.begin(), list.end(), f));
  };
  for (std::uint32_t f : vertex_faces_[v]) {
    Tri& t = faces_[f];
    if (t[0] == u || t[1] == u || t[2] == u) {
      face_alive_[f] = 0;
      for (std::uint32_t w : t)
        if (w != v) drop(w, f);
    } else {
      for (std::uint32_t& w : t)
        if (w == v) w = u;
      vertex_faces_[u].push_back(f);
    }
  }
  vertex_faces_[v].clear();
  alive_[v] = 0;
  --alive_count_;
}

std::vector<Tri> CollapseMesh::alive_triangles() const {
  std::vector<Tri> out;
  for (std::size_t f = 0; f < faces_.size(); ++f)
    if (face_alive_[f]) out.push_back(faces_[f]);
  return out;
}

}  // namespace boneless::solver
