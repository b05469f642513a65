// The full-resolution mean-value encoding of one mesh (dissertation chapter 6, eq. 6.1 and 6.2) as
// a public entry point for deformers outside the solver that add terms of their own to G
// (eq. 6.3): the contour fitting of chapter 8 (offline/contours) augments G with image-plane and
// normal pulls. Every vertex is encoded against its own one-ring in the given mesh, exactly as
// the solver's full-resolution relaxation does; the rig, hierarchy and decoder are not involved.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "core/types.h"

namespace boneless::solver {

class SurfaceEncoding {
 public:
  // Encodes every vertex of (positions, triangles). Triangles must index below positions.size()
  // (BONELESS_ASSERT). Vertices whose ring is unusable (fewer than 3 neighbours, degenerate,
  // non-manifold, unreferenced) are left unencoded. Deterministic.
  SurfaceEncoding(std::span<const Vec3d> positions, std::span<const Tri> triangles);
  ~SurfaceEncoding();
  SurfaceEncoding(SurfaceEncoding&&) noexcept;
  SurfaceEncoding& operator=(SurfaceEncoding&&) noexcept;

  std::size_t vertex_count() const;
  // False where the vertex has no encoding (G has no term for it).
  bool encoded(std::uint32_t v) const;
  // The ordered one-ring of v (empty when unencoded).
  std::span<const std::uint32_t> ring(std::uint32_t v) const;
  // The linear part W of F_v, one weight per ring vertex, summing to 1: the mean-value weights
  // of an interior vertex, 1/m for a boundary vertex. F_v(V) - W_v V is the detail along the
  // ring's own frame, which rotates with the ring.
  std::span<const double> linear_weights(std::uint32_t v) const;
  // F_v(V) for the current positions (one per vertex); the ring mean when unencoded. Never NaN
  // for finite input.
  Vec3d decode(std::uint32_t v, std::span<const Vec3d> positions) const;
  // G(V) = 1/2 sum_v ||v - F_v(V)||^2 over the encoded vertices (not normalised).
  double energy(std::span<const Vec3d> positions) const;
  // G(V) as energy() returns it, and its gradient with respect to every vertex in `gradient`
  // (resized to one entry per vertex; the exact derivative of eq. 6.3, frames included).
  double gradient(std::span<const Vec3d> positions, std::vector<Vec3d>& gradient) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace boneless::solver
