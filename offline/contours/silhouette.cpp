// Silhouette extraction for contour fitting (dissertation chapter 8, section 8.1.2: "template
// silhouette vertices" are the hidden states of the correspondence HMM). A silhouette edge
// separates a front-facing from a back-facing triangle; its visibility comes from a CPU z-buffer
// of the whole mesh; visible edges are joined into chains, straight on where the graph branches.
#include "offline/contours/silhouette.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace boneless::contours {

double mean_edge_length(std::span<const Vec3d> positions, std::span<const Tri> triangles) {
  if (triangles.empty()) return 0.0;
  double sum = 0.0;
  for (const Tri& t : triangles)
    for (int k = 0; k < 3; ++k) sum += (positions[t[k]] - positions[t[(k + 1) % 3]]).norm();
  return sum / double(3 * triangles.size());
}

std::vector<Vec3d> vertex_normals_d(std::span<const Vec3d> positions, std::span<const Tri> triangles) {
  std::vector<Vec3d> n(positions.size(), Vec3d::Zero());
  for (const Tri& t : triangles) {
    const Vec3d fn = (positions[t[1]] - positions[t[0]]).cross(positions[t[2]] - positions[t[0]]);
    for (int k = 0; k < 3; ++k) n[t[k]] += fn;
  }
  for (Vec3d& v : n) {
    const double len = v.norm();
    v = len > 0 ? Vec3d(v / len) : Vec3d::Zero();
  }
  return n;
}

DepthBuffer render_depth(std::span<const Vec3d> positions, std::span<const Tri> triangles, const Camera& camera) {
  DepthBuffer buf;
  buf.width = camera.width;
  buf.height = camera.height;
  buf.depth.assign(std::size_t(buf.width) * std::size_t(buf.height), std::numeric_limits<float>::infinity());
  buf.triangle.assign(buf.depth.size(), kInvalidIndex);
  for (std::uint32_t f = 0; f < triangles.size(); ++f) {
    const Tri& t = triangles[f];
    Vec2d p[3];
    double inv_z[3];
    bool in_front = true;
    for (int k = 0; k < 3; ++k) {
      const double z = camera.depth(positions[t[k]]);
      if (!(z > 1e-9)) {
        in_front = false;
        break;
      }
      p[k] = camera.project(positions[t[k]]);
      inv_z[k] = 1.0 / z;
    }
    if (!in_front) continue;
    const double area = (p[1] - p[0]).x() * (p[2] - p[0]).y() - (p[1] - p[0]).y() * (p[2] - p[0]).x();
    if (!(std::abs(area) > 1e-12)) continue;
    const double minx = std::min({p[0].x(), p[1].x(), p[2].x()}), maxx = std::max({p[0].x(), p[1].x(), p[2].x()});
    const double miny = std::min({p[0].y(), p[1].y(), p[2].y()}), maxy = std::max({p[0].y(), p[1].y(), p[2].y()});
    const int x0 = std::max(0, int(std::ceil(minx - 0.5))), x1 = std::min(buf.width - 1, int(std::floor(maxx - 0.5)));
    const int y0 = std::max(0, int(std::ceil(miny - 0.5))), y1 = std::min(buf.height - 1, int(std::floor(maxy - 0.5)));
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const Vec2d c(x + 0.5, y + 0.5);
        double b[3];
        for (int k = 0; k < 3; ++k) {
          const Vec2d& a = p[(k + 1) % 3];
          const Vec2d& e = p[(k + 2) % 3];
          b[k] = ((e - a).x() * (c - a).y() - (e - a).y() * (c - a).x()) / area;
        }
        if (b[0] < 0 || b[1] < 0 || b[2] < 0) continue;
        const double iz = b[0] * inv_z[0] + b[1] * inv_z[1] + b[2] * inv_z[2];
        const float z = float(1.0 / iz);
        const std::size_t at = std::size_t(y) * std::size_t(buf.width) + std::size_t(x);
        if (z < buf.depth[at]) {
          buf.depth[at] = z;
          buf.triangle[at] = f;
        }
      }
    }
  }
  return buf;
}

