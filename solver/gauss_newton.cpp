// Gauss-Newton minimisation of the mean-value energy G (dissertation chapter 6, eq. 6.3: "We
// solve this minimization problem using the Gauss-Newton method ... combined with line-search").
// The fixed approximate Hessian and its Schur-complement treatment of freed markers are ours
// (see gauss_newton.h).
#include "solver/gauss_newton.h"

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.h"
#include "core/thread_pool.h"

namespace boneless::solver {
namespace {

// Small chunks: the optimisation level has a few thousand vertices, and two threads need several
// chunks each to balance.
constexpr std::size_t kChunk = 256;

void run_chunks(ThreadPool* pool, std::size_t n, const std::function<void(std::size_t, std::size_t)>& fn) {
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  auto body = [&](std::size_t b, std::size_t e) {
    for (std::size_t c = b; c < e; ++c) fn(c * kChunk, std::min(n, (c + 1) * kChunk));
  };
  // Affine: the same chunks go to the same thread at every call, so the per-vertex arrays the
  // iterations write stay in one core's cache.
  if (pool && chunks > 1)
    pool->parallel_for_affine(chunks, body);
  else
    body(0, chunks);
}

}  // namespace

GaussNewtonSolver::GaussNewtonSolver(const EncodedSet& terms, std::span<const std::uint32_t> markers,
                                     std::size_t vertex_count)
    : terms_(terms), n_(terms.size()) {
  std::vector<std::uint32_t> local(vertex_count, kInvalidIndex);
  for (std::uint32_t k = 0; k < n_; ++k) {
    BONELESS_ASSERT(terms.vertices[k] < vertex_count, "term vertex out of range");
    local[terms.vertices[k]] = k;
  }
  ring_local_.resize(terms.ring.size());
  for (std::size_t s = 0; s < terms.ring.size(); ++s) {
    BONELESS_ASSERT(terms.ring[s] < vertex_count && local[terms.ring[s]] != kInvalidIndex,
                    "ring vertex is not an unknown of the set");
    ring_local_[s] = local[terms.ring[s]];
  }
  is_marker_.assign(n_, 0);
  for (std::uint32_t m : markers) {
    BONELESS_ASSERT(m < vertex_count && local[m] != kInvalidIndex, "marker is not a vertex of the set");
    marker_local_.push_back(local[m]);
    is_marker_[local[m]] = 1;
  }
  // Transposed ring index for the gradient gather.
  tr_offsets_.assign(n_ + 1, 0);
  for (std::uint32_t k : ring_local_) ++tr_offsets_[k + 1];
  std::partial_sum(tr_offsets_.begin(), tr_offsets_.end(), tr_offsets_.begin());
  tr_slots_.resize(ring_local_.size());
  std::vector<std::uint32_t> fill(tr_offsets_.begin(), tr_offsets_.end() - 1);
  for (std::uint32_t s = 0; s < ring_local_.size(); ++s) tr_slots_[fill[ring_local_[s]]++] = s;

  // K = A^T A + eps I with rows for the non-marker terms.
  std::vector<Eigen::Triplet<double>> trip;
  std::size_t rows = 0;
  for (std::uint32_t t = 0; t < n_; ++t) {
    if (terms.kinds[t] == EncodingKind::kNone || is_marker_[t]) continue;
    trip.emplace_back(rows, t, 1.0);
    const std::uint32_t o = terms.offsets[t], m = terms.valence(t);
    for (std::uint32_t s = 0; s < m; ++s) {
      const double w = terms.kinds[t] == EncodingKind::kInterior ? double(terms.weights[o + s]) : 1.0 / double(m);
      trip.emplace_back(rows, ring_local_[o + s], -w);
    }
    ++rows;
  }
  Eigen::SparseMatrix<double> a(std::max<std::size_t>(rows, 1), n_);
  a.setFromTriplets(trip.begin(), trip.end());
  Eigen::SparseMatrix<double> k = (a.transpose() * a).pruned();
  double trace = 0.0;
  for (std::uint32_t i = 0; i < n_; ++i) trace += k.coeff(i, i);
  const double eps = 1e-8 * (n_ > 0 && trace > 0.0 ? trace / double(n_) : 1.0);
  // A freed marker's own residual row is not in K (its ring coupling would bias the all-fixed
  // case); its self-curvature (1 on the diagonal) is, so a freed marker's step is well scaled.
  // (Diagonal entries of fixed markers are eliminated by the Schur complement.)
  std::vector<Eigen::Triplet<double>> diag;
  for (std::uint32_t i = 0; i < n_; ++i)
    // A vertex without its own residual (ill-conditioned or non-manifold ring) is only seen
    // through its neighbours' weights, which understate its curvature: give it unit self-
    // curvature too, or its steps can be orders of magnitude too long.
    diag.emplace_back(i, i, eps + (is_marker_[i] || terms.kinds[i] == EncodingKind::kNone ? 1.0 : 0.0));
  Eigen::SparseMatrix<double> id(n_, n_);
  id.setFromTriplets(diag.begin(), diag.end());
  k += id;
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>> llt(k);
  BONELESS_ASSERT(llt.info() == Eigen::Success, "fixed Hessian factorisation failed");
  // Keep the factor as plain arrays: the per-step solve runs x, y and z together (one pass over
  // L instead of three), which halves its cost.
  const Eigen::SparseMatrix<double> factor = llt.matrixL();
  l_outer_.assign(factor.outerIndexPtr(), factor.outerIndexPtr() + n_ + 1);
  l_inner_.assign(factor.innerIndexPtr(), factor.innerIndexPtr() + factor.nonZeros());
  l_value_.assign(factor.valuePtr(), factor.valuePtr() + factor.nonZeros());
  perm_.assign(llt.permutationP().indices().data(), llt.permutationP().indices().data() + n_);
  const std::size_t nm = marker_local_.size();
  kinv_e_.resize(n_, nm);
  for (std::size_t j = 0; j < nm; ++j) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(n_);
    e[marker_local_[j]] = 1.0;
    kinv_e_.col(j) = llt.solve(e);
  }
  schur_.resize(nm, nm);
  for (std::size_t i = 0; i < nm; ++i)
    for (std::size_t j = 0; j < nm; ++j) schur_(i, j) = kinv_e_(marker_local_[i], j);
  schur_ = 0.5 * (schur_ + schur_.transpose()).eval();

