// Locating points through the base domain, dissertation chapter 3.1.2: every refined triangle's
// image is registered in a grid over each base triangle it may cover (its chart centre and, when
// it straddles a patch boundary, the neighbour), so a base location finds its triangle in O(1).
#include "offline/crossparam/surface_map.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "offline/crossparam/smoothing.h"

namespace boneless::crossparam {
namespace {

// Affine map taking points a[i] to b[i].
struct Affine {
  Eigen::Matrix2d m;
  Vec2d t;
  Vec2d operator()(const Vec2d& p) const { return m * p + t; }
};

Affine affine_from(const std::array<Vec2d, 3>& a, const std::array<Vec2d, 3>& b) {
  Eigen::Matrix2d pa, pb;
  pa << a[1] - a[0], a[2] - a[0];
  pb << b[1] - b[0], b[2] - b[0];
  Affine f;
  f.m = pb * pa.inverse();
  f.t = b[0] - f.m * a[0];
  return f;
}

constexpr double kHeight = 0.8660254037844386;

}  // namespace

Vec3d barycentric3(const Vec3d& q, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  const Vec3d e0 = b - a, e1 = c - a, d = q - a;
  const double d00 = e0.dot(e0), d01 = e0.dot(e1), d11 = e1.dot(e1), d20 = d.dot(e0), d21 = d.dot(e1);
  const double den = d00 * d11 - d01 * d01;
  if (!(std::abs(den) > 1e-12 * d00 * d11)) {
    // A degenerate (collinear) triangle: weights of q's projection on its longest edge.
    const Vec3d p[3] = {a, b, c};
    int k = 0;
    double longest = -1;
    for (int i = 0; i < 3; ++i)
      if ((p[(i + 1) % 3] - p[i]).squaredNorm() > longest) longest = (p[(i + 1) % 3] - p[i]).squaredNorm(), k = i;
    Vec3d w = Vec3d::Zero();
    if (!(longest > 0)) {
      w[0] = 1;
      return w;
    }
    const double t = std::clamp((q - p[k]).dot(p[(k + 1) % 3] - p[k]) / longest, 0.0, 1.0);
    w[k] = 1 - t;
    w[(k + 1) % 3] = t;
    return w;
  }
  const double v = (d11 * d20 - d01 * d21) / den, w = (d00 * d21 - d01 * d20) / den;
  return Vec3d(1 - v - w, v, w);
}

BaseMap::BaseMap(const RefinableMesh& mesh, std::span<const Tri> input_triangles, const std::vector<BaseLoc>& loc,
                 const BaseMesh& base, const std::vector<Chart>& charts)
    : mesh_(&mesh), loc_(&loc), base_(&base), charts_(&charts), input_tris_(input_triangles) {
  const std::size_t nf = mesh.face_count();
  face_center_.assign(nf, kInvalidIndex);
  face_chart_.resize(nf);
  grids_.resize(base.tri.size());
  std::vector<std::array<std::uint32_t, 2>> regions(nf);
  double distortion_sum = 0;
  for (std::uint32_t f = 0; f < nf; ++f) {
    const Tri& t = mesh.triangle(f);
    std::vector<std::uint32_t> candidates;
    for (std::uint32_t v : t) {
      const std::uint32_t b = loc[v].tri;
      candidates.push_back(b);
      for (std::uint32_t x : base.neighbor[b]) candidates.push_back(x);
    }
    for (std::uint32_t c : candidates) {
      const Chart& chart = charts[c];
      unsigned m[3];
      for (int i = 0; i < 3; ++i) m[i] = chart.regions_of(loc[t[i]]);
      if (!masks_share_pair(m[0], m[1], m[2])) continue;
      int flap = -1;
      if (!(m[0] & m[1] & m[2] & 1u))
        for (int j = 0; j < 3 && flap < 0; ++j) {
          const unsigned r = 1u | (2u << j);
          if ((m[0] & r) && (m[1] & r) && (m[2] & r)) flap = j;
        }
      for (int i = 0; i < 3; ++i) {
        const int r = (m[i] & 1u) ? 0 : 1 + flap;
        face_chart_[f][i] = chart.position(loc[t[i]], r);
      }
      face_center_[f] = c;
      regions[f] = {c, flap >= 0 ? chart.region_triangle(1 + flap) : kInvalidIndex};
      break;
    }
    BONELESS_ASSERT(face_center_[f] != kInvalidIndex, "every triangle lies in one chart");
    const auto& q = face_chart_[f];
    const double area = signed_area(q[0], q[1], q[2]);
    if (area <= 0) ++flipped_;
    if (std::abs(area) < 1e-14) ++degenerate_;
    // Distortion: singular values of the map from the 3D triangle (local frame) to its image.
    const Vec3d p0 = mesh.position(t[0]), e1 = mesh.position(t[1]) - p0, e2 = mesh.position(t[2]) - p0;
    const double l1 = e1.norm();
    const Vec3d x = e1 / l1, nrm = e1.cross(e2);
    if (l1 > 0 && nrm.norm() > 0) {
      const Vec3d y = nrm.normalized().cross(x);
      Eigen::Matrix2d s, d;
      s << l1, e2.dot(x), 0, e2.dot(y);
      d << q[1] - q[0], q[2] - q[0];
      const Eigen::Matrix2d j = d * s.inverse();
      const Eigen::JacobiSVD<Eigen::Matrix2d> svd(j);
      const double ratio = svd.singularValues()[1] > 0 ? svd.singularValues()[0] / svd.singularValues()[1] : 1e9;
      distortion_sum += ratio;
      distortion_max_ = std::max(distortion_max_, ratio);
    }
  }
  distortion_mean_ = nf ? distortion_sum / double(nf) : 0;

  // Register every face's image in the canonical frame of each base triangle it touches.
  const auto& eq = equilateral();
  for (std::uint32_t f = 0; f < nf; ++f) {
    const Chart& chart = charts[face_center_[f]];
    for (int r = 0; r < 4; ++r) {
      const std::uint32_t x = chart.region_triangle(r);
      if (r > 0 && x != regions[f][1]) continue;
      const Affine to_x = affine_from(chart.corners(r), eq);
      Entry e{f, {to_x(face_chart_[f][0]), to_x(face_chart_[f][1]), to_x(face_chart_[f][2])}};
      grids_[x].entries.push_back(e);
    }
  }
  for (Grid& g : grids_) {
    g.size = std::max(1, int(std::sqrt(double(g.entries.size()) / 2.0)));
    g.cells.assign(std::size_t(g.size * g.size), {});
    for (std::uint32_t i = 0; i < g.entries.size(); ++i) {
      const auto& c = g.entries[i].corner;
      double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
      for (const Vec2d& p : c) {
        x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x());
        y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
      }
      const auto cell = [&](double v, double scale) { return std::clamp(int(std::floor(v / scale * g.size)), 0, g.size - 1); };
      if (x1 < -1e-9 || x0 > 1 + 1e-9 || y1 < -1e-9 || y0 > kHeight + 1e-9) continue;
      for (int cy = cell(y0 - 1e-9, kHeight); cy <= cell(y1 + 1e-9, kHeight); ++cy)
        for (int cx = cell(x0 - 1e-9, 1.0); cx <= cell(x1 + 1e-9, 1.0); ++cx)
          g.cells[std::size_t(cy * g.size + cx)].push_back(i);
    }
  }

