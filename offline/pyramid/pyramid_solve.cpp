// The deformation solve of dissertation chapter 5.1 ("Deformation", steps 1-3, with the
// stretch scaling of the weights), each round of local updates solved at once with a matrix
// factored once: see pyramid_solve.h for the splitting and why.
#include "offline/pyramid/pyramid_solve.h"

#include <Eigen/SVD>
#include <Eigen/Sparse>
#include <algorithm>
#include <chrono>
#include <cmath>

#ifdef BONELESS_PYRAMID_CHOLMOD
#include <Eigen/CholmodSupport>
#else
#include <Eigen/SparseCholesky>
#endif

#include "core/error.h"
#include "core/mesh.h"
#include "core/thread_pool.h"

namespace boneless::pyramid {
namespace {

// Proximal weight on the free vertices' previous positions: fixes the translation of parts
// without a handle (the only null space of the frozen system) and vanishes at a fixed point.
constexpr double kProximal = 1e-9;
// Halvings of a round's step before the round is given up.
constexpr int kMaxBacktracks = 6;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The rest mean-value weights of a closed ring from its stored angles and lengths (normalised);
// uniform 1/m for open fans and rings without coordinates.
void row_weights(RingKind kind, const double* alpha, const double* length, std::uint32_t m, double* w) {
  double sum = 0;
  if (kind == RingKind::kClosed) {
    for (std::uint32_t k = 0; k < m; ++k) {
      w[k] = (std::tan(0.5 * alpha[(k + m - 1) % m]) + std::tan(0.5 * alpha[k])) / length[k];
      sum += w[k];
    }
  }
  if (kind != RingKind::kClosed || !(std::abs(sum) > 1e-300) || !std::isfinite(sum)) {
    for (std::uint32_t k = 0; k < m; ++k) w[k] = 1.0 / m;
    return;
  }
  for (std::uint32_t k = 0; k < m; ++k) w[k] /= sum;
}

// Sum over the encoded vertices of the projected edge lengths ||v' - q'_k|| of `x`.
double projected_length_sum(const Rings& rings, const MeshCoordinates& coords, std::span<const Vec3d> x) {
  double total = 0;
  std::vector<Vec3d> ring;
  for (std::uint32_t v = 0; v < rings.vertex_count(); ++v) {
    if (coords.kind[v] == RingKind::kNone) continue;
    ring.clear();
    for (std::uint32_t j : rings.ring(v)) ring.push_back(x[j]);
    Vec3d c, n;
    if (!ring_frame(ring, c, n)) continue;
    const Vec3d vp = x[v] - (x[v] - c).dot(n) * n;
    for (const Vec3d& q : ring) total += ((q - (q - c).dot(n) * n) - vp).norm();
  }
  return total;
}

double stored_length_sum(const Rings& rings, const MeshCoordinates& coords) {
  double total = 0;
  for (std::uint32_t v = 0; v < rings.vertex_count(); ++v) {
    if (coords.kind[v] == RingKind::kNone) continue;
    for (std::uint32_t k = rings.offsets[v]; k < rings.offsets[v + 1]; ++k) total += coords.length[k];
  }
  return total;
}

}  // namespace

struct Solver::Factor {
#ifdef BONELESS_PYRAMID_CHOLMOD
  Eigen::CholmodDecomposition<Eigen::SparseMatrix<double>> solver;
#else
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
#endif
  Eigen::SparseMatrix<double> af;  // rows x free columns
  bool analysed = false;
};

Solver::Solver(std::span<const Vec3d> rest, std::span<const Tri> triangles, std::span<const std::uint32_t> handles,
               unsigned threads)
    : rest_(rest.begin(), rest.end()), handles_(handles.begin(), handles.end()) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t n = rest.size();
  if (threads > 1) pool_ = std::make_unique<ThreadPool>(threads);
  rings_ = build_rings(n, triangles);
  coords_ = compute_mesh_coordinates(rings_, rest_);
  BoundingBox box;
  for (const Vec3d& p : rest_) box.extend(p.cast<float>());
  diagonal_ = std::max(double(box.diagonal()), 1e-30);

