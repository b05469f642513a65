// As-rigid-as-possible solve (Sorkine & Alexa 2007) over a subset of the welded vertices: the
// rotation-aware energy of issue 15, used at the optimisation level of the hierarchy and, on
// meshes small enough to factor, at full resolution (the pattern of Manson & Schaefer 2011,
// "Hierarchical deformation of locally rigid meshes": ARAP on a coarse mesh, detail replayed by
// the mean-value encoding, then ARAP iterations on the fine mesh from that start).
//
// The energy is the "spokes and rims" form (Chao et al. 2010; CGAL's default): vertex i's cell
// is every edge of its incident triangles, each triangle t's edges with their half-edge
// cotangent weights w_e^t (see kArapMinWeight for their sign),
//
//   E(X) = 1/2 sum_t sum_{i in t} 1/3 sum_{e = (j,k) in t} w_e^t || (x_j - x_k) - R_i (p_j - p_k) ||^2.
//
// Rims matter on scans with thin triangles: with spokes alone (edges at i only) the minimum on
// CesiumMan squashed an edge 50x, and its error was above CGAL's (0.201 against 0.193 % of the
// height, both converged). The global matrix is the cotangent Laplacian L either way, and the
// right-hand side takes each triangle's mean corner rotation. Edges that no triangle carries
// (kNone rings of a level) are spokes of weight 1. Local step: R_i is the
// rotation of S_i = sum w (x_j - x_k)(p_j - p_k)^T over the cell, by the iterative extraction of Muller
// et al. 2016 ("A robust method to extract the rotational part of deformations"), warm-started
// from the previous rotation, so it costs a few dozen flops and never returns a reflection.
// Global step: K x = b with K = L + eps I factored once (eps x_current on the right: a proximal
// term, so the fixed point is ARAP's own), markers as constraints through a Schur complement on
// precomputed K^-1 E, so which markers are held, and how stiffly, changes per frame without a
// re-factorisation. A marker with compliance c > 0 is soft: the energy gains
// 1/(2c) ||x_m - q_m||^2 (c = 0: held exactly).
#pragma once

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <memory>
#include <span>
#include <vector>

#include "core/types.h"
#include "solver/internal/hierarchy.h"

namespace boneless {
class ThreadPool;
}

namespace boneless::solver {

// Half-edge weights are the cotangents themselves (negative across obtuse angles, as CGAL's
// spokes-and-rims ARAP has them: clamping them at 0 raised Fox's mean error from 0.625 to
// 0.668 % of the height), bounded by kArapMaxWeight; where that leaves the Laplacian indefinite
// (a pivot <= 0 in its factorisation) the solver refactors with every weight clamped to
// [kArapMinWeight, kArapMaxWeight].
inline constexpr double kArapMinWeight = 0.0;
inline constexpr double kArapMaxWeight = 1e3;

// The ARAP graph over local vertices 0..n-1.
struct ArapGraph {
  std::vector<std::uint32_t> vertices;  // local -> global vertex id
  std::vector<Vec3d> rest;              // local rest positions
  // Edges, CSR rows, symmetric: the Laplacian's weights (sum of the clamped half-edge weights,
  // plus spoke_weights), and the weight of the edge as a spoke (edges no triangle carries).
  std::vector<std::uint32_t> offsets{0};
  std::vector<std::uint32_t> neighbours;  // local ids
  std::vector<double> weights, spoke_weights;
  // Triangles (local ids) with the half-edge weight of the edge opposite each corner, and each
  // vertex's incident triangles (CSR).
  std::vector<Tri> triangles;
  std::vector<std::array<double, 3>> triangle_weights;
  std::vector<std::uint32_t> vt_offsets{0}, vt_triangles;
  std::size_t size() const { return vertices.size(); }
};

// The graph of the triangles (global ids into `rest`) over `vertices` (global ids; every
// triangle corner must be one of them, BONELESS_ASSERT). Degenerate triangles add nothing.
ArapGraph arap_graph_from_triangles(std::span<const Vec3d> rest, std::span<const std::uint32_t> vertices,
                                    std::span<const Tri> triangles, double min_weight = -kArapMaxWeight);

// The graph of an encoded level's mesh: each entry's ordered ring gives its fan of triangles
// (closed for interior rings, open for boundary fans); kNone rings add their edges with weight 1.
ArapGraph arap_graph_from_rings(std::span<const Vec3d> rest, const EncodedSet& set, double min_weight = -kArapMaxWeight);

// The same graph with every half-edge weight clamped to [kArapMinWeight, kArapMaxWeight].
ArapGraph clamp_arap_graph(const ArapGraph& graph);

// Rotates q toward the rotation part of `a` (Muller et al. 2016), at most `iterations` steps.
void extract_rotation(const Mat3d& a, Eigen::Quaterniond& q, int iterations);

struct ArapStats {
  int iterations = 0;
  double initial_energy = -1;  // E after the first local step (rotations fitted to the start); -1: not asked
  double final_energy = -1;    // E after the last local step; -1: not asked
  bool finite = true;
};

class ArapSolver {
 public:
  // markers: global ids, each one of graph.vertices (BONELESS_ASSERT). Factors K and K^-1 E.
  ArapSolver(ArapGraph graph, std::span<const std::uint32_t> markers, std::size_t vertex_count);
  ~ArapSolver();

