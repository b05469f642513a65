// Contour-driven deformation (dissertation chapter 8, 8.1.3: "The mean-value encoding provides a
// closed form formulation which can be augmented to support the required types of constraints"):
//
//   E(V) = G(V) + sum_c w_c dist(v_c, ray_c)^2 + sum_n w_n sum_{j in ring(n)} ((v_j - v_n) . n_n)^2
//
// with G(V) = 1/2 sum_i ||v_i - F_i(V)||^2 (chapter 6, eq. 6.3) and F_i(V) = sum_j w_ij p_j + h_i n_i
// (eq. 6.2). We write F_i(V) = W_i V + D_i(V): W_i V is linear in the ring, D_i the detail along
// the ring's normal, which rotates with the ring. Each local-global round freezes D (the ring
// frames at the current V) and every pull's target at its nearest admissible point (the foot of
// v on its ray; the foot of F_v(V) for a hard pull, so the depth of a user point follows its
// ring; the current edge with its normal component removed), and solves the quadratic that
// remains: (A^T A + C) V = A^T D + C T, A = I - W, the same matrix for x, y and z, factored once
// per call since the pulls are fixed within it. The frozen-target terms majorise the ray and
// normal terms, so only the rotation of D is approximate; it is re-taken every round. A round
// whose result does not lower the exact objective (the frozen frames overshoot on large
// rotations) is replaced by a Gauss-Newton step on that objective with the same matrix as its
// approximate Hessian and a halving line search, so the objective never increases.
#include "offline/contours/deformer.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace boneless::contours {

using SpMat = Eigen::SparseMatrix<double>;

ContourDeformer::ContourDeformer(std::span<const Vec3d> rest, std::span<const Tri> triangles)
    : encoding_(rest, triangles), n_(rest.size()) {
  BoundingBox box;
  for (const Vec3d& p : rest) box.extend(p.cast<float>());
  diagonal_ = std::max(1e-12, double(box.diagonal()));
  double sum = 0.0;
  for (const Tri& t : triangles)
    for (int k = 0; k < 3; ++k) sum += (rest[t[k]] - rest[t[(k + 1) % 3]]).norm();
  edge_ = triangles.empty() ? 1.0 : std::max(1e-12, sum / double(3 * triangles.size()));

  std::vector<Eigen::Triplet<double>> trip, zeros;
  for (std::uint32_t i = 0; i < n_; ++i) {
    zeros.emplace_back(i, i, 0.0);
    const auto ring = encoding_.ring(i);
    for (std::uint32_t j : ring) {
      zeros.emplace_back(i, j, 0.0);
      zeros.emplace_back(j, i, 0.0);
    }
    if (!encoding_.encoded(i)) continue;
    trip.emplace_back(i, i, 1.0);
    const auto w = encoding_.linear_weights(i);
    for (std::size_t k = 0; k < ring.size(); ++k) trip.emplace_back(i, ring[k], -w[k]);
  }
  a_.resize(Eigen::Index(n_), Eigen::Index(n_));
  a_.setFromTriplets(trip.begin(), trip.end());
  const auto nn = Eigen::Index(n_);
  SpMat z(nn, nn);
  z.setFromTriplets(zeros.begin(), zeros.end());
  ata_ = SpMat(a_.transpose() * a_) + z;
  ata_.makeCompressed();
}

ContourDeformer::~ContourDeformer() = default;

double ContourDeformer::energy(std::span<const Vec3d> positions) const {
  return encoding_.energy(positions) / (diagonal_ * diagonal_);
}

