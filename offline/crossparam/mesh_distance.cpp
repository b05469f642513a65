// Sampled two-sided Hausdorff distance between triangle meshes (issue 16: compatible meshes
// within 0.5 % of the diagonal), exact point-to-triangle distances through a uniform grid.
#include "offline/crossparam/mesh_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace boneless::crossparam {

double point_triangle_distance(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  // Ericson, Real-Time Collision Detection, 5.1.5.
  const Vec3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return ap.norm();
  const Vec3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + ab * (d1 / (d1 - d3)))).norm();
  const Vec3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + ac * (d2 / (d2 - d6)))).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).norm();
  const double den = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * den) + ac * (vc * den))).norm();
}

TriangleGrid::TriangleGrid(const Mesh& mesh) : mesh_(&mesh), box_(bounding_box(mesh.positions)) {
  const Vec3f e = box_.extent();
  const double volume = std::max(1e-30, double(e.x()) * e.y() * e.z());
  cell_ = float(std::cbrt(volume / std::max<std::size_t>(1, mesh.triangle_count())) * 1.5);
  if (!(cell_ > 0)) cell_ = std::max(1e-6f, e.maxCoeff() / 64);
  for (int i = 0; i < 3; ++i) n_[i] = std::clamp(int(e[i] / cell_) + 1, 1, 512);
  cells_.assign(std::size_t(n_[0]) * n_[1] * n_[2], {});
  for (std::uint32_t t = 0; t < mesh.triangle_count(); ++t) {
    BoundingBox b;
    for (std::uint32_t v : mesh.triangles[t]) b.extend(mesh.positions[v]);
    int lo[3], hi[3];
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::clamp(int((b.min[i] - box_.min[i]) / cell_), 0, n_[i] - 1);
      hi[i] = std::clamp(int((b.max[i] - box_.min[i]) / cell_), 0, n_[i] - 1);
    }
    for (int z = lo[2]; z <= hi[2]; ++z)
      for (int y = lo[1]; y <= hi[1]; ++y)
        for (int x = lo[0]; x <= hi[0]; ++x) cells_[(std::size_t(z) * n_[1] + y) * n_[0] + x].push_back(t);
  }
}

double TriangleGrid::distance(const Vec3f& p) const {
  int c[3];
  for (int i = 0; i < 3; ++i) c[i] = std::clamp(int((p[i] - box_.min[i]) / cell_), 0, n_[i] - 1);
  // Distance from p to the grid box, so cells are searched in rings around p's clamped cell.
  const Vec3f outside = (box_.min - p).cwiseMax(p - box_.max).cwiseMax(0.0f);
  double best = std::numeric_limits<double>::infinity();
  const int most = std::max({n_[0], n_[1], n_[2]});
  const Vec3d pd = p.cast<double>();
  for (int r = 0; r <= most; ++r) {
    // Any triangle in ring r or beyond is at least (r - 1) cells away (plus outside distance).
    if (r > 0 && best < std::max((r - 1) * double(cell_), double(outside.norm()))) break;
    for (int z = c[2] - r; z <= c[2] + r; ++z)
      for (int y = c[1] - r; y <= c[1] + r; ++y)
        for (int x = c[0] - r; x <= c[0] + r; ++x) {
          if (std::max({std::abs(x - c[0]), std::abs(y - c[1]), std::abs(z - c[2])}) != r) continue;
          if (x < 0 || y < 0 || z < 0 || x >= n_[0] || y >= n_[1] || z >= n_[2]) continue;
          for (std::uint32_t t : cells_[(std::size_t(z) * n_[1] + y) * n_[0] + x]) {
            const Tri& tri = mesh_->triangles[t];
            best = std::min(best, point_triangle_distance(pd, mesh_->positions[tri[0]].cast<double>(),
                                                          mesh_->positions[tri[1]].cast<double>(),
                                                          mesh_->positions[tri[2]].cast<double>()));
          }
        }
  }
  return best;
}

double directed_hausdorff(const Mesh& from, const Mesh& to) {
  const TriangleGrid grid(to);
  double worst = 0;
  for (const Vec3f& p : from.positions) worst = std::max(worst, grid.distance(p));
  for (const Tri& t : from.triangles) {
    const Vec3f& a = from.positions[t[0]];
    const Vec3f& b = from.positions[t[1]];
    const Vec3f& c = from.positions[t[2]];
    worst = std::max({worst, grid.distance((a + b + c) / 3.0f), grid.distance(0.5f * (a + b)),
                      grid.distance(0.5f * (b + c)), grid.distance(0.5f * (c + a))});
  }
  return worst;
}

double hausdorff(const Mesh& x, const Mesh& y) { return std::max(directed_hausdorff(x, y), directed_hausdorff(y, x)); }

}  // namespace boneless::crossparam
