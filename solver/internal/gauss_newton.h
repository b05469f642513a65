// Gauss-Newton with line search on G(V) = 1/2 sum_i ||v_i - F_i(V)||^2 (dissertation chapter 6,
// eq. 6.3), over the vertices of one EncodedSet (the optimisation level, or the whole mesh for
// the reference solve). The sum runs over every vertex, held markers included, as eq. 6.3 has
// it: a held marker's own residual is what keeps its ring around it. Without that term (our
// sessions 1-3) the ring may leave the marker behind at no cost, and the minimum grows a spike
// or a fin at the marker (the camel's limb edit: 10 folded triangles, 5 with the term).
//
// Two step rules:
// - kFixed (the per-frame path): a fixed approximate Hessian K = A^T A + eps I, A = I - W with W
//   the encoding's mean-value weights (1/m for boundary rows), factored once in the constructor.
//   K is the Gauss-Newton Hessian with the normal-direction terms dropped; it is the same for x,
//   y and z and does not change under rotation. Markers held fixed in a frame are eliminated by
//   a Schur complement on K's factor (K^-1 E precomputed for every marker), so freeing any subset
//   of markers costs no re-factorisation.
// - kExact: the true Gauss-Newton Hessian J^T J assembled and factored every iteration (slow;
//   for reference solves and for comparing convergence).
// Both are descent directions; the line search only accepts a step that lowers G, so G never
// increases.
#pragma once

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <array>
#include <memory>
#include <span>
#include <vector>

#include "solver/internal/hierarchy.h"

namespace boneless {
class ThreadPool;
}

namespace boneless::solver {

enum class HessianMode { kFixed, kExact };

struct GaussNewtonOptions {
  int max_iterations = 8;
  double relative_tolerance = 1e-3;  // stop when an iteration lowers G by less than this fraction
  double absolute_tolerance = 0.0;   // stop when G falls below this
  int max_line_search = 12;          // step halvings before giving up
  HessianMode mode = HessianMode::kFixed;
  double initial_energy = -1.0;  // G at the start positions when the caller has it (< 0: computed)
};

struct GaussNewtonStats {
  int iterations = 0;         // accepted steps
  int line_search_steps = 0;  // energy evaluations in line searches
  double initial_energy = 0.0;
  double final_energy = 0.0;
  std::vector<double> history;  // G before the first step and after each accepted step
  bool finite = true;           // false when a non-finite value appeared (positions untouched)
};

class GaussNewtonSolver {
 public:
  // `terms` must outlive the solver. Every ring id of `terms` must be one of its vertices, and
  // every marker one of its vertices (BONELESS_ASSERT); vertex ids are below vertex_count.
  GaussNewtonSolver(const EncodedSet& terms, std::span<const std::uint32_t> markers, std::size_t vertex_count);
  ~GaussNewtonSolver();

  // Minimises G over the set's vertices, holding markers[k] where marker_fixed[k] != 0 (size
  // markers.size()). Reads and writes `positions` (indexed by vertex id) for the set's vertices
  // only. Never throws on finite input; if a non-finite value appears the positions are left as
  // they were and stats.finite is false. Not reentrant (uses internal buffers).
  GaussNewtonStats solve(std::span<Vec3d> positions, std::span<const std::uint8_t> marker_fixed,
                         const GaussNewtonOptions& options, ThreadPool* pool = nullptr);

  // G at `positions` (every term; which markers are held does not change it).
  double energy(std::span<const Vec3d> positions, ThreadPool* pool = nullptr);

  std::size_t unknowns() const { return n_; }

 private:
  void set_fixed(std::span<const std::uint8_t> marker_fixed);
  double energy_local(const std::vector<Vec3d>& x, ThreadPool* pool);
  double residuals_and_gradient(ThreadPool* pool);
  bool fixed_step(ThreadPool* pool);
  void solve_fixed_hessian(const std::vector<Vec3d>& b, std::vector<Vec3d>& x, ThreadPool* pool);
  // Factors K in the given order (new position -> old index) into l_*, perm_ and l_sep_, with
  // split_b_ / split_s_ already set; returns the factor's entries in A, B and S columns.
  std::array<std::size_t, 3> factor_in_order(const Eigen::SparseMatrix<double>& k, const std::vector<int>& order);
  // Chooses the dissection (see l_outer_) and factors K in it.
  void factor_dissected(const Eigen::SparseMatrix<double>& k, std::span<const std::uint32_t> vertex_ids);
  bool exact_step();

  const EncodedSet& terms_;
  std::size_t n_ = 0;
  std::vector<std::uint32_t> ring_local_;
  std::vector<std::uint32_t> marker_local_;
  std::vector<std::uint32_t> tr_offsets_, tr_slots_;  // ring slots that refer to each local vertex
  // The fixed Hessian's Cholesky factor K = P^T L L^T P (L column-major, diagonal first), in
  // nested-dissection order: columns [0, split_b_) and [split_b_, split_s_) are the two
  // uncoupled halves, [split_s_, n) the separator; l_sep_[j] is where column j's separator
  // rows start. sep_a_ / sep_b_: each half's forward updates of the separator.
  static constexpr std::size_t kDissectMin = 256;  // below this, one AMD-ordered block
  std::vector<int> l_outer_, l_inner_, perm_, l_sep_;
  std::size_t split_b_ = 0, split_s_ = 0;
  std::vector<Vec3d> sep_a_, sep_b_;
  std::vector<double> l_value_;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> kinv_e_;  // K^-1 E, one column per marker
  Eigen::MatrixXd schur_;   // E^T K^-1 E

  // Per-solve state.
  std::vector<std::uint8_t> free_;
  std::vector<std::uint8_t> marker_fixed_;
  Eigen::LDLT<Eigen::MatrixXd> schur_fixed_;
  std::vector<std::uint32_t> fixed_markers_;
  std::vector<Vec3d> x_, trial_, residual_, slot_grad_;
  std::vector<Mat3d> jac_;  // exact mode: per ring slot
  std::vector<Vec3d> grad_, dir_, perm_work_;
};

}  // namespace boneless::solver