DeformStats ContourDeformer::deform(std::vector<Vec3d>& positions, std::span<const RayPull> rays,
                                    std::span<const NormalPull> normals, const DeformOptions& options) {
  DeformStats stats;
  BONELESS_ASSERT(positions.size() == n_, "positions must have one entry per vertex");
  if (rays.empty()) {
    stats.energy = energy(positions);
    return stats;
  }
  // The system matrix: A^T A + the pulls' (isotropic) weights + a tiny ridge.
  std::vector<Eigen::Triplet<double>> trip;
  for (std::uint32_t i = 0; i < n_; ++i) trip.emplace_back(i, i, 1e-9);
  for (const RayPull& r : rays) trip.emplace_back(r.vertex, r.vertex, r.hard ? options.hard_weight : r.weight);
  for (const NormalPull& np : normals) {
    const auto ring = encoding_.ring(np.vertex);
    for (std::uint32_t j : ring) {
      trip.emplace_back(np.vertex, np.vertex, np.weight);
      trip.emplace_back(j, j, np.weight);
      trip.emplace_back(np.vertex, j, -np.weight);
      trip.emplace_back(j, np.vertex, -np.weight);
    }
  }
  const auto nn = Eigen::Index(n_);
  SpMat extra(nn, nn);
  extra.setFromTriplets(trip.begin(), trip.end());
  SpMat m = ata_ + extra;
  m.makeCompressed();
  if (!analysed_) {
    ldlt_.analyzePattern(m);
    analysed_ = true;
  }
  ldlt_.factorize(m);
  if (ldlt_.info() != Eigen::Success) {
    ldlt_.compute(m);
    if (ldlt_.info() != Eigen::Success) {
      stats.energy = energy(positions);
      return stats;
    }
  }

  const double hard_weight = options.hard_weight;
  auto weight_of = [&](const RayPull& r) { return r.hard ? hard_weight : r.weight; };
  // The exact objective: G + 1/2 sum w dist(v, ray)^2 + 1/2 sum w sum_ring ((v_j - v) . n)^2, and
  // (when `grad` is non-null) its gradient.
  auto objective = [&](const std::vector<Vec3d>& p, std::vector<Vec3d>* grad) {
    double e = grad ? encoding_.gradient(p, *grad) : encoding_.energy(p);
    for (const RayPull& r : rays) {
      const Vec3d d = p[r.vertex] - r.eye;
      const Vec3d perp = d - d.dot(r.direction) * r.direction;
      e += 0.5 * weight_of(r) * perp.squaredNorm();
      if (grad) (*grad)[r.vertex] += weight_of(r) * perp;
    }
    for (const NormalPull& np : normals)
      for (std::uint32_t j : encoding_.ring(np.vertex)) {
        const double s = (p[j] - p[np.vertex]).dot(np.normal);
        e += 0.5 * np.weight * s * s;
        if (grad) {
          (*grad)[j] += np.weight * s * np.normal;
          (*grad)[np.vertex] -= np.weight * s * np.normal;
        }
      }
    return e;
  };

  Eigen::MatrixXd rhs(Eigen::Index(n_), 3), detail(Eigen::Index(n_), 3), x(Eigen::Index(n_), 3);
  std::vector<Vec3d> trial(n_), grad;
  double current = objective(positions, nullptr);
  for (int round = 0; round < options.max_iterations; ++round) {
    // Local step: the mean-value detail D_i = F_i(V) - W_i V in the current ring frames, and
    // each pull's target.
    for (std::uint32_t i = 0; i < n_; ++i) {
      Vec3d d = Vec3d::Zero();
      if (encoding_.encoded(i)) {
        d = encoding_.decode(i, positions);
        const auto ring = encoding_.ring(i);
        const auto w = encoding_.linear_weights(i);
        for (std::size_t k = 0; k < ring.size(); ++k) d -= w[k] * positions[ring[k]];
      }
      detail.row(i) = d.transpose();
    }
    rhs = a_.transpose() * detail;
    for (std::uint32_t i = 0; i < n_; ++i) rhs.row(i) += 1e-9 * positions[i].transpose();
    for (const RayPull& r : rays) {
      const Vec3d from = r.hard ? encoding_.decode(r.vertex, positions) : positions[r.vertex];
      const double s = std::max(0.0, (from - r.eye).dot(r.direction));
      const Vec3d foot = r.eye + s * r.direction;
      rhs.row(r.vertex) += weight_of(r) * foot.transpose();
    }
    for (const NormalPull& np : normals) {
      for (std::uint32_t j : encoding_.ring(np.vertex)) {
        const Vec3d e = positions[j] - positions[np.vertex];
        const Vec3d target = e - e.dot(np.normal) * np.normal;
        rhs.row(j) += np.weight * target.transpose();
        rhs.row(np.vertex) -= np.weight * target.transpose();
      }
    }
    // Global step.
    x = ldlt_.solve(rhs);
    bool accepted = false;
    if (x.allFinite()) {
      for (std::uint32_t i = 0; i < n_; ++i) trial[i] = x.row(i).transpose();
      const double e = objective(trial, nullptr);
      if (std::isfinite(e) && e < current) {
        accepted = true;
        current = e;
      }
    }
    if (!accepted) {
      // The frozen frames overshot: a Gauss-Newton step on the exact objective with the same
      // matrix as its approximate Hessian, halved until it lowers the objective.
      objective(positions, &grad);
      for (std::uint32_t i = 0; i < n_; ++i) rhs.row(i) = -grad[i].transpose();
      x = ldlt_.solve(rhs);
      if (!x.allFinite()) break;
      double alpha = 1.0;
      for (int ls = 0; ls < 12 && !accepted; ++ls, alpha *= 0.5) {
        for (std::uint32_t i = 0; i < n_; ++i) trial[i] = positions[i] + alpha * Vec3d(x.row(i).transpose());
        const double e = objective(trial, nullptr);
        if (std::isfinite(e) && e < current) {
          accepted = true;
          current = e;
        }
      }
      if (!accepted) break;
    }
    double step = 0.0;
    for (std::uint32_t i = 0; i < n_; ++i) step = std::max(step, (trial[i] - positions[i]).norm());
    positions.swap(trial);
    stats.iterations = round + 1;
    stats.max_step = step / edge_;
    if (stats.max_step < options.tolerance) break;
  }
  stats.energy = energy(positions);
  return stats;
}

}  // namespace boneless::contours