  x_.resize(n_);
  trial_.resize(n_);
  residual_.resize(n_);
  slot_grad_.resize(ring_local_.size());
  grad_.resize(n_);
  dir_.resize(n_);
  perm_work_.resize(n_);
  free_.assign(n_, 1);
}

GaussNewtonSolver::~GaussNewtonSolver() = default;

void GaussNewtonSolver::set_fixed(std::span<const std::uint8_t> marker_fixed) {
  BONELESS_ASSERT(marker_fixed.size() == marker_local_.size(), "marker flag count");
  free_.assign(n_, 1);
  marker_fixed_.assign(marker_fixed.begin(), marker_fixed.end());
  fixed_markers_.clear();
  for (std::size_t j = 0; j < marker_local_.size(); ++j)
    if (marker_fixed[j]) {
      free_[marker_local_[j]] = 0;
      fixed_markers_.push_back(static_cast<std::uint32_t>(j));
    }
  const std::size_t nf = fixed_markers_.size();
  if (nf > 0) {
    Eigen::MatrixXd s(nf, nf);
    for (std::size_t i = 0; i < nf; ++i)
      for (std::size_t j = 0; j < nf; ++j) s(i, j) = schur_(fixed_markers_[i], fixed_markers_[j]);
    schur_fixed_.compute(s);
  }
}

double GaussNewtonSolver::energy_local(const std::vector<Vec3d>& x, ThreadPool* pool) {
  const std::size_t chunks = (n_ + kChunk - 1) / kChunk;
  std::vector<double> partial(chunks, 0.0);
  run_chunks(pool, n_, [&](std::size_t b, std::size_t e) {
    double sum = 0.0;
    for (std::size_t t = b; t < e; ++t) {
      if (!free_[t] || terms_.kinds[t] == EncodingKind::kNone) continue;
      const std::uint32_t o = terms_.offsets[t];
      const Vec3d f = decode_vertex_indexed(terms_.kinds[t], terms_.weights.data() + o, terms_.coef[t],
                                            ring_local_.data() + o, terms_.valence(t), x.data());
      sum += 0.5 * (x[t] - f).squaredNorm();
    }
    partial[b / kChunk] = sum;
  });
  return std::accumulate(partial.begin(), partial.end(), 0.0);
}

double GaussNewtonSolver::energy(std::span<const Vec3d> positions, std::span<const std::uint8_t> marker_fixed,
                                 ThreadPool* pool) {
  set_fixed(marker_fixed);
  for (std::size_t t = 0; t < n_; ++t) x_[t] = positions[terms_.vertices[t]];
  return energy_local(x_, pool);
}

