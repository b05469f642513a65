// The iterative solve of dissertation chapter 5.1 ("Deformation"): given positions for a set of
// control (handle) vertices, the free vertices are placed so that every vertex agrees with its
// pyramid coordinates, repeating until convergence.
//
// The chapter iterates local updates: (1) every free vertex moves to the position its ring gives
// (eq. 5.1, 5.2); (2) around every control vertex the neighbours are offset along the normal so
// that the control vertex's own heights agree; (3) repeat until convergence. Local sweeps need
// on the order of (mesh diameter)^2 sweeps to carry a handle's motion across the mesh (the
// chapter: 3 s for 4884 faces, 161 s for 50K vertices on a P4), so we solve each round of
// local updates at once: write the reconstruction as F_i(V) = sum_j w_ij v_j + d_i(V), with w
// the rest mean-value weights (constant) and d_i the rest of the reconstruction (the normal
// offset, the stretch correction, the open-fan fit), freeze d at the current iterate and solve
// min sum_i ||v_i - sum_j w_ij v_j - d_i||^2 over the free vertices, every vertex's term
// included: the handles' terms are step (2), moving their neighbours so that the handle agrees
// with its own coordinates. The matrix is the same every round, so it is factored once
// (sparse Cholesky) and each round is a back-substitution. A fixed point is a configuration
// where every vertex's residual v_i - F_i(V) is in the null space of the free columns' normal
// equations; with all vertices consistent (V = F(V)) it is an exact fixed point.
#pragma once

#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "core/types.h"
#include "offline/pyramid/pyramid_coordinates.h"

namespace boneless {
class ThreadPool;
}

namespace boneless::pyramid {

struct SolveOptions {
  int max_iterations = 100;
  // Converged when no vertex moved more than tolerance * (rest bounding-box diagonal) in a round.
  double tolerance = 1e-3;
  // The chapter's stretch term in the weights and the scale-free heights (pyramid_coordinates.h).
  // Both off by default: measured on the Sumner poses (BENCHMARKS.md, "Pyramid coordinates").
  bool stretch = false;
  bool scale_free = false;
  // Solves from the rest pose first run up to this many rounds with rotated rest offsets
  // (pyramid_solve.cpp) before the pyramid rounds; 0: straight from the linear solution. They
  // carry large turns (a capsule whose handles turn rigidly by 115 degrees comes back exactly
  // with them, 12 % off without) but cost accuracy on the Sumner poses (BENCHMARKS.md).
  int rotation_rounds = 0;
  // Rescale the free vertices about their centroid after every round so that the projected
  // edge lengths sum to the coordinates' stored ones (for solves without handles: morphing).
  bool normalise_scale = false;
  // Called after each round with (round, residual); from the calling thread.
  std::function<void(int, double)> progress;
};

struct SolveReport {
  int iterations = 0;       // pyramid rounds run
  int rotation_rounds = 0;  // rotated-offset rounds run before them (solves from rest only)
  bool converged = false;   // the last round moved less than the tolerance
  bool stalled = false;     // stopped because no fraction of a round lowered the residual
  // residual[k]: RMS over the encoded vertices of ||v_i - F_i(V)|| / diagonal before round k
  // (residual[0]: the starting guess); the last entry is the result's.
  std::vector<double> residual;
  std::vector<double> step;  // step[k]: the largest vertex move in round k / diagonal
  double seconds_factor = 0, seconds_solve = 0;
};

class Solver {
 public:
  // rest: the positions the coordinates come from; triangles index below rest.size(); handles:
  // distinct vertex ids below rest.size() (BONELESS_ASSERT: the CLI validates user input
  // first). threads: for the per-round reconstruction (1 = inline). Computes the rings, the
  // coordinates and factors the system. Vertices on no triangle are held where they are.
  Solver(std::span<const Vec3d> rest, std::span<const Tri> triangles, std::span<const std::uint32_t> handles,
         unsigned threads = 1);
  ~Solver();
  Solver(const Solver&) = delete;
  Solver& operator=(const Solver&) = delete;

  // Runs the rounds from `start` (one position per vertex; empty: the rest pose) with handle k
  // at targets[k] (handle order of the constructor). Returns every vertex's position. The
  // rounds stop at convergence or max_iterations. Never throws for finite targets; a round that
  // would produce a non-finite position stops the loop with the last finite iterate.
  std::vector<Vec3d> solve(std::span<const Vec3d> targets, std::span<const Vec3d> start, const SolveOptions& options,
                           SolveReport* report = nullptr);

  // Replaces the coordinates the rounds aim for (same rings; for morphing) and refactors the
  // system with their weights (the sparsity pattern's analysis is kept).
  void set_coordinates(MeshCoordinates coords);

  const Rings& rings() const { return rings_; }
  const MeshCoordinates& coordinates() const { return coords_; }
  std::span<const std::uint32_t> handles() const { return handles_; }
  double diagonal() const { return diagonal_; }

  // RMS ||v_i - F_i(V)|| / diagonal over the encoded vertices of `positions` (the residual).
  double residual(std::span<const Vec3d> positions, const ReconstructOptions& options = {}) const;

 private:
  struct Factor;
  void build_system();  // row weights from coords_, the matrix, its factorisation
  void reconstruct_all(std::span<const Vec3d> x, const ReconstructOptions& options, std::vector<Vec3d>& f) const;
  // Scales the free vertices about their centroid so that the projected lengths sum to target.
  void normalise_scale(std::vector<Vec3d>& x, double target_length) const;

  Rings rings_;
  MeshCoordinates coords_;
  std::vector<Vec3d> rest_;
  std::vector<std::uint32_t> handles_;
  std::vector<std::uint8_t> fixed_;         // per vertex: handle or unreferenced
  std::vector<std::uint32_t> unknown_;      // per vertex: column among the free, or kInvalidIndex
  std::vector<std::uint32_t> free_;         // free vertex ids by column
  std::vector<double> row_weights_;         // w_ij per ring entry (rings_ layout)
  std::vector<Vec3d> laplacian_delta_;      // per vertex: rest offset for rings without coordinates
  double diagonal_ = 1.0;
  double seconds_factor_ = 0;
  std::unique_ptr<Factor> factor_;
  std::unique_ptr<ThreadPool> pool_;
};

}  // namespace boneless::pyramid