  input_children_.assign(input_tris_.size(), {});
  for (std::uint32_t f = 0; f < nf; ++f) input_children_[mesh.input_face(f)].push_back(f);
  vertex_face_.assign(mesh.input_vertex_count(), kInvalidIndex);
  for (std::uint32_t f = 0; f < input_tris_.size(); ++f)
    for (std::uint32_t v : input_tris_[f]) vertex_face_[v] = f;
}

Vec3d BaseMap::position(const MeshPoint& p) const {
  const Tri& t = input_tris_[p.tri];
  return p.w[0] * mesh_->position(t[0]) + p.w[1] * mesh_->position(t[1]) + p.w[2] * mesh_->position(t[2]);
}

MeshPoint BaseMap::at_vertex(std::uint32_t v) const {
  MeshPoint p{vertex_face_[v], Vec3d::Zero()};
  const Tri& t = input_tris_[p.tri];
  for (int i = 0; i < 3; ++i)
    if (t[i] == v) p.w[i] = 1;
  return p;
}

MeshPoint BaseMap::to_input(std::uint32_t face, const Vec3d& w) const {
  const Tri& r = mesh_->triangle(face);
  const Vec3d q = w[0] * mesh_->position(r[0]) + w[1] * mesh_->position(r[1]) + w[2] * mesh_->position(r[2]);
  const std::uint32_t t = mesh_->input_face(face);
  const Tri& c = input_tris_[t];
  Vec3d b = barycentric3(q, mesh_->position(c[0]), mesh_->position(c[1]), mesh_->position(c[2])).cwiseMax(0.0);
  const double sum = b.sum();
  b = sum > 0 ? Vec3d(b / sum) : Vec3d(1.0 / 3, 1.0 / 3, 1.0 / 3);
  return {t, b};
}