Silhouette extract_silhouette(std::span<const Vec3d> positions, std::span<const Tri> triangles,
                              const HalfedgeMesh& mesh, const Camera& camera, const SilhouetteOptions& options) {
  Silhouette s;
  const std::size_t nf = triangles.size();
  s.front_facing.assign(nf, 0);
  for (std::size_t f = 0; f < nf; ++f) {
    const Tri& t = triangles[f];
    const Vec3d n = (positions[t[1]] - positions[t[0]]).cross(positions[t[2]] - positions[t[0]]);
    const Vec3d c = (positions[t[0]] + positions[t[1]] + positions[t[2]]) / 3.0;
    s.front_facing[f] = n.dot(c - camera.eye) < 0.0 ? 1 : 0;
  }
  const DepthBuffer depth = render_depth(positions, triangles, camera);
  const double tolerance = options.visibility_tolerance * mean_edge_length(positions, triangles);

  auto visible = [&](const Vec3d& point) {
    const double z = camera.depth(point);
    if (!(z > 1e-9)) return false;
    const Vec2d px = camera.project(point);
    if (!camera.inside(px)) return false;
    const int x = std::clamp(int(px.x()), 0, depth.width - 1), y = std::clamp(int(px.y()), 0, depth.height - 1);
    return z <= double(depth.at(x, y)) + tolerance;
  };

  // Silhouette edges, each once (from the interior halfedge with the smaller index, or the one
  // interior halfedge of a boundary edge).
  for (std::uint32_t h = 0; h < 3 * nf; ++h) {
    const std::uint32_t o = mesh.opposite(h);
    const std::uint32_t f = mesh.face(h);
    bool silhouette = false;
    if (o == kInvalidIndex || mesh.is_boundary_halfedge(o)) {
      silhouette = s.front_facing[f] != 0;
    } else {
      if (o < h) continue;
      silhouette = s.front_facing[f] != s.front_facing[mesh.face(o)];
    }
    if (!silhouette) continue;
    const std::uint32_t a = mesh.from_vertex(h), b = mesh.to_vertex(h);
    if (!visible(0.5 * (positions[a] + positions[b]))) continue;
    s.edges.push_back({std::min(a, b), std::max(a, b)});
  }
  std::sort(s.edges.begin(), s.edges.end());

  // Chains over the silhouette graph.
  const std::size_t nv = positions.size();
  std::vector<std::uint32_t> offsets(nv + 1, 0), adjacent(2 * s.edges.size());
  for (const auto& e : s.edges) {
    ++offsets[e[0] + 1];
    ++offsets[e[1] + 1];
  }
  for (std::size_t v = 0; v < nv; ++v) offsets[v + 1] += offsets[v];
  {
    std::vector<std::uint32_t> fill(offsets.begin(), offsets.end() - 1);
    for (std::size_t k = 0; k < s.edges.size(); ++k) {
      adjacent[fill[s.edges[k][0]]++] = std::uint32_t(k);
      adjacent[fill[s.edges[k][1]]++] = std::uint32_t(k);
    }
  }
  auto degree = [&](std::uint32_t v) { return offsets[v + 1] - offsets[v]; };
  std::vector<Vec2d> pixel(nv, Vec2d::Zero());
  for (const auto& e : s.edges)
    for (std::uint32_t v : e) pixel[v] = camera.project(positions[v]);
  std::vector<std::uint8_t> used(s.edges.size(), 0);
  // Walks from `start` along `edge`; where the silhouette graph branches (the zigzag of a mesh
  // silhouette touches itself), goes on along the unused edge that turns least in the image.
  // Returns true when the walk closes a loop at `start`.
  auto walk = [&](std::uint32_t start, std::uint32_t edge, std::vector<std::uint32_t>& chain) {
    chain.assign(1, start);
    std::uint32_t v = start;
    while (true) {
      used[edge] = 1;
      const std::uint32_t w = s.edges[edge][0] == v ? s.edges[edge][1] : s.edges[edge][0];
      const Vec2d dir = pixel[w] - pixel[v];
      chain.push_back(w);
      v = w;
      std::uint32_t next = kInvalidIndex;
      double best = -std::numeric_limits<double>::infinity();
      for (std::uint32_t k = offsets[v]; k < offsets[v + 1]; ++k) {
        const std::uint32_t e = adjacent[k];
        if (used[e]) continue;
        const std::uint32_t u = s.edges[e][0] == v ? s.edges[e][1] : s.edges[e][0];
        const Vec2d d = pixel[u] - pixel[v];
        const double straight = d.norm() > 0 && dir.norm() > 0 ? d.dot(dir) / (d.norm() * dir.norm()) : -1.0;
        if (straight > best) {
          best = straight;
          next = e;
        }
      }
      if (next == kInvalidIndex) return v == start && chain.size() > 3;
      edge = next;
    }
  };
  std::vector<std::uint32_t> chain;
  auto keep = [&](bool closed) {
    if (closed) chain.pop_back();  // the start is repeated at the end
    if (chain.size() < options.min_chain_vertices) return;
    s.chains.push_back(chain);
    s.closed.push_back(closed ? 1 : 0);
  };
  // Chains start at the ends of the silhouette graph, then at its odd branch points, then
  // anywhere on what is left (loops).
  for (int pass = 0; pass < 3; ++pass)
    for (std::uint32_t v = 0; v < nv; ++v) {
      const std::uint32_t d = degree(v);
      if (d == 0 || (pass == 0 && d != 1) || (pass == 1 && d % 2 == 0)) continue;
      for (std::uint32_t k = offsets[v]; k < offsets[v + 1]; ++k) {
        if (used[adjacent[k]]) continue;
        const bool loop = walk(v, adjacent[k], chain);
        keep(loop);
      }
    }
  for (const auto& c : s.chains) s.vertices.insert(s.vertices.end(), c.begin(), c.end());
  std::sort(s.vertices.begin(), s.vertices.end());
  s.vertices.erase(std::unique(s.vertices.begin(), s.vertices.end()), s.vertices.end());
  return s;
}