double GaussNewtonSolver::residuals_and_gradient(ThreadPool* pool) {
  const std::size_t chunks = (n_ + kChunk - 1) / kChunk;
  std::vector<double> partial(chunks, 0.0);
  const bool exact = !jac_.empty();
  run_chunks(pool, n_, [&](std::size_t b, std::size_t e) {
    Mat3d local_jac[64];
    std::vector<Mat3d> big;
    double sum = 0.0;
    for (std::size_t t = b; t < e; ++t) {
      const std::uint32_t o = terms_.offsets[t], m = terms_.valence(t);
      if (!free_[t] || terms_.kinds[t] == EncodingKind::kNone) {
        residual_[t].setZero();
        for (std::uint32_t s = 0; s < m; ++s) slot_grad_[o + s].setZero();
        if (exact)
          for (std::uint32_t s = 0; s < m; ++s) jac_[o + s].setZero();
        continue;
      }
      if (!exact) {
        const Vec3d r = residual_and_ring_gradient_indexed(terms_.kinds[t], terms_.weights.data() + o,
                                                           terms_.coef[t], ring_local_.data() + o, m, x_.data(),
                                                           x_[t], slot_grad_.data() + o);
        residual_[t] = r;
        sum += 0.5 * r.squaredNorm();
        continue;
      }
      Mat3d* jac = local_jac;
      if (m > 64) {
        big.resize(m);
        jac = big.data();
      }
      const Vec3d f = decode_vertex_jacobian_indexed(terms_.kinds[t], terms_.weights.data() + o, terms_.coef[t],
                                                     ring_local_.data() + o, m, x_.data(), jac);
      const Vec3d r = x_[t] - f;
      residual_[t] = r;
      sum += 0.5 * r.squaredNorm();
      for (std::uint32_t s = 0; s < m; ++s) slot_grad_[o + s] = -(jac[s].transpose() * r);
      for (std::uint32_t s = 0; s < m; ++s) jac_[o + s] = jac[s];
    }
    partial[b / kChunk] = sum;
  });
  run_chunks(pool, n_, [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k) {
      Vec3d g = Vec3d::Zero();
      if (free_[k]) {
        g = residual_[k];
        for (std::uint32_t i = tr_offsets_[k]; i < tr_offsets_[k + 1]; ++i) g += slot_grad_[tr_slots_[i]];
      }
      grad_[k] = g;
    }
  });
  return std::accumulate(partial.begin(), partial.end(), 0.0);
}

void GaussNewtonSolver::solve_fixed_hessian(const std::vector<Vec3d>& b, std::vector<Vec3d>& x) {
  // K = P^T L L^T P: y = P b, L w = y, L^T y' = w, x = P^T y'. L is column-major, diagonal first.
  std::vector<Vec3d>& y = perm_work_;
  for (std::size_t i = 0; i < n_; ++i) y[perm_[i]] = b[i];
  const int* outer = l_outer_.data();
  const int* inner = l_inner_.data();
  const double* val = l_value_.data();
  for (std::size_t j = 0; j < n_; ++j) {
    const Vec3d yj = y[j] / val[outer[j]];
    y[j] = yj;
    for (int p = outer[j] + 1; p < outer[j + 1]; ++p) y[inner[p]] -= val[p] * yj;
  }
  for (std::size_t j = n_; j-- > 0;) {
    Vec3d sum = y[j];
    for (int p = outer[j] + 1; p < outer[j + 1]; ++p) sum -= val[p] * y[inner[p]];
    y[j] = sum / val[outer[j]];
  }
  for (std::size_t i = 0; i < n_; ++i) x[i] = y[perm_[i]];
}

bool GaussNewtonSolver::fixed_step(ThreadPool* pool) {
  solve_fixed_hessian(grad_, dir_);
  if (!fixed_markers_.empty()) {
    const std::size_t nf = fixed_markers_.size();
    Eigen::MatrixXd y(nf, 3);
    for (std::size_t i = 0; i < nf; ++i) y.row(i) = dir_[marker_local_[fixed_markers_[i]]].transpose();
    const Eigen::MatrixXd z = schur_fixed_.solve(y);
    std::vector<Vec3d> zv(nf);
    for (std::size_t i = 0; i < nf; ++i) zv[i] = z.row(i).transpose();
    // dir -= K^-1 E z, over the fixed markers' columns only.
    run_chunks(pool, n_, [&](std::size_t b, std::size_t e) {
      for (std::size_t k = b; k < e; ++k) {
        const double* row = kinv_e_.data() + k * kinv_e_.cols();
        Vec3d d = dir_[k];
        for (std::size_t i = 0; i < nf; ++i) d -= row[fixed_markers_[i]] * zv[i];
        dir_[k] = d;
      }
    });
    for (std::uint32_t j : fixed_markers_) dir_[marker_local_[j]].setZero();
  }
  for (const Vec3d& d : dir_)
    if (!d.allFinite()) return false;
  return true;
}

