// Polygon triangulation for mesh readers: fan for convex faces, ear clipping (in the plane
// of the Newell normal) for concave ones.
#include "meshio/triangulate.h"

#include <algorithm>
#include <cmath>

namespace boneless::detail {

namespace {
struct P2 {
  double x, y;
};
double cross(const P2& o, const P2& a, const P2& b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }
bool inside_or_on(const P2& p, const P2& a, const P2& b, const P2& c) {
  return cross(a, b, p) >= 0 && cross(b, c, p) >= 0 && cross(c, a, p) >= 0;
}
}  // namespace

bool clean_polygon(std::vector<std::uint32_t>& keys, std::vector<std::uint32_t>& corners) {
  std::size_t w = 0;
  for (std::size_t i = 0; i < keys.size(); ++i)
    if (w == 0 || keys[w - 1] != keys[i]) {
      const std::uint32_t k = keys[i], c = corners[i];
      keys[w] = k;
      corners[w] = c;
      ++w;
    }
  while (w > 1 && keys[w - 1] == keys[0]) --w;
  keys.resize(w);
  corners.resize(w);
  if (w < 3) return false;
  if (w <= 8) {
    for (std::size_t i = 0; i < w; ++i)
      for (std::size_t j = i + 1; j < w; ++j)
        if (keys[i] == keys[j]) return false;
    return true;
  }
  std::vector<std::uint32_t> sorted(keys);
  std::sort(sorted.begin(), sorted.end());
  return std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end();
}

void triangulate_polygon(std::span<const Vec3f> positions, std::span<const std::uint32_t> corners,
                         std::vector<Tri>& out) {
  const std::size_t n = corners.size();
  if (n < 3) return;
  if (n == 3) {
    out.push_back({corners[0], corners[1], corners[2]});
    return;
  }
  auto fan = [&] {
    for (std::size_t i = 1; i + 1 < n; ++i) out.push_back({corners[0], corners[i], corners[i + 1]});
  };
  // Newell normal: robust plane normal of a non-planar polygon.
  Vec3d normal = Vec3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3d a = positions[corners[i]].cast<double>();
    const Vec3d b = positions[corners[(i + 1) % n]].cast<double>();
    normal.x() += (a.y() - b.y()) * (a.z() + b.z());
    normal.y() += (a.z() - b.z()) * (a.x() + b.x());
    normal.z() += (a.x() - b.x()) * (a.y() + b.y());
  }
  if (!(normal.norm() > 0.0)) {
    fan();
    return;
  }
  // Project onto the plane spanned by the two axes other than the normal's dominant one,
  // ordered so that the polygon runs counter-clockwise.
  int axis = 0;
  for (int k = 1; k < 3; ++k)
    if (std::abs(normal[k]) > std::abs(normal[axis])) axis = k;
  int u = (axis + 1) % 3, v = (axis + 2) % 3;
  if (normal[axis] < 0) std::swap(u, v);
  std::vector<P2> p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = {double(positions[corners[i]][u]), double(positions[corners[i]][v])};

  bool convex = true;
  for (std::size_t i = 0; i < n && convex; ++i)
    if (cross(p[(i + n - 1) % n], p[i], p[(i + 1) % n]) < 0) convex = false;
  if (convex) {
    fan();
    return;
  }

  std::vector<std::size_t> ring(n);
  for (std::size_t i = 0; i < n; ++i) ring[i] = i;
  std::size_t start = 0;
  while (ring.size() > 3) {
    const std::size_t m = ring.size();
    std::size_t ear = m;  // none found yet
    for (std::size_t step = 0; step < m && ear == m; ++step) {
      const std::size_t k = (start + step) % m;
      const P2& a = p[ring[(k + m - 1) % m]];
      const P2& b = p[ring[k]];
      const P2& c = p[ring[(k + 1) % m]];
      if (cross(a, b, c) <= 0) continue;  // reflex or flat corner
      bool blocked = false;
      for (std::size_t j = 0; j < m && !blocked; ++j) {
        if (j == k || j == (k + m - 1) % m || j == (k + 1) % m) continue;
        const P2& q = p[ring[j]];
        if ((q.x == a.x && q.y == a.y) || (q.x == b.x && q.y == b.y) || (q.x == c.x && q.y == c.y)) continue;
        blocked = inside_or_on(q, a, b, c);
      }
      if (!blocked) ear = k;
    }
    if (ear == m) ear = start % m;  // degenerate polygon: clip anyway so that we always progress
    out.push_back({corners[ring[(ear + m - 1) % m]], corners[ring[ear]], corners[ring[(ear + 1) % m]]});
    ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(ear));
    start = ear == 0 ? 0 : ear - 1;
  }
  out.push_back({corners[ring[0]], corners[ring[1]], corners[ring[2]]});
}

std::size_t PolygonSink::add(std::span<const Vec3f> positions, std::vector<std::uint32_t>& polygon,
                             std::vector<Tri>& out) {
  ++stats_.file_faces;
  if (polygon.size() < 16) ++small_[polygon.size()];
  else ++stats_.face_sizes[polygon.size()];
  if (polygon.size() == 3 && polygon[0] != polygon[1] && polygon[1] != polygon[2] && polygon[0] != polygon[2]) {
    out.push_back({polygon[0], polygon[1], polygon[2]});
    return 1;
  }
  if (!clean_polygon(polygon, polygon)) {
    ++stats_.degenerate_faces;
    return 0;
  }
  const std::size_t before = out.size();
  triangulate_polygon(positions, polygon, out);
  return out.size() - before;
}

void PolygonSink::finish() {
  for (std::size_t k = 0; k < 16; ++k)
    if (small_[k]) {
      stats_.face_sizes[k] += small_[k];
      small_[k] = 0;
    }
}

}  // namespace boneless::detail