ContourSet silhouette_contours(std::span<const Vec3d> positions, std::span<const Tri> triangles,
                               const HalfedgeMesh& mesh, const Camera& camera, const SilhouetteOptions& options,
                               std::span<const std::uint32_t> vertex_ids) {
  const Silhouette s = extract_silhouette(positions, triangles, mesh, camera, options);
  ContourSet set;
  set.camera = camera;
  // Longest chains first; a point within merge_px of a point already traced (the zigzag of a
  // mesh silhouette runs beside itself) is left out, as a person tracing would draw it once.
  std::vector<std::size_t> order(s.chains.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return s.chains[a].size() > s.chains[b].size(); });
  const double cell = std::max(1e-6, options.merge_px);
  std::unordered_map<std::uint64_t, std::vector<Vec2d>> grid;
  auto key = [&](long x, long y) { return (std::uint64_t(std::uint32_t(x)) << 32) | std::uint32_t(y); };
  auto covered = [&](const Vec2d& p) {
    const long cx = long(std::floor(p.x() / cell)), cy = long(std::floor(p.y() / cell));
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy) {
        auto it = grid.find(key(cx + dx, cy + dy));
        if (it == grid.end()) continue;
        for (const Vec2d& q : it->second)
          if ((q - p).norm() < options.merge_px) return true;
      }
    return false;
  };
  for (std::size_t c : order) {
    const auto& chain = s.chains[c];
    std::vector<Contour> runs(1);
    std::vector<Vec2d> traced;
    bool broken = false;
    for (std::uint32_t v : chain) {
      const Vec2d p = camera.project(positions[v]);
      if (covered(p)) {
        if (!runs.back().points.empty()) runs.emplace_back();
        broken = true;
        continue;
      }
      runs.back().points.push_back(p);
      runs.back().vertices.push_back(vertex_ids.empty() ? v : vertex_ids[v]);
      traced.push_back(p);
    }
    for (Contour& run : runs) {
      if (run.points.size() < options.min_chain_vertices) continue;
      run.closed = !broken && s.closed[c] != 0;
      set.contours.push_back(std::move(run));
    }
    for (const Vec2d& p : traced) grid[key(long(std::floor(p.x() / cell)), long(std::floor(p.y() / cell)))].push_back(p);
  }
  return set;
}

}  // namespace boneless::contours
