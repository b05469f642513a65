// Orbifold Tutte baseline (CGAL 5.5 Surface_mesh_parameterization, after the package's
// orbifold.cpp example): cut each mesh along shortest paths through the four cones, embed it
// as a parallelogram orbifold, and carry A's points to B through the common plane.
#include "benchmarks/crossparam_orbifold.h"

// Order matters: Surface_mesh's graph functions must be declared before Seam_mesh uses them.
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/Seam_mesh.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Surface_mesh_parameterization/Orbifold_Tutte_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/orbifold_shortest_path.h>

#include <list>
#include <queue>
#include <stdexcept>
#include <unordered_map>

namespace boneless::bench {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point_2 = Kernel::Point_2;
using Point_3 = Kernel::Point_3;
using SM = CGAL::Surface_mesh<Point_3>;
using SM_vertex = boost::graph_traits<SM>::vertex_descriptor;
using SM_edge = boost::graph_traits<SM>::edge_descriptor;
using SM_halfedge = boost::graph_traits<SM>::halfedge_descriptor;
using SM_face = boost::graph_traits<SM>::face_descriptor;
using Seam_edge_pmap = SM::Property_map<SM_edge, bool>;
using Seam_vertex_pmap = SM::Property_map<SM_vertex, bool>;
using Seam = CGAL::Seam_mesh<SM, Seam_edge_pmap, Seam_vertex_pmap>;
using vertex_descriptor = boost::graph_traits<Seam>::vertex_descriptor;
using halfedge_descriptor = boost::graph_traits<Seam>::halfedge_descriptor;
namespace SMP = CGAL::Surface_mesh_parameterization;

struct Embedding {
  std::vector<std::array<std::uint32_t, 3>> corner;  // per face: input vertex ids
  std::vector<std::array<Eigen::Vector2d, 3>> uv;     // per face: plane positions of its corners
  std::vector<Eigen::Vector2d> cone_uv;               // every copy of every cone
};

std::vector<std::pair<std::uint32_t, std::uint32_t>> seam_paths(const Mesh& m, const std::array<std::uint32_t, 4>& cones) {
  std::vector<std::vector<std::uint32_t>> adj(m.vertex_count());
  for (const Tri& t : m.triangles)
    for (int k = 0; k < 3; ++k) adj[t[k]].push_back(t[(k + 1) % 3]);
  std::vector<std::uint8_t> blocked(m.vertex_count(), 0);
  for (std::uint32_t c : cones) blocked[c] = 1;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (int k = 0; k + 1 < 4; ++k) {
    const std::uint32_t from = cones[k], to = cones[k + 1];
    std::vector<double> d(m.vertex_count(), 1e300);
    std::vector<std::uint32_t> parent(m.vertex_count(), kInvalidIndex);
    using Item = std::pair<double, std::uint32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
    d[from] = 0;
    q.push({0, from});
    while (!q.empty()) {
      auto [dv, v] = q.top();
      q.pop();
      if (dv > d[v] || v == to) continue;
      for (std::uint32_t w : adj[v]) {
        if (blocked[w] && w != to) continue;
        const double nd = dv + (m.positions[v] - m.positions[w]).norm();
        if (nd < d[w]) d[w] = nd, parent[w] = v, q.push({nd, w});
      }
    }
    if (parent[to] == kInvalidIndex) throw std::runtime_error("no simple seam through the cones");
    for (std::uint32_t v = to; v != from; v = parent[v]) {
      edges.push_back({parent[v], v});
      blocked[v] = 1;
    }
  }
  return edges;
}

Embedding embed(const Mesh& m, const std::array<std::uint32_t, 4>& cones) {
  SM sm;
  std::vector<SM_vertex> vs;
  for (const Vec3f& p : m.positions) vs.push_back(sm.add_vertex(Point_3(p.x(), p.y(), p.z())));
  for (const Tri& t : m.triangles)
    if (sm.add_face(vs[t[0]], vs[t[1]], vs[t[2]]) == SM::null_face()) throw std::runtime_error("CGAL rejected a face");
  Seam_edge_pmap seam_edges = sm.add_property_map<SM_edge, bool>("e:on_seam", false).first;
  Seam_vertex_pmap seam_vertices = sm.add_property_map<SM_vertex, bool>("v:on_seam", false).first;
  Seam mesh(sm, seam_edges, seam_vertices);
  std::vector<SM_vertex> cone_vds;
  for (std::uint32_t c : cones) cone_vds.push_back(vs[c]);
  // The seam: shortest edge paths cone 0 -> 1 -> 2 -> 3, each avoiding the vertices of the
  // earlier ones (CGAL's compute_shortest_paths_between_cones lets them overlap, and an
  // overlapping seam is not the simple cut the parallelogram orbifold needs).
  for (const auto& [u, v] : seam_paths(m, cones)) mesh.add_seam(vs[u], vs[v]);
  std::unordered_map<vertex_descriptor, SMP::Cone_type> cmap;
  SMP::locate_cones(mesh, cone_vds.begin(), cone_vds.end(), cmap);
  auto uvmap = sm.add_property_map<SM_halfedge, Point_2>("h:uv").first;
  std::unordered_map<vertex_descriptor, int> indices;
  int counter = 0;
  for (vertex_descriptor vd : vertices(mesh)) indices[vd] = counter++;
  boost::associative_property_map<std::unordered_map<vertex_descriptor, int>> vimap(indices);
  const halfedge_descriptor bhd = CGAL::Polygon_mesh_processing::longest_border(mesh).first;
  SMP::Orbifold_Tutte_parameterizer_3<Seam> parameterizer(SMP::Parallelogram, SMP::Cotangent);
  if (parameterizer.parameterize(mesh, bhd, cmap, uvmap, vimap) != SMP::OK)
    throw std::runtime_error("Orbifold Tutte parameterization failed");
  Embedding out;
  for (SM_face f : faces(sm)) {
    halfedge_descriptor h = halfedge(f, mesh);
    std::array<std::uint32_t, 3> c{};
    std::array<Eigen::Vector2d, 3> q;
    for (int i = 0; i < 3; ++i) {
      const vertex_descriptor vd = target(h, mesh);
      const Point_2 p = get(uvmap, vd);
      q[i] = Eigen::Vector2d(p.x(), p.y());
      c[i] = std::uint32_t(target(h, sm).idx());
      h = next(h, mesh);
    }
    out.corner.push_back(c);
    out.uv.push_back(q);
  }
  for (const auto& [vd, type] : cmap) {
    const Point_2 p = get(uvmap, vd);
    out.cone_uv.push_back(Eigen::Vector2d(p.x(), p.y()));
  }
  return out;
}

Eigen::Vector3d bary(const Eigen::Vector2d& q, const std::array<Eigen::Vector2d, 3>& t) {
  const auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); };
  const double area = cross(t[1] - t[0], t[2] - t[0]);
  if (!(std::abs(area) > 0)) return Eigen::Vector3d(-1, -1, -1);
  const double b1 = cross(q - t[0], t[2] - t[0]) / area, b2 = cross(t[1] - t[0], q - t[0]) / area;
  return Eigen::Vector3d(1 - b1 - b2, b1, b2);
}

}  // namespace