  fixed_.assign(n, 0);
  for (std::uint32_t h : handles_) {
    BONELESS_ASSERT(h < n && !fixed_[h], "handles distinct and in range");
    fixed_[h] = 1;
  }
  for (std::uint32_t v = 0; v < n; ++v)
    if (rings_.valence(v) == 0) fixed_[v] = 1;  // on no triangle: nothing to solve it from
  unknown_.assign(n, kInvalidIndex);
  for (std::uint32_t v = 0; v < n; ++v)
    if (!fixed_[v]) {
      unknown_[v] = static_cast<std::uint32_t>(free_.size());
      free_.push_back(v);
    }

  factor_ = std::make_unique<Factor>();
  build_system();
  seconds_factor_ = seconds_since(t0);
}

Solver::~Solver() = default;

void Solver::build_system() {
  const std::size_t n = rest_.size();
  row_weights_.assign(rings_.ids.size(), 0.0);
  laplacian_delta_.assign(n, Vec3d::Zero());
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(rings_.ids.size() + n);
  for (std::uint32_t v = 0; v < n; ++v) {
    const std::uint32_t o = rings_.offsets[v], m = rings_.valence(v);
    if (m == 0) continue;
    row_weights(coords_.kind[v], coords_.alpha.data() + o, coords_.length.data() + o, m, row_weights_.data() + o);
    Vec3d delta = rest_[v];
    if (!fixed_[v]) trip.emplace_back(v, unknown_[v], 1.0);
    for (std::uint32_t k = 0; k < m; ++k) {
      const std::uint32_t j = rings_.ids[o + k];
      delta -= row_weights_[o + k] * rest_[j];
      if (!fixed_[j]) trip.emplace_back(v, unknown_[j], -row_weights_[o + k]);
    }
    laplacian_delta_[v] = delta;
  }
  factor_->af.resize(Eigen::Index(n), Eigen::Index(free_.size()));
  factor_->af.setFromTriplets(trip.begin(), trip.end());
  if (!free_.empty()) {
    Eigen::SparseMatrix<double> normal = factor_->af.transpose() * factor_->af;
    Eigen::SparseMatrix<double> reg(normal.rows(), normal.cols());
    reg.setIdentity();
    normal += kProximal * reg;
    if (!factor_->analysed) factor_->solver.analyzePattern(normal);  // the pattern never changes
    factor_->analysed = true;
    factor_->solver.factorize(normal);
    BONELESS_ASSERT(factor_->solver.info() == Eigen::Success, "pyramid system factorisation failed");
  }
}

void Solver::set_coordinates(MeshCoordinates coords) {
  BONELESS_ASSERT(coords.kind.size() == rings_.vertex_count() && coords.alpha.size() == rings_.ids.size(),
                  "coordinates on the solver's rings");
  coords_ = std::move(coords);
  const auto t0 = std::chrono::steady_clock::now();
  build_system();
  seconds_factor_ = seconds_since(t0);
}

void Solver::reconstruct_all(std::span<const Vec3d> x, const ReconstructOptions& options, std::vector<Vec3d>& f) const {
  const std::size_t n = rings_.vertex_count();
  f.resize(n);
  auto body = [&](std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v < end; ++v) {
      const std::uint32_t o = rings_.offsets[v], m = rings_.valence(std::uint32_t(v));
      if (m == 0) {
        f[v] = x[v];
      } else if (coords_.kind[v] == RingKind::kNone) {
        Vec3d s = laplacian_delta_[v];
        for (std::uint32_t k = 0; k < m; ++k) s += row_weights_[o + k] * x[rings_.ids[o + k]];
        f[v] = s;
      } else {
        f[v] = reconstruct_vertex(coords_, rings_, std::uint32_t(v), x, x[v], options);
      }
    }
  };
  if (pool_)
    pool_->parallel_for(n, 0, body);
  else
    body(0, n);
}