bool GaussNewtonSolver::exact_step() {
  // J = I - dF/dV restricted to free rows and columns; H = J^T J (+ identity on fixed vertices).
  std::vector<Eigen::Triplet<double>> trip;
  for (std::uint32_t t = 0; t < n_; ++t) {
    if (!free_[t] || terms_.kinds[t] == EncodingKind::kNone) continue;
    for (int a = 0; a < 3; ++a) trip.emplace_back(3 * t + a, 3 * t + a, 1.0);
    const std::uint32_t o = terms_.offsets[t];
    for (std::uint32_t s = 0; s < terms_.valence(t); ++s) {
      const std::uint32_t k = ring_local_[o + s];
      if (!free_[k]) continue;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) trip.emplace_back(3 * t + a, 3 * k + b, -jac_[o + s](a, b));
    }
  }
  Eigen::SparseMatrix<double> j(3 * n_, 3 * n_);
  j.setFromTriplets(trip.begin(), trip.end());
  Eigen::SparseMatrix<double> h = j.transpose() * j;
  double trace = 0.0;
  for (std::size_t i = 0; i < 3 * n_; ++i) trace += h.coeff(i, i);
  const double eps = 1e-10 * (trace > 0.0 ? trace / double(3 * n_) : 1.0);
  std::vector<Eigen::Triplet<double>> diag;
  for (std::uint32_t k = 0; k < n_; ++k)
    for (int a = 0; a < 3; ++a) diag.emplace_back(3 * k + a, 3 * k + a, free_[k] ? eps : 1.0);
  Eigen::SparseMatrix<double> d(3 * n_, 3 * n_);
  d.setFromTriplets(diag.begin(), diag.end());
  h += d;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(h);
  if (ldlt.info() != Eigen::Success) return false;
  Eigen::VectorXd g(3 * n_);
  for (std::size_t k = 0; k < n_; ++k) g.segment<3>(3 * k) = grad_[k];
  const Eigen::VectorXd x = ldlt.solve(g);
  bool finite = true;
  for (std::size_t k = 0; k < n_; ++k) {
    dir_[k] = free_[k] ? Vec3d(x.segment<3>(3 * k)) : Vec3d::Zero();
    finite &= dir_[k].allFinite();
  }
  return finite;
}

GaussNewtonStats GaussNewtonSolver::solve(std::span<Vec3d> positions, std::span<const std::uint8_t> marker_fixed,
                                          const GaussNewtonOptions& options, ThreadPool* pool) {
  GaussNewtonStats stats;
  set_fixed(marker_fixed);
  for (std::size_t t = 0; t < n_; ++t) x_[t] = positions[terms_.vertices[t]];
  if (options.mode == HessianMode::kExact)
    jac_.resize(ring_local_.size());
  else
    jac_.clear();
  double g_cur = options.initial_energy >= 0.0 ? options.initial_energy : energy_local(x_, pool);
  stats.initial_energy = stats.final_energy = g_cur;
  stats.history.push_back(g_cur);
  if (!std::isfinite(g_cur)) {
    stats.finite = false;
    return stats;
  }
  for (int it = 0; it < options.max_iterations; ++it) {
    if (g_cur <= options.absolute_tolerance || g_cur == 0.0) break;
    g_cur = residuals_and_gradient(pool);
    const bool ok = options.mode == HessianMode::kExact ? exact_step() : fixed_step(pool);
    double slope = 0.0;  // -dG/dalpha at alpha = 0
    for (std::size_t k = 0; k < n_; ++k) slope += grad_[k].dot(dir_[k]);
    if (!ok || !std::isfinite(slope)) {
      stats.finite = false;
      break;
    }
    if (!(slope > 0.0)) break;
    double alpha = 1.0;
    bool accepted = false;
    double g_new = g_cur;
    for (int ls = 0; ls < options.max_line_search; ++ls) {
      for (std::size_t k = 0; k < n_; ++k) trial_[k] = x_[k] - alpha * dir_[k];
      g_new = energy_local(trial_, pool);
      ++stats.line_search_steps;
      if (std::isfinite(g_new) && g_new < g_cur && g_new <= g_cur - 1e-4 * alpha * slope) {
        accepted = true;
        break;
      }
      // Backtrack to the minimiser of the quadratic through G(0), G'(0) = -slope and G(alpha),
      // kept within [0.1, 0.5] alpha (Nocedal & Wright, section 3.5): fewer energy evaluations
      // than plain halving when the fixed Hessian's step overshoots.
      double next = 0.5 * alpha;
      if (std::isfinite(g_new)) {
        const double curvature = g_new - g_cur + slope * alpha;
        if (curvature > 0.0) next = std::clamp(slope * alpha * alpha / (2.0 * curvature), 0.1 * alpha, 0.5 * alpha);
      }
      alpha = next;
    }
    if (!accepted) break;
    x_.swap(trial_);
    ++stats.iterations;
    const double decrease = g_cur - g_new;
    g_cur = g_new;
    stats.history.push_back(g_cur);
    if (decrease < options.relative_tolerance * (g_cur + decrease)) break;
  }
  stats.final_energy = g_cur;
  if (!stats.finite) return stats;
  for (std::size_t t = 0; t < n_; ++t) positions[terms_.vertices[t]] = x_[t];
  return stats;
}

}  // namespace boneless::solver
