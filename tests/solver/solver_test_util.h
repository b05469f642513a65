// Shared helpers for the solver tests: small meshes, marker picks, rigid motions, fold counts.
#pragma once

#include <Eigen/Geometry>
#include <random>
#include <vector>

#include "core/mesh.h"
#include "assets/shapes.h"
#include "solver/rig.h"

namespace boneless::test {

// Farthest-point picks on the mesh (Euclidean), starting at vertex `first`. Deterministic.
inline std::vector<std::uint32_t> farthest_points(const Mesh& mesh, std::size_t count, std::uint32_t first = 0) {
  std::vector<std::uint32_t> out{first};
  std::vector<float> d(mesh.vertex_count(), std::numeric_limits<float>::infinity());
  std::vector<std::uint8_t> used(mesh.vertex_count(), 0);
  // Only vertices on a triangle.
  for (const Tri& t : mesh.triangles)
    for (std::uint32_t v : t) used[v] = 1;
  while (out.size() < count) {
    const Vec3f& p = mesh.positions[out.back()];
    std::uint32_t best = 0;
    float best_d = -1.0f;
    for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v) {
      if (!used[v]) continue;
      d[v] = std::min(d[v], (mesh.positions[v] - p).squaredNorm());
      if (d[v] > best_d) best_d = d[v], best = v;
    }
    if (best_d <= 0.0f) break;
    out.push_back(best);
  }
  return out;
}

inline std::vector<MarkerBinding> bindings(const std::vector<std::uint32_t>& vertices) {
  std::vector<MarkerBinding> out;
  for (std::size_t k = 0; k < vertices.size(); ++k) out.push_back({"M" + std::to_string(k), vertices[k]});
  return out;
}

inline Eigen::Isometry3d random_rigid(std::mt19937& rng, double translation) {
  std::normal_distribution<double> g;
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  m.linear() = q.normalized().toRotationMatrix();
  m.translation() = translation * Vec3d(g(rng), g(rng), g(rng));
  return m;
}

// An open mesh: the icosphere's triangles with centroid z > -0.3 (one boundary loop).
inline Mesh open_cap(int subdivisions) {
  Mesh sphere = make_icosphere(subdivisions);
  Mesh out;
  std::vector<std::uint32_t> remap(sphere.vertex_count(), kInvalidIndex);
  for (const Tri& t : sphere.triangles) {
    const Vec3f c = (sphere.positions[t[0]] + sphere.positions[t[1]] + sphere.positions[t[2]]) / 3.0f;
    if (c.z() < -0.3f) continue;
    Tri n;
    for (int k = 0; k < 3; ++k) {
      if (remap[t[k]] == kInvalidIndex) {
        remap[t[k]] = static_cast<std::uint32_t>(out.positions.size());
        out.positions.push_back(sphere.positions[t[k]]);
      }
      n[k] = remap[t[k]];
    }
    out.triangles.push_back(n);
  }
  return out;
}

// Flipped triangles: deformed triangles whose normal points against the mean of their
// corners' deformed vertex normals (inverted within their neighbourhood), or that collapsed to
// zero area, among triangles that were not degenerate at rest and passed the same test there (a
// scan's spike or crease can point against its corners' normals at rest already: the
// armadillo has one, which no deformation turned).
inline std::size_t count_folds(std::span<const Vec3f> rest, std::span<const Vec3f> deformed, std::span<const Tri> tris) {
  const auto n0 = face_normals(rest, tris);
  const auto n1 = face_normals(deformed, tris);
  const auto vn0 = vertex_normals(rest, tris);
  const auto vn = vertex_normals(deformed, tris);
  auto against = [&](const std::vector<Vec3f>& n, const std::vector<Vec3f>& v, std::size_t f) {
    return n[f].isZero() || n[f].dot(v[tris[f][0]] + v[tris[f][1]] + v[tris[f][2]]) < 0.0f;
  };
  std::size_t flipped = 0;
  for (std::size_t f = 0; f < tris.size(); ++f)
    if (!against(n0, vn0, f) && against(n1, vn, f)) ++flipped;
  return flipped;
}

// "One limb rotated 90 degrees": the markers near the vertex farthest from the centroid (the
// tip) and beyond a pivot plane between the tip and the centroid turn by 90 degrees about an axis
// through the pivot, in the sense that takes the tip away from the centroid; every other marker
// stays at rest. Returns the targets (marker order).
inline std::vector<Vec3f> rotate_limb(const Mesh& mesh, std::span<const std::uint32_t> markers, double pivot_fraction) {
  Vec3d c = Vec3d::Zero();
  for (const Vec3f& p : mesh.positions) c += p.cast<double>();
  c /= double(mesh.vertex_count());
  std::uint32_t tip = 0;
  double far = -1.0;
  for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v) {
    const double d = (mesh.positions[v].cast<double>() - c).norm();
    if (d > far) far = d, tip = v;
  }
  const Vec3d t = mesh.positions[tip].cast<double>();
  const Vec3d pivot = t + pivot_fraction * (c - t);
  const double reach = 1.2 * (t - pivot).norm();
  const Vec3d dir = (t - c).normalized();
  const Vec3d axis = dir.cross(std::abs(dir.y()) < 0.9 ? Vec3d::UnitY() : Vec3d::UnitX()).normalized();
  Mat3d r = Eigen::AngleAxisd(0.5 * 3.14159265358979, axis).toRotationMatrix();
  if ((r.transpose() * (t - pivot) + pivot - c).norm() > (r * (t - pivot) + pivot - c).norm()) r.transposeInPlace();
  std::vector<Vec3f> out;
  for (std::uint32_t m : markers) {
    const Vec3d p = mesh.positions[m].cast<double>();
    const bool moved = (p - pivot).dot(dir) > 0.0 && (p - t).norm() < reach;
    out.push_back((moved ? Vec3d(r * (p - pivot) + pivot) : p).cast<float>());
  }
  return out;
}

}  // namespace boneless::test
