// Gauss-Newton minimisation of the mean-value energy G (dissertation chapter 6, eq. 6.3: "We
// solve this minimization problem using the Gauss-Newton method ... combined with line-search").
// The fixed approximate Hessian and its Schur-complement treatment of freed markers are ours
// (see gauss_newton.h).
#include "solver/internal/gauss_newton.h"

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/error.h"
#include "core/thread_pool.h"
#include "solver/internal/run_chunks.h"

extern "C" {
#include <camd.h>  // SuiteSparse's constrained minimum degree (libsuitesparse-dev)
}

namespace boneless::solver {
namespace {

// Constrained minimum-degree order of symmetric `k` (CAMD): every vertex with last[v] != 0
// after all others. Returns new position -> old index.
std::vector<int> camd_order_with_last(const Eigen::SparseMatrix<double>& k, const std::vector<int>& last) {
  BONELESS_ASSERT(k.isCompressed(), "CAMD needs a compressed matrix");
  const int n = int(k.rows());
  std::vector<int> p(static_cast<std::size_t>(n));
  std::vector<double> control(CAMD_CONTROL), info(CAMD_INFO);
  camd_defaults(control.data());
  const int status = camd_order(n, k.outerIndexPtr(), k.innerIndexPtr(), p.data(), control.data(), info.data(), last.data());
  BONELESS_ASSERT(status == CAMD_OK || status == CAMD_OK_BUT_JUMBLED, "CAMD ordering failed");
  return p;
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
  for (std::uint32_t m : markers) {
    BONELESS_ASSERT(m < vertex_count && local[m] != kInvalidIndex, "marker is not a vertex of the set");
    marker_local_.push_back(local[m]);
  }
  // Transposed ring index for the gradient gather.
  tr_offsets_.assign(n_ + 1, 0);
  for (std::uint32_t k : ring_local_) ++tr_offsets_[k + 1];
  std::partial_sum(tr_offsets_.begin(), tr_offsets_.end(), tr_offsets_.begin());
  tr_slots_.resize(ring_local_.size());
  std::vector<std::uint32_t> fill(tr_offsets_.begin(), tr_offsets_.end() - 1);
  for (std::uint32_t s = 0; s < ring_local_.size(); ++s) tr_slots_[fill[ring_local_[s]]++] = s;

  // K = A^T A + eps I with a row for every term, markers' included (see gauss_newton.h).
  std::vector<Eigen::Triplet<double>> trip;
  std::size_t rows = 0;
  for (std::uint32_t t = 0; t < n_; ++t) {
    if (terms.kinds[t] == EncodingKind::kNone) continue;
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
  // (Rows and columns of held markers are eliminated by the Schur complement.)
  std::vector<Eigen::Triplet<double>> diag;
  for (std::uint32_t i = 0; i < n_; ++i)
    // A vertex without its own residual (ill-conditioned or non-manifold ring) is only seen
    // through its neighbours' weights, which understate its curvature: give it unit self-
    // curvature too, or its steps can be orders of magnitude too long.
    diag.emplace_back(i, i, eps + (terms.kinds[i] == EncodingKind::kNone ? 1.0 : 0.0));
  Eigen::SparseMatrix<double> id(n_, n_);
  id.setFromTriplets(diag.begin(), diag.end());
  k += id;
  factor_dissected(k, terms.vertices);
  sep_a_.assign(n_ - split_s_, Vec3d::Zero());
  sep_b_.assign(n_ - split_s_, Vec3d::Zero());
  perm_work_.resize(n_);
  const std::size_t nm = marker_local_.size();
  kinv_e_.resize(n_, nm);
  {
    std::vector<Vec3d> e(n_, Vec3d::Zero()), col(n_);
    for (std::size_t j = 0; j < nm; ++j) {
      e[marker_local_[j]] = Vec3d::Constant(1.0);
      solve_fixed_hessian(e, col, nullptr);
      e[marker_local_[j]].setZero();
      for (std::size_t i = 0; i < n_; ++i) kinv_e_(i, j) = col[i].x();
    }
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
      if (terms_.kinds[t] == EncodingKind::kNone) continue;
      const std::uint32_t o = terms_.offsets[t];
      const Vec3d f = decode_vertex_indexed(terms_.kinds[t], terms_.weights.data() + o, terms_.coef[t],
                                            ring_local_.data() + o, terms_.valence(t), x.data());
      sum += 0.5 * (x[t] - f).squaredNorm();
    }
    partial[b / kChunk] = sum;
  });
  return std::accumulate(partial.begin(), partial.end(), 0.0);
}

double GaussNewtonSolver::energy(std::span<const Vec3d> positions, ThreadPool* pool) {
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
      if (terms_.kinds[t] == EncodingKind::kNone) {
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

std::array<std::size_t, 3> GaussNewtonSolver::factor_in_order(const Eigen::SparseMatrix<double>& k,
                                                               const std::vector<int>& order) {
  perm_.assign(n_, 0);
  for (std::size_t i = 0; i < n_; ++i) perm_[std::size_t(order[i])] = int(i);
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> p(static_cast<int>(n_));
  for (std::size_t i = 0; i < n_; ++i) p.indices()[int(i)] = perm_[i];
  Eigen::SparseMatrix<double> kp(k.rows(), k.cols());
  kp = k.twistedBy(p);
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>> llt(kp);
  BONELESS_ASSERT(llt.info() == Eigen::Success, "fixed Hessian factorisation failed");
  // Keep the factor as plain arrays: the per-step solve runs x, y and z together (one pass over
  // L instead of three), which halves its cost.
  const Eigen::SparseMatrix<double> factor = llt.matrixL();
  l_outer_.assign(factor.outerIndexPtr(), factor.outerIndexPtr() + n_ + 1);
  l_inner_.assign(factor.innerIndexPtr(), factor.innerIndexPtr() + factor.nonZeros());
  l_value_.assign(factor.valuePtr(), factor.valuePtr() + factor.nonZeros());
  // Per column, where its separator rows start (rows are ascending within a column).
  l_sep_.resize(n_);
  std::array<std::size_t, 3> nnz{0, 0, 0};
  for (std::size_t j = 0; j < n_; ++j) {
    int q = l_outer_[j] + 1;
    while (q < l_outer_[j + 1] && std::size_t(l_inner_[std::size_t(q)]) < split_s_) {
      BONELESS_ASSERT(j >= split_b_ || std::size_t(l_inner_[std::size_t(q)]) < split_b_,
                      "nested dissection: the halves of the factor are coupled");
      ++q;
    }
    l_sep_[j] = q;
    nnz[j < split_b_ ? 0 : j < split_s_ ? 1 : 2] += std::size_t(l_outer_[j + 1] - l_outer_[j]);
  }
  return nnz;
}

void GaussNewtonSolver::factor_dissected(const Eigen::SparseMatrix<double>& k, std::span<const std::uint32_t> vertex_ids) {
  // One level of nested dissection, so the triangular solves split over two threads: the
  // unknowns in vertex order (a Z-order curve, so each half is one region of the surface) are
  // cut in two halves A and B; the vertices of A coupled to B in K form the separator S. K has
  // no entry between A \ S and B, so neither has the factor: in the order A \ S, B, S,
  // L = [L_A 0 0; 0 L_B 0; L_SA L_SB L_S], and L_A and L_B solve independently.
  std::vector<int> by_id(n_);
  std::iota(by_id.begin(), by_id.end(), 0);
  std::sort(by_id.begin(), by_id.end(), [&](int a, int b) { return vertex_ids[std::size_t(a)] < vertex_ids[std::size_t(b)]; });
  std::vector<std::size_t> rank(n_);
  for (std::size_t i = 0; i < n_; ++i) rank[std::size_t(by_id[i])] = i;
  auto factor_with_cut = [&](std::size_t cut) {
    std::vector<int> last(n_, 0), side(n_, 0);
    std::size_t na = 0, nb = 0;
    for (std::size_t v = 0; v < n_; ++v) {
      if (rank[v] >= cut) {
        side[v] = 1, ++nb;
        continue;
      }
      bool coupled = false;
      for (Eigen::SparseMatrix<double>::InnerIterator it(k, Eigen::Index(v)); it && !coupled; ++it)
        coupled = rank[std::size_t(it.row())] >= cut;
      last[v] = coupled ? 1 : 0;
      na += coupled ? 0 : 1;
    }
    if (na == 0 || nb == 0) std::fill(last.begin(), last.end(), 0), std::fill(side.begin(), side.end(), 0), na = n_, nb = 0;
    // One constrained minimum-degree order (the separator last) keeps close to the fill of a
    // global order; the halves are independent, so taking its first part as A then B (each in
    // its own relative order) changes nothing in the factor.
    const std::vector<int> p = camd_order_with_last(k, last);
    std::vector<int> order;
    for (int pass : {0, 1})
      for (int v : p)
        if (!last[std::size_t(v)] && side[std::size_t(v)] == pass) order.push_back(v);
    for (int v : p)
      if (last[std::size_t(v)]) order.push_back(v);
    split_b_ = na;
    split_s_ = na + nb;
    return factor_in_order(k, order);
  };
  if (n_ < kDissectMin) {
    factor_with_cut(n_);
    return;
  }
  // The cut that minimises the solve's critical path, max(entries of A, entries of B) + entries
  // of S, among nine around the middle (the separator's size depends on where the surface is
  // cut; factoring a few thousand unknowns nine times costs milliseconds, once per decoder).
  std::size_t best_cut = n_ / 2, best_path = std::numeric_limits<std::size_t>::max();
  for (int step = -4; step <= 4; ++step) {
    const std::size_t cut = std::size_t(std::int64_t(n_ / 2) + step * std::int64_t(n_ / 20));
    const std::array<std::size_t, 3> nnz = factor_with_cut(cut);
    const std::size_t path = std::max(nnz[0], nnz[1]) + nnz[2];
    if (path < best_path) best_path = path, best_cut = cut;
  }
  factor_with_cut(best_cut);
}

void GaussNewtonSolver::solve_fixed_hessian(const std::vector<Vec3d>& b, std::vector<Vec3d>& x, ThreadPool* pool) {
  // K = P^T L L^T P: y = P b, L w = y, L^T y' = w, x = P^T y'. L is column-major, diagonal first.
  std::vector<Vec3d>& y = perm_work_;
  for (std::size_t i = 0; i < n_; ++i) y[std::size_t(perm_[i])] = b[i];
  const int* outer = l_outer_.data();
  const int* inner = l_inner_.data();
  const int* sep = l_sep_.data();
  const double* val = l_value_.data();
  const std::size_t s0 = split_s_;
  // Forward, halves: a half's columns update its own rows in y and the separator rows in its own
  // accumulator (the two halves never write the same memory).
  auto forward = [&](std::size_t j0, std::size_t j1, std::vector<Vec3d>& acc) {
    std::fill(acc.begin(), acc.end(), Vec3d::Zero());
    for (std::size_t j = j0; j < j1; ++j) {
      const Vec3d yj = y[j] / val[outer[j]];
      y[j] = yj;
      int p = outer[j] + 1;
      for (; p < sep[j]; ++p) y[std::size_t(inner[p])] -= val[p] * yj;
      for (; p < outer[j + 1]; ++p) acc[std::size_t(inner[p]) - s0] -= val[p] * yj;
    }
  };
  // Backward, halves: rows of L^T gather from their own half and the (finished) separator.
  auto backward = [&](std::size_t j0, std::size_t j1) {
    for (std::size_t j = j1; j-- > j0;) {
      Vec3d sum = y[j];
      for (int p = outer[j] + 1; p < outer[j + 1]; ++p) sum -= val[p] * y[std::size_t(inner[p])];
      y[j] = sum / val[outer[j]];
    }
  };
  auto halves = [&](const std::function<void(int)>& half) {
    if (pool && split_b_ > 0 && split_s_ > split_b_)
      pool->parallel_for(2, 1, [&](std::size_t c0, std::size_t c1) {
        for (std::size_t c = c0; c < c1; ++c) half(int(c));
      });
    else
      half(0), half(1);
  };
  halves([&](int h) { h == 0 ? forward(0, split_b_, sep_a_) : forward(split_b_, s0, sep_b_); });
  for (std::size_t i = s0; i < n_; ++i) y[i] += sep_a_[i - s0] + sep_b_[i - s0];
  for (std::size_t j = s0; j < n_; ++j) {  // the separator, serially
    const Vec3d yj = y[j] / val[outer[j]];
    y[j] = yj;
    for (int p = outer[j] + 1; p < outer[j + 1]; ++p) y[std::size_t(inner[p])] -= val[p] * yj;
  }
  backward(s0, n_);
  halves([&](int h) { h == 0 ? backward(0, split_b_) : backward(split_b_, s0); });
  for (std::size_t i = 0; i < n_; ++i) x[i] = y[std::size_t(perm_[i])];
}

bool GaussNewtonSolver::fixed_step(ThreadPool* pool) {
  solve_fixed_hessian(grad_, dir_, pool);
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
  // J = I - dF/dV, every term's row, free columns only; H = J^T J (+ identity on fixed vertices).
  std::vector<Eigen::Triplet<double>> trip;
  for (std::uint32_t t = 0; t < n_; ++t) {
    if (terms_.kinds[t] == EncodingKind::kNone) continue;
    if (free_[t])  // a held vertex's column is not an unknown; its row still is a term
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