BaseLoc BaseMap::to_base(const MeshPoint& p) const {
  const Vec3d q = position(p);
  std::uint32_t best = kInvalidIndex;
  Vec3d best_w;
  double best_min = -1e300;
  for (std::uint32_t f : input_children_[p.tri]) {
    const Tri& r = mesh_->triangle(f);
    const Vec3d w = barycentric3(q, mesh_->position(r[0]), mesh_->position(r[1]), mesh_->position(r[2]));
    if (w.minCoeff() > best_min) {
      best_min = w.minCoeff();
      best = f;
      best_w = w;
    }
  }
  Vec3d w = best_w.cwiseMax(0.0);
  w /= w.sum();
  const auto& c = face_chart_[best];
  const Vec2d at = w[0] * c[0] + w[1] * c[1] + w[2] * c[2];
  const Chart& chart = (*charts_)[face_center_[best]];
  if (auto l = chart.locate(at, 1e-9)) return *l;
  // Rounding put the point just outside the chart's four triangles: take the nearest corner
  // of the face instead (its weights are valid).
  return (*loc_)[mesh_->triangle(best)[w[0] >= w[1] && w[0] >= w[2] ? 0 : w[1] >= w[2] ? 1 : 2]];
}

MeshPoint BaseMap::from_base(const BaseLoc& p) const {
  const auto& eq = equilateral();
  std::uint32_t best_face = kInvalidIndex;
  Vec3d best_w = Vec3d::Zero();
  double best_min = -1e300;
  const auto search = [&](std::uint32_t x, const Vec3d& w, bool all) {
    const Grid& g = grids_[x];
    const Vec2d q = w[0] * eq[0] + w[1] * eq[1] + w[2] * eq[2];
    const int cx = std::clamp(int(std::floor(q.x() * g.size)), 0, g.size - 1);
    const int cy = std::clamp(int(std::floor(q.y() / kHeight * g.size)), 0, g.size - 1);
    const auto test = [&](std::uint32_t i) {
      const Entry& e = g.entries[i];
      const Vec3d b = barycentric(q, e.corner[0], e.corner[1], e.corner[2]);
      if (std::isfinite(b.minCoeff()) && b.minCoeff() > best_min) {
        best_min = b.minCoeff();
        best_face = e.face;
        best_w = b;
      }
    };
    if (all) {
      for (std::uint32_t i = 0; i < g.entries.size(); ++i) test(i);
    } else {
      for (std::uint32_t i : g.cells[std::size_t(cy * g.size + cx)]) test(i);
    }
  };
  search(p.tri, p.w, false);
  if (best_min < -1e-9) {
    // On a patch boundary the covering triangle may be registered with the neighbour only.
    for (std::uint32_t x : base_->neighbor[p.tri])
      if (auto w = base_->express_in(p, x)) search(x, *w, false);
  }
  if (best_min < -1e-6) search(p.tri, p.w, true);
  BONELESS_ASSERT(best_face != kInvalidIndex, "a base triangle holds at least one mesh triangle");
  Vec3d w = best_w.cwiseMax(0.0);
  w /= w.sum();
  return to_input(best_face, w);
}

std::vector<std::uint32_t> BaseMap::input_face_patches() const {
  std::vector<std::uint32_t> out(input_tris_.size());
  for (std::uint32_t t = 0; t < input_tris_.size(); ++t)
    out[t] = to_base({t, Vec3d(1.0 / 3, 1.0 / 3, 1.0 / 3)}).tri;
  return out;
}

}  // namespace boneless::crossparam
