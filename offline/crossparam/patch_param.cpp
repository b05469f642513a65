// Mean-value parameterization of each patch onto its base triangle, dissertation chapter 3.1.2
// ("each patch is mapped to the corresponding base mesh triangle using mean value
// parameterization [19]"). One sparse solve per patch. Long protrusions inside a patch (a leg
// with no feature at its foot) are squeezed exponentially by any conformal map; a few rounds of
// Yoshizawa, Belyaev and Seidel's stretch reweighting (2004: w_ij <- w_ij / sigma(v_j), sigma the
// L2 stretch around v_j) spread them out again while keeping every weight positive, so the
// convex-boundary guarantee of no flipped triangle holds in every round.
#include "offline/crossparam/patch_param.h"

#include <Eigen/Sparse>
#include <Eigen/SparseLU>
#include <cmath>

#include "core/error.h"

namespace boneless::crossparam {
namespace {

struct PatchSolve {
  std::vector<std::uint32_t> boundary, inner;
};

// L2 stretch (Sander et al.) of the map from the 2D triangle to the 3D triangle, and its 3D area.
std::pair<double, double> l2_stretch(const Vec2d& q0, const Vec2d& q1, const Vec2d& q2, const Vec3d& p0,
                                     const Vec3d& p1, const Vec3d& p2) {
  const double a2 = signed_area(q0, q1, q2);
  const double a3 = 0.5 * (p1 - p0).cross(p2 - p0).norm();
  if (!(a2 > 1e-300)) return {1e6, a3};
  const Vec3d ss = (p0 * (q1.y() - q2.y()) + p1 * (q2.y() - q0.y()) + p2 * (q0.y() - q1.y())) / (2 * a2);
  const Vec3d st = (p0 * (q2.x() - q1.x()) + p1 * (q0.x() - q2.x()) + p2 * (q1.x() - q0.x())) / (2 * a2);
  return {std::sqrt(0.5 * (ss.squaredNorm() + st.squaredNorm())), a3};
}

}  // namespace

std::vector<BaseLoc> parameterize_patches(const RefinableMesh& mesh, const Layout& layout, const BaseMesh& base,
                                          MeanValueWeights& weights, int side, int stretch_rounds) {
  const std::size_t n = mesh.vertex_count();
  const std::size_t patches = layout.triangles.size();
  std::vector<BaseLoc> loc(n);
  const auto& corner = equilateral();
  std::vector<Vec2d> uv(n, Vec2d::Zero());
  std::vector<std::uint32_t> local(n, kInvalidIndex);
  std::vector<PatchSolve> patch(patches);
  // Boundaries: the three paths of each patch, by arc length (fixed through all rounds).
  std::vector<std::vector<Vec2d>> boundary_uv(patches);
  for (std::uint32_t t = 0; t < patches; ++t) {
    for (int k = 0; k < 3; ++k) {
      const LayoutEdge& e = layout.edges[layout.triangle_edges[t][k]];
      std::vector<std::uint32_t> path = e.path[side];
      if (e.a != layout.triangles[t][k]) std::reverse(path.begin(), path.end());
      double total = 0;
      for (std::size_t i = 0; i + 1 < path.size(); ++i) total += (mesh.position(path[i + 1]) - mesh.position(path[i])).norm();
      double run = 0;
      for (std::size_t i = 0; i + 1 < path.size(); ++i) {  // the last vertex starts the next side
        if (i > 0) run += (mesh.position(path[i]) - mesh.position(path[i - 1])).norm();
        const double s = total > 0 ? run / total : double(i) / double(path.size() - 1);
        const std::uint32_t v = path[i];
        patch[t].boundary.push_back(v);
        boundary_uv[t].push_back((1 - s) * corner[k] + s * corner[(k + 1) % 3]);
        if (loc[v].tri == kInvalidIndex) {
          BaseLoc b{t, Vec3d::Zero()};
          b.w[k] = 1 - s;
          b.w[(k + 1) % 3] += s;
          loc[v] = b;
        }
      }
    }
  }
  for (std::uint32_t v = 0; v < n; ++v)
    if (layout.patch_of[side][v] != kInvalidIndex) patch[layout.patch_of[side][v]].inner.push_back(v);

  std::vector<double> stretch_sum(n), area_sum(n);
  for (int round = 0; round <= stretch_rounds; ++round) {
    std::fill(stretch_sum.begin(), stretch_sum.end(), 0.0);
    std::fill(area_sum.begin(), area_sum.end(), 0.0);
    for (std::uint32_t t = 0; t < patches; ++t) {
      const PatchSolve& p = patch[t];
      for (std::size_t i = 0; i < p.boundary.size(); ++i) uv[p.boundary[i]] = boundary_uv[t][i];
      if (p.inner.empty()) continue;
      for (std::size_t i = 0; i < p.inner.size(); ++i) local[p.inner[i]] = static_cast<std::uint32_t>(i);
      // Interior: sum_j w_ij (u_i - u_j) = 0.
      std::vector<Eigen::Triplet<double>> entries;
      Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(Eigen::Index(p.inner.size()), 2);
      for (std::size_t i = 0; i < p.inner.size(); ++i) {
        const std::uint32_t v = p.inner[i];
        entries.emplace_back(Eigen::Index(i), Eigen::Index(i), 1.0);
        for (std::uint32_t k = weights.offset[v]; k < weights.offset[v + 1]; ++k) {
          const std::uint32_t u = weights.ring[k];
          const double w = weights.weight[k];
          if (layout.patch_of[side][u] == t) {
            entries.emplace_back(Eigen::Index(i), Eigen::Index(local[u]), -w);
          } else {
            rhs(Eigen::Index(i), 0) += w * uv[u].x();
            rhs(Eigen::Index(i), 1) += w * uv[u].y();
          }
        }
      }
      Eigen::SparseMatrix<double> a(Eigen::Index(p.inner.size()), Eigen::Index(p.inner.size()));
      a.setFromTriplets(entries.begin(), entries.end());
      Eigen::SparseLU<Eigen::SparseMatrix<double>> solver;
      solver.compute(a);
      BONELESS_ASSERT(solver.info() == Eigen::Success, "mean-value system must be non-singular");
      const Eigen::MatrixXd x = solver.solve(rhs);
      for (std::size_t i = 0; i < p.inner.size(); ++i) uv[p.inner[i]] = Vec2d(x(Eigen::Index(i), 0), x(Eigen::Index(i), 1));
      if (round == stretch_rounds) continue;
      // Stretch of the triangles around interior vertices, normalised by the patch's scale.
      std::vector<std::pair<std::uint32_t, std::pair<double, double>>> tri_stretch;
      double area2 = 0, area3 = 0;
      std::vector<std::uint32_t> ring;
      for (std::uint32_t v : p.inner) {
        mesh.one_ring(v, ring);
        for (std::size_t k = 0; k < ring.size(); ++k) {
          const std::uint32_t b = ring[k], c = ring[(k + 1) % ring.size()];
          if (local[b] != kInvalidIndex && b < v) continue;  // count each triangle once
          if (local[c] != kInvalidIndex && c < v) continue;
          const auto s = l2_stretch(uv[v], uv[b], uv[c], mesh.position(v), mesh.position(b), mesh.position(c));
          area2 += std::max(0.0, signed_area(uv[v], uv[b], uv[c]));
          area3 += s.second;
          for (std::uint32_t x : {v, b, c}) tri_stretch.push_back({x, s});
        }
      }
      const double scale2 = area3 > 0 ? area2 / area3 : 1.0;
      for (const auto& [x, s] : tri_stretch) {
        stretch_sum[x] += s.second * s.first * s.first * scale2;
        area_sum[x] += s.second;
      }
      for (std::uint32_t v : p.inner) local[v] = kInvalidIndex;
    }
    if (round == stretch_rounds) break;
    // w_ij <- w_ij / sigma(v_j), renormalised.
    for (std::uint32_t v = 0; v < n; ++v) {
      double sum = 0;
      for (std::uint32_t k = weights.offset[v]; k < weights.offset[v + 1]; ++k) {
        const std::uint32_t u = weights.ring[k];
        const double sigma = area_sum[u] > 0 ? std::sqrt(stretch_sum[u] / area_sum[u]) : 1.0;
        weights.weight[k] /= std::clamp(sigma, 1e-3, 1e3);
        sum += weights.weight[k];
      }
      for (std::uint32_t k = weights.offset[v]; k < weights.offset[v + 1]; ++k) weights.weight[k] /= sum;
    }
  }
  for (std::uint32_t t = 0; t < patches; ++t)
    for (std::uint32_t v : patch[t].inner) {
      Vec3d w = barycentric(uv[v], corner[0], corner[1], corner[2]).cwiseMax(0.0);
      w /= w.sum();
      loc[v] = {t, w};
    }
  for (std::uint32_t v = 0; v < n; ++v) BONELESS_ASSERT(loc[v].tri != kInvalidIndex, "every vertex is placed");
  return loc;
}

}  // namespace boneless::crossparam
