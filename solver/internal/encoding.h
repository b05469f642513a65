// Mean-value encoding of one vertex against its ordered one-ring (dissertation chapter 6,
// eq. 6.1 and 6.2), with its analytic Jacobian.
//
// Interior vertex, closed ring q_1..q_m (counter-clockwise seen from outside):
//   l = mean(q), n = normalise(sum_k (q_k - l) x (q_{k+1} - l))  (cyclic; outward for a CCW ring,
//   i.e. eq. 6.1 with the sign chosen so that n agrees with the mesh orientation),
//   p_j = q_j - ((q_j - l).n) n, w = planar mean-value coordinates (Floater) of the projected
//   vertex against the polygon p, h = (v - l).n, and F(V) = sum_j w_j p_j + h n.
//
// Boundary vertex, open fan q_1..q_m (boundary neighbours first and last), m >= 3: we chose the
// "offset in a local frame" variant. The frame has origin l = mean(q), normal n as above with the
// fan closed by the chord q_m -> q_1, tangent t = normalise((q_m - q_1) projected on the plane)
// and b = n x t. The vertex is stored as its coordinates (a, c, h) in that frame, and
// F(V) = l + a t + c b + h n. The frame is built from the ring alone and rotates with it, so the
// encoding is exact on its own mesh and invariant under rigid motion, like the interior one.
//
// All arithmetic is in double precision. Weights are stored as float in the rig (see rig_file.h);
// the encoder rounds them first and then computes h so that the normal component is exact.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/types.h"

namespace boneless::solver {

enum class EncodingKind : std::uint8_t {
  kNone = 0,      // not encodable (degenerate ring, fewer than 3 neighbours, non-manifold)
  kInterior = 1,  // closed ring: mean-value weights + offset h
  kBoundary = 2,  // open fan: offsets (a, c, h) in the ring's local frame
};

// The encoding of one vertex. For kInterior `weights` has one entry per ring vertex and
// coef = (h, 0, 0); for kBoundary `weights` is empty and coef = (a, c, h).
struct VertexEncoding {
  EncodingKind kind = EncodingKind::kNone;
  std::vector<float> weights;
  Vec3f coef = Vec3f::Zero();
};

// Encodes `vertex` against `ring` (ordered as described above; `boundary` selects the variant).
// Returns kind kNone when the ring is degenerate (m < 3, zero-area ring, or no usable frame).
// Mean-value weights that cannot be computed (vertex projected onto the polygon outline) are
// replaced by the least-norm affine weights that reproduce the projected vertex exactly.
VertexEncoding encode_vertex(const Vec3d& vertex, std::span<const Vec3d> ring, bool boundary);

// F(V): the position the encoding gives for the current ring. `weights` has ring.size() entries
// for kInterior and is ignored for kBoundary. Never returns NaN for finite input: a ring whose
// normal vanishes uses n = 0 (the weighted mean for interior vertices, l + offsets otherwise).
// kNone returns the ring mean.
Vec3d decode_vertex(EncodingKind kind, std::span<const float> weights, const Vec3f& coef,
                    std::span<const Vec3d> ring);

// Same as decode_vertex, reading the ring through an index list into `positions` (the
// per-frame path; no allocation).
Vec3d decode_vertex_indexed(EncodingKind kind, const float* weights, const Vec3f& coef,
                            const std::uint32_t* ring, std::uint32_t m, const Vec3d* positions);

// F(V) and its Jacobian: jac[j] = dF/dq_j (3x3), jac.size() must equal ring.size().
// Same degenerate-ring behaviour as decode_vertex (the normal's derivative is then zero).
Vec3d decode_vertex_jacobian(EncodingKind kind, std::span<const float> weights, const Vec3f& coef,
                             std::span<const Vec3d> ring, std::span<Mat3d> jac);

// Indexed form of decode_vertex_jacobian used by the Gauss-Newton solver; `jac` has m entries.
Vec3d decode_vertex_jacobian_indexed(EncodingKind kind, const float* weights, const Vec3f& coef,
                                     const std::uint32_t* ring, std::uint32_t m, const Vec3d* positions,
                                     Mat3d* jac);

// The residual r = x - F(V) and the gradient of 1/2 ||r||^2 with respect to each ring vertex,
// grad[j] = -(dF/dq_j)^T r, without forming the 3x3 Jacobians (interior rings use the closed
// form of J^T r; boundary rings form them). `grad` has m entries. Used by the fixed-Hessian
// Gauss-Newton step, which needs J^T r and never J itself.
Vec3d residual_and_ring_gradient_indexed(EncodingKind kind, const float* weights, const Vec3f& coef,
                                         const std::uint32_t* ring, std::uint32_t m, const Vec3d* positions,
                                         const Vec3d& x, Vec3d* grad);

// How much the decoded position moves per unit of ring motion: sum_j ||dF/dq_j||_F / sqrt(3),
// about 1 for a well-shaped ring (the weights alone), large when the vertex sits high above a
// small or thin ring. The bake keeps such vertices for a later level (or the base), so the
// rounding of marker targets is not amplified on the way down.
double encoding_sensitivity(EncodingKind kind, std::span<const float> weights, const Vec3f& coef,
                            std::span<const Vec3d> ring);

// Planar mean-value coordinates of point x against the closed polygon `poly` (Floater 2003,
// signed-angle form of Hormann & Floater 2006, so non-convex and star-less polygons work).
// Returns false (and leaves `w` unspecified) when x lies on the outline or the sum vanishes.
bool mean_value_coordinates_2d(const Eigen::Vector2d& x, std::span<const Eigen::Vector2d> poly,
                               std::vector<double>& w);

}  // namespace boneless::solver