std::vector<Vec3f> orbifold_tutte_map(const Mesh& a, const Mesh& b, const std::array<std::uint32_t, 4>& cones_a,
                                      const std::array<std::uint32_t, 4>& cones_b,
                                      std::span<const std::uint32_t> queries_a) {
  const Embedding ea = embed(a, cones_a), eb = embed(b, cones_b);
  // Candidate images of a plane point under the orbifold group: itself, half turns about the
  // cone images, the translations two half turns make, and half turns of those.
  std::vector<Eigen::Vector2d> centres = eb.cone_uv;
  std::vector<Vec3f> out;
  for (std::uint32_t q : queries_a) {
    Eigen::Vector2d uv(0, 0);
    for (std::size_t f = 0; f < ea.corner.size(); ++f)
      for (int i = 0; i < 3; ++i)
        if (ea.corner[f][i] == q) uv = ea.uv[f][i];
    std::vector<Eigen::Vector2d> candidates{uv};
    for (const auto& c : centres) candidates.push_back(2 * c - uv);
    for (const auto& ci : centres)
      for (const auto& cj : centres) {
        if ((ci - cj).norm() == 0) continue;
        const Eigen::Vector2d t = uv + 2 * (ci - cj);
        candidates.push_back(t);
        for (const auto& ck : centres) candidates.push_back(2 * ck - t);
      }
    double best = -1e300;
    Vec3f at = Vec3f::Zero();
    for (const auto& x : candidates) {
      for (std::size_t f = 0; f < eb.corner.size(); ++f) {
        const Eigen::Vector3d w = bary(x, eb.uv[f]);
        if (w.minCoeff() > best) {
          best = w.minCoeff();
          const auto& c = eb.corner[f];
          const Eigen::Vector3d wc = w.cwiseMax(0.0) / w.cwiseMax(0.0).sum();
          at = float(wc[0]) * b.positions[c[0]] + float(wc[1]) * b.positions[c[1]] + float(wc[2]) * b.positions[c[2]];
        }
      }
      if (best >= -1e-9) break;
    }
    out.push_back(at);
  }
  return out;
}

}  // namespace boneless::bench
