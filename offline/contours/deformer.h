// The deformation of contour fitting (dissertation chapter 8, 8.1.3): the mean-value encoding's
// G(V) (chapter 6, eq. 6.3) augmented with soft image-plane pulls of matched silhouette vertices
// toward the rays through their contour points, soft pulls of their normals toward the contour
// normals, and stiff pulls of the user's correspondences onto their rays (depth stays free).
#pragma once

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "core/types.h"
#include "solver/surface_encoding.h"

namespace boneless::contours {

// Pulls `vertex` toward the ray eye + s direction (s >= 0), i.e. in the image plane only.
struct RayPull {
  std::uint32_t vertex = 0;
  Vec3d eye = Vec3d::Zero();
  Vec3d direction = Vec3d::UnitZ();  // unit
  double weight = 1.0;
  // A user correspondence: held on the ray (with DeformOptions::hard_weight) at the depth its
  // one-ring gives it, instead of being pulled softly from where it is.
  bool hard = false;
};

// Turns the surface at `vertex` so that its normal approaches `normal`: every one-ring edge is
// pulled into the plane perpendicular to it.
struct NormalPull {
  std::uint32_t vertex = 0;
  Vec3d normal = Vec3d::UnitZ();  // unit
  double weight = 1.0;
};

struct DeformOptions {
  int max_iterations = 40;    // local-global rounds
  double tolerance = 1e-3;    // stop when no vertex moves more than this many mean edge lengths
  double hard_weight = 1e4;   // weight of a hard pull (soft pulls are about 1)
};

struct DeformStats {
  int iterations = 0;
  double max_step = 0.0;  // last round's largest vertex move, in mean edge lengths
  double energy = 0.0;    // G / diagonal^2 at the result
};

class ContourDeformer {
 public:
  // Encodes the rest mesh (every vertex against its one-ring) and forms A^T A, A = I - W with W
  // the encoding's linear weights. positions and triangles as for solver::SurfaceEncoding.
  ContourDeformer(std::span<const Vec3d> rest, std::span<const Tri> triangles);
  ~ContourDeformer();

  // Minimises G(V) + sum_rays w dist(v, ray)^2 + sum_normals w sum_ring ((v_j - v) . n)^2 from
  // `positions` (read and written) by local-global rounds: the local step takes each vertex's
  // mean-value detail F_i(V) - W_i V in its current ring frame (and each pull's nearest admissible
  // target), the global step solves one sparse system, factored once per call, for x, y and z.
  // Needs at least one pull (else the system has no anchor: positions are returned unchanged).
  // Never produces NaN: a round that would is discarded and the call stops.
  DeformStats deform(std::vector<Vec3d>& positions, std::span<const RayPull> rays, std::span<const NormalPull> normals,
                     const DeformOptions& options = {});

  // G / diagonal^2 of positions.
  double energy(std::span<const Vec3d> positions) const;
  double mean_edge_length() const { return edge_; }
  const solver::SurfaceEncoding& encoding() const { return encoding_; }

 private:
  solver::SurfaceEncoding encoding_;
  std::size_t n_ = 0;
  double edge_ = 1.0, diagonal_ = 1.0;
  Eigen::SparseMatrix<double> a_;        // I - W (rows of unencoded vertices zero)
  Eigen::SparseMatrix<double> ata_;      // A^T A plus explicit zeros on every one-ring pair
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt_;
  bool analysed_ = false;
};

}  // namespace boneless::contours