double Solver::residual(std::span<const Vec3d> positions, const ReconstructOptions& options) const {
  std::vector<Vec3d> f;
  reconstruct_all(positions, options, f);
  double sum = 0;
  std::size_t rows = 0;
  for (std::size_t v = 0; v < f.size(); ++v)
    if (rings_.valence(std::uint32_t(v)) > 0) {
      sum += (f[v] - positions[v]).squaredNorm();
      ++rows;
    }
  return rows ? std::sqrt(sum / double(rows)) / diagonal_ : 0.0;
}

void Solver::normalise_scale(std::vector<Vec3d>& x, double target_length) const {
  const double now = projected_length_sum(rings_, coords_, x);
  if (!(now > 0) || !std::isfinite(now) || free_.empty()) return;
  Vec3d centroid = Vec3d::Zero();
  for (std::uint32_t v : free_) centroid += x[v];
  centroid /= double(free_.size());
  const double s = target_length / now;
  for (std::uint32_t v : free_) x[v] = centroid + s * (x[v] - centroid);
}

std::vector<Vec3d> Solver::solve(std::span<const Vec3d> targets, std::span<const Vec3d> start,
                                 const SolveOptions& options, SolveReport* report) {
  BONELESS_ASSERT(targets.size() == handles_.size(), "one target per handle");
  BONELESS_ASSERT(start.empty() || start.size() == rest_.size(), "one start position per vertex");
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t n = rest_.size(), nf = free_.size();
  const ReconstructOptions recon{options.stretch, options.scale_free};
  std::vector<Vec3d> x = start.empty() ? rest_ : std::vector<Vec3d>(start.begin(), start.end());
  for (std::size_t k = 0; k < handles_.size(); ++k) x[handles_[k]] = targets[k];
  SolveReport local;
  SolveReport& r = report ? *report : local;
  r = SolveReport{};
  r.seconds_factor = seconds_factor_;
  const double target_length = options.normalise_scale ? stored_length_sum(rings_, coords_) : 0.0;

  // Per-row residual F_i(x) - x_i (zero rows for vertices without a ring), and its RMS.
  std::vector<Vec3d> f;
  Eigen::MatrixXd res(Eigen::Index(n), 3);
  auto measure = [&](const std::vector<Vec3d>& at, Eigen::MatrixXd& out) {
    reconstruct_all(at, recon, f);
    double sum = 0;
    std::size_t rows = 0;
    out.setZero(Eigen::Index(n), 3);
    for (std::size_t v = 0; v < n; ++v) {
      if (rings_.valence(std::uint32_t(v)) == 0) continue;
      const Vec3d d = f[v] - at[v];
      out.row(Eigen::Index(v)) = d.transpose();
      sum += d.squaredNorm();
      ++rows;
    }
    return rows ? std::sqrt(sum / double(rows)) / diagonal_ : 0.0;
  };
  // The round's correction of the free vertices for residual rows `rows`: the frozen-offset
  // system's solution minus the current positions (see pyramid_solve.h).
  auto correction = [&](const Eigen::MatrixXd& rows) -> Eigen::MatrixXd {
    return factor_->solver.solve(Eigen::MatrixXd(factor_->af.transpose() * rows));
  };
  if (start.empty() && nf > 0) {
    // From the rest pose: first the linear Laplacian solution with these handles (the rest
    // offsets (I - W) rest, unrotated), then rounds with the rest offsets turned by each
    // vertex's best-fit rotation of its spokes (as in ARAP's local step), which carry a turn
    // of the handles into the offsets before the pyramid rounds refine them: the rings around
    // a moved handle are too distorted at first for their reconstruction to be a useful
    // offset, and the pyramid rounds alone stall on large turns (a capsule turned by 115
    // degrees stays 12 % of its size off).
    Eigen::MatrixXd rows = Eigen::MatrixXd::Zero(Eigen::Index(n), 3);
    for (int round = 0; round <= options.rotation_rounds; ++round) {
      for (std::size_t v = 0; v < n; ++v) {
        const std::uint32_t o = rings_.offsets[v], m = rings_.valence(std::uint32_t(v));
        if (m == 0) continue;
        Mat3d rot = Mat3d::Identity();
        if (round > 0) {
          Mat3d cov = Mat3d::Zero();
          for (std::uint32_t k = 0; k < m; ++k) {
            const std::uint32_t j = rings_.ids[o + k];
            cov += (rest_[j] - rest_[v]) * (x[j] - x[v]).transpose();
          }
          const Eigen::JacobiSVD<Mat3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
          Mat3d vm = svd.matrixV();
          rot = vm * svd.matrixU().transpose();
          if (rot.determinant() < 0) {
            vm.col(2) = -vm.col(2);
            rot = vm * svd.matrixU().transpose();
          }
          if (!rot.allFinite()) rot = Mat3d::Identity();
        }
        Vec3d ax = x[v];
        for (std::uint32_t k = 0; k < m; ++k) ax -= row_weights_[o + k] * x[rings_.ids[o + k]];
        rows.row(Eigen::Index(v)) = (rot * laplacian_delta_[v] - ax).transpose();
      }
      const Eigen::MatrixXd delta = correction(rows);
      if (!delta.allFinite()) break;
      double step = 0;
      for (std::size_t c = 0; c < nf; ++c) {
        x[free_[c]] += delta.row(Eigen::Index(c)).transpose();
        step = std::max(step, delta.row(Eigen::Index(c)).norm());
      }
      if (round > 0) ++r.rotation_rounds;
      if (step <= options.tolerance * diagonal_) break;
    }
  }
  double current = measure(x, res);
  r.residual.push_back(current);
  std::vector<Vec3d> next;
  Eigen::MatrixXd next_res;
  for (int it = 0; it < options.max_iterations && nf > 0; ++it) {
    const Eigen::MatrixXd delta = correction(res);
    if (!delta.allFinite()) {
      r.stalled = true;
      break;
    }
    // Backtracking on the residual: the frozen-offset step ignores how the offsets turn with
    // the ring, so a full step can overshoot where the normals turn fast (thin parts; without
    // it the Sumner cat diverges); a round only ever lowers the residual.
    bool accepted = false;
    double step = 0, trial = 0, tau = 1.0;
    for (int attempt = 0; attempt < kMaxBacktracks && !accepted; ++attempt, tau *= 0.5) {
      next = x;
      step = 0;
      for (std::size_t c = 0; c < nf; ++c) {
        const Vec3d d = tau * delta.row(Eigen::Index(c)).transpose();
        next[free_[c]] += d;
        step = std::max(step, d.norm());
      }
      if (options.normalise_scale && target_length > 0) normalise_scale(next, target_length);
      bool finite = true;
      for (std::uint32_t v : free_) finite = finite && next[v].allFinite();
      if (!finite) continue;
      trial = measure(next, next_res);
      accepted = trial < current;
    }
    if (!accepted) {
      r.stalled = true;  // no fraction of the round lowers the residual: as far as rounds go
      break;
    }
    x.swap(next);
    res.swap(next_res);
    current = trial;
    ++r.iterations;
    r.step.push_back(step / diagonal_);
    r.residual.push_back(current);
    if (options.progress) options.progress(it, current);
    if (step <= options.tolerance * diagonal_) {
      r.converged = true;
      break;
    }
  }
  if (nf == 0) r.converged = true;
  r.seconds_solve = seconds_since(t0);
  return x;
}

}  // namespace boneless::pyramid