  // Runs `iterations` local-global steps on positions (global indexing; only the graph's
  // vertices are read and written). A marker k with marker_fixed[k] != 0 is a constraint at
  // its current position (the caller puts it at its target) with its compliance (see
  // set_compliance; 0: held exactly); others are free. Never throws on finite input; a
  // non-finite result leaves the positions untouched and stats.finite false.
  // With energies, the stats carry E before and after (two more passes).
  ArapStats solve(std::span<Vec3d> positions, std::span<const std::uint8_t> marker_fixed, int iterations,
                  ThreadPool* pool = nullptr, bool energies = false);
  // True when the Laplacian had to be refactored with clamped weights (see kArapMinWeight).
  bool clamped() const { return clamped_; }

  // Per-marker compliance c >= 0 (energy + 1/(2c) ||x_m - q_m||^2; 0 = hard), kept across solves.
  void set_compliance(std::span<const double> compliance);
  std::span<const double> compliance() const { return compliance_; }
  // Robust markers (tau > 0, model units): after every global step each held marker's
  // compliance is refitted so that it pulls no harder than a misfit of tau would. The misfit
  // is the marker's constraint force over its row's weight sum: how far its target sits from
  // where its neighbours would put it. A reachable target (misfit <= tau) stays hard; one
  // beyond gives way by the excess (a Huber penalty on the misfit). 0: off.
  void set_robust_misfit(double tau) { tau_ = tau; }

  // E at positions with the rotations fitted to them (updates the stored rotations).
  double energy(std::span<const Vec3d> positions, ThreadPool* pool = nullptr);

  // Rotates every stored rotation by r (the warm start moved by the frame's rigid change).
  void rotate_rotations(const Mat3d& r);
  // Replaces the stored rotations (local order, graph().size() of them).
  void set_rotations(std::span<const Eigen::Quaterniond> rotations);
  // Sets every stored rotation to r (default identity), as a cold start: the next fit takes
  // more extraction steps. A decoder passes the markers' rigid fit, so a rigid motion of the rest
  // pose is reproduced exactly from the first frame.
  void reset_rotations(const Mat3d& r = Mat3d::Identity());
  // The stored rotations, local order (for tests).
  std::span<const Eigen::Quaterniond> rotations() const { return rot_; }
  const ArapGraph& graph() const { return g_; }
  // Lagrange multipliers (constraint forces) of the last solve, per marker (zero when free).
  std::span<const Vec3d> marker_forces() const { return force_; }

 private:
  void fit_rotations(ThreadPool* pool, int iterations);
  void mean_rotations(ThreadPool* pool);  // per triangle, of its corners
  double local_energy(ThreadPool* pool) const;
  void prepare_constraints(std::span<const std::uint8_t> marker_fixed);
  void refit_compliance();

  ArapGraph g_;
  std::size_t n_ = 0;
  double eps_ = 0;
  std::vector<std::uint32_t> marker_local_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> k_;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> kinv_e_;  // n x M
  Eigen::MatrixXd schur_;                                                         // E^T K^-1 E

  std::vector<Eigen::Quaterniond> rot_;
  std::vector<Mat3d> rmat_, tri_rot_;
  Eigen::MatrixX3d x_, b_, y_;
  std::vector<std::uint32_t> held_;     // marker indices held this solve
  std::vector<std::uint8_t> held_key_;  // marker_fixed the factor below was built for
  std::vector<double> compliance_key_;
  Eigen::LDLT<Eigen::MatrixXd> c_;
  std::vector<Vec3d> force_;
  std::vector<double> compliance_, marker_diag_;
  double tau_ = 0;
  bool cold_ = true;  // rotations are not fitted to anything yet: more extraction steps
  bool clamped_ = false;
};

}  // namespace boneless::solver
