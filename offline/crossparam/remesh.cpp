// Compatible remeshing, dissertation chapter 3.1.3: the target is remeshed with the source's
// connectivity (M_st), the approximation error e(v) = F'F^-1(v) - v is measured at the target's
// vertices, and edges whose error exceeds the threshold epsilon are split at their midpoints,
// on M_s and M_st together, so the two meshes stay compatible. (The chapter's adaptive
// re-smoothing of M_s is not done: the splits alone reach the tolerance here.)
#include "offline/crossparam/remesh.h"

#include <algorithm>
#include <cmath>

#include "offline/crossparam/refinable_mesh.h"

namespace boneless::crossparam {
namespace {

std::uint64_t key(std::uint32_t a, std::uint32_t b) { return std::uint64_t(std::min(a, b)) << 32 | std::max(a, b); }

struct State {
  RefinableMesh conn;            // A's geometry, compatible connectivity
  std::vector<Vec3d> bpos;       // B's geometry
  const Mesh* a;
  const BaseMap* map_a;
  const BaseMap* map_b;

  // Where the point of A at compatible halfedge h's midpoint lands on B.
  Vec3d midpoint_on_b(std::uint32_t h) const {
    const Vec3d q = 0.5 * (conn.position(conn.from(h)) + conn.position(conn.to(h)));
    const std::uint32_t t = conn.input_face(h / 3);
    const Tri& c = a->triangles[t];
    Vec3d w = barycentric3(q, conn.position(c[0]), conn.position(c[1]), conn.position(c[2])).cwiseMax(0.0);
    w /= w.sum();
    return map_b->position(map_b->from_base(map_a->to_base({t, w})));
  }
  double edge_weight(std::uint32_t h) const {
    const std::uint32_t u = conn.from(h), v = conn.to(h);
    return (conn.position(u) - conn.position(v)).norm() + (bpos[u] - bpos[v]).norm();
  }
  std::uint32_t longest(std::uint32_t f) const {
    std::uint32_t best = 3 * f;
    for (std::uint32_t h = 3 * f + 1; h < 3 * f + 3; ++h)
      if (edge_weight(h) > edge_weight(best)) best = h;
    return best;
  }
  // Longest-edge propagation (Rivara): split the longest edge of h's far triangle first while
  // it is not h's edge.
  void bisect(std::uint32_t u, std::uint32_t v, int depth, std::size_t& splits) {
    std::uint32_t h = conn.find_halfedge(u, v);
    if (h == kInvalidIndex) return;
    for (int guard = 0; depth < 6 && guard < 8; ++guard) {
      const std::uint32_t g = conn.opposite(h);
      const std::uint32_t l = longest(g / 3);
      if (l == g || key(conn.from(l), conn.to(l)) == key(u, v)) break;
      bisect(conn.from(l), conn.to(l), depth + 1, splits);
      h = conn.find_halfedge(u, v);
      if (h == kInvalidIndex) return;
    }
    const Vec3d on_b = midpoint_on_b(h);
    conn.split_edge(h);
    bpos.push_back(on_b);
    ++splits;
  }
};

double angle_at(const Vec3d& p, const Vec3d& q, const Vec3d& r) {
  const Vec3d u = q - p, v = r - p;
  const double nu = u.norm(), nv = v.norm();
  if (!(nu > 0 && nv > 0)) return 0;
  return std::acos(std::clamp(u.dot(v) / (nu * nv), -1.0, 1.0)) * 180.0 / M_PI;
}

}  // namespace

double min_angle_degrees(std::span<const Vec3f> positions, std::span<const Tri> triangles) {
  double best = 180;
  for (const Tri& t : triangles)
    for (int k = 0; k < 3; ++k)
      best = std::min(best, angle_at(positions[t[k]].cast<double>(), positions[t[(k + 1) % 3]].cast<double>(),
                                     positions[t[(k + 2) % 3]].cast<double>()));
  return best;
}

CompatibleMeshes compatible_remesh(const Mesh& a, const Mesh& b, const BaseMap& map_a, const BaseMap& map_b,
                                   std::span<const MeshPoint> to_b, std::span<const MeshPoint> from_b,
                                   const RemeshOptions& options) {
  State s{RefinableMesh(a.positions, a.triangles), {}, &a, &map_a, &map_b};
  for (std::size_t v = 0; v < a.vertex_count(); ++v) s.bpos.push_back(map_b.position(to_b[v]));
  const double tol = options.tolerance * bounding_box(b.positions).diagonal();
  CompatibleMeshes out;
  for (int round = 0; round <= options.rounds; ++round) {
    // e(v) at B's vertices, charged to the compatible triangle the vertex lands in.
    std::vector<std::vector<std::uint32_t>> children(a.triangles.size());
    for (std::uint32_t f = 0; f < s.conn.face_count(); ++f) children[s.conn.input_face(f)].push_back(f);
    std::vector<double> face_error(s.conn.face_count(), 0.0);
    double worst = 0;
    for (std::size_t u = 0; u < b.vertex_count(); ++u) {
      const MeshPoint& p = from_b[u];
      const Tri& c = a.triangles[p.tri];
      const Vec3d q = p.w[0] * s.conn.position(c[0]) + p.w[1] * s.conn.position(c[1]) + p.w[2] * s.conn.position(c[2]);
      std::uint32_t best = kInvalidIndex;
      Vec3d best_w;
      double best_min = -1e300;
      for (std::uint32_t f : children[p.tri]) {
        const Tri& t = s.conn.triangle(f);
        const Vec3d w = barycentric3(q, s.conn.position(t[0]), s.conn.position(t[1]), s.conn.position(t[2]));
        if (w.minCoeff() > best_min) best_min = w.minCoeff(), best = f, best_w = w;
      }
      Vec3d w = best_w.cwiseMax(0.0);
      w /= w.sum();
      const Tri& t = s.conn.triangle(best);
      const Vec3d on_mst = w[0] * s.bpos[t[0]] + w[1] * s.bpos[t[1]] + w[2] * s.bpos[t[2]];
      const double e = (on_mst - b.positions[u].cast<double>()).norm();
      face_error[best] = std::max(face_error[best], e);
      worst = std::max(worst, e);
    }
    // Chords: M_st's edge midpoints against the image of A's edge midpoints.
    std::vector<std::uint8_t> marked(s.conn.face_count(), 0);
    bool any = false;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> bad_chords;
    for (std::uint32_t h = 0; h < 3 * s.conn.face_count(); ++h) {
      const std::uint32_t g = s.conn.opposite(h);
      if (g < h) continue;
      const std::uint32_t u = s.conn.from(h), v = s.conn.to(h);
      const double chord = (0.5 * (s.bpos[u] + s.bpos[v]) - s.midpoint_on_b(h)).norm();
      worst = std::max(worst, chord);
      if (chord > tol) {
        bad_chords.push_back({u, v});  // its image bends away: split this very edge
        any = true;
      } else if (std::max(face_error[h / 3], face_error[g / 3]) > tol) {
        marked[h / 3] = marked[g / 3] = any = true;
      }
    }
    out.error = worst / bounding_box(b.positions).diagonal();
    if (!any || round == options.rounds) break;
    // Each marked triangle loses its longest edge (faces are renumbered by splits: keep corners).
    std::vector<Tri> faces;
    for (std::uint32_t f = 0; f < marked.size(); ++f)
      if (marked[f]) faces.push_back(s.conn.triangle(f));
    for (const auto& [u, v] : bad_chords) s.bisect(u, v, 0, out.splits);
    for (const Tri& t : faces) {
      const std::uint32_t h = s.conn.find_halfedge(t[0], t[1]);
      if (h == kInvalidIndex || s.conn.to(s.conn.next(h)) != t[2]) continue;  // already split
      const std::uint32_t l = s.longest(h / 3);
      s.bisect(s.conn.from(l), s.conn.to(l), 0, out.splits);
    }
  }
  for (std::uint32_t v = 0; v < s.conn.vertex_count(); ++v) {
    out.a.positions.push_back(s.conn.position(v).cast<float>());
    out.b.positions.push_back(s.bpos[v].cast<float>());
  }
  out.a.triangles = s.conn.triangles();
  out.b.triangles = s.conn.triangles();
  out.min_angle[0] = min_angle_degrees(out.a.positions, out.a.triangles);
  out.min_angle[1] = min_angle_degrees(out.b.positions, out.b.triangles);
  return out;
}

}  // namespace boneless::crossparam
