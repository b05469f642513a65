// Pyramid coordinates (dissertation chapter 5.1): each vertex described against its ordered
// one-ring by angles and lengths in a projection plane built from the ring alone, and the
// reconstruction of the vertex from a (moved) ring.
//
// Ring q_1..q_m (counter-clockwise seen from outside). Frame: c = mean(q), normal
// n = normalise(sum_k (q_k - c) x (q_{k+1} - c)) (cyclic; outward for a CCW ring), projection
// plane P through c with normal n; v' and q'_k are the projections of v and q_k on P.
// Stored per vertex ("the angles and lengths the chapter stores"):
//   alpha_k: signed angle at v' from the projected edge <v', q'_k> to <v', q'_{k+1}> (about n),
//   beta_k:  angle between n and the edge from q_k to v,
//   l_k:     projected edge length ||v' - q'_k||.
// Reconstruction from the current ring (eq. 5.1, 5.2):
//   closed ring: v' = sum_k w_k q'_k, w_k proportional to (tan(alpha_{k-1}/2) + tan(alpha_k/2)) / l_k
//     (mean-value coordinates from the stored angles and lengths; with `stretch`, each w_k is
//     scaled by ||v'_cur - q'_k|| / l_k as the chapter does to account for stretch);
//   open fan (boundary vertex, or the one fan of a non-manifold vertex that does not close):
//     the fan stored as polar layout (l_k, sum of alphas) is fitted to the projected ring by a
//     2D similarity and v' is the image of the layout's origin;
//   then h_k = l_k cot(beta_k) + (q_k - q'_k).n and v = v' + n mean_k(h_k).
// The chapter writes ||v' - v'_k|| for the length in h_k; on the coordinates' own mesh it is
// l_k. We use the stored l_k by default: with the current length the heights grow with the
// ring, and the solve inflates thin parts (measured on the Sumner cat: mean error 5.7 % against
// 3.5 % with stored lengths, cat-01, 10 handles, and divergence without the line search).
// `scale_free` selects the current length (then the reconstruction is scale-free).
// Every quantity is invariant under rigid motion; alpha and beta also under uniform scale, and
// l scales with it, so coordinates computed on a similar copy of the mesh reconstruct that
// copy. On the mesh the coordinates were computed from, the reconstruction returns the vertex
// (up to rounding).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/types.h"

namespace boneless::pyramid {

enum class RingKind : std::uint8_t {
  kNone = 0,    // no usable ring: fewer than 2 neighbours (open) or 3 (closed), or degenerate
  kClosed = 1,  // interior vertex: the fan closes
  kOpen = 2,    // boundary vertex, or a non-manifold vertex's open fan
};

// Ordered one-rings of every vertex in flat arrays: vertex v's ring is
// ids[offsets[v] .. offsets[v+1]); kind[v] says closed or open (kNone: empty ring, no triangle).
// A non-manifold vertex (several fans) gets the fan of its halfedge-mesh vertex halfedge, whole.
struct Rings {
  std::vector<std::uint32_t> offsets{0};
  std::vector<std::uint32_t> ids;
  std::vector<RingKind> kind;

  std::size_t vertex_count() const { return kind.size(); }
  std::uint32_t valence(std::uint32_t v) const { return offsets[v + 1] - offsets[v]; }
  std::span<const std::uint32_t> ring(std::uint32_t v) const {
    return {ids.data() + offsets[v], ids.data() + offsets[v + 1]};
  }
};

// Rings of the mesh (vertex_count vertices, triangles indexing below it; a triangle with a
// repeated corner is a caller bug, as for HalfedgeMesh).
Rings build_rings(std::size_t vertex_count, std::span<const Tri> triangles);

// The pyramid coordinates of one vertex. alpha has m entries for a closed ring, m - 1 for an
// open fan; beta and length m entries.
struct VertexCoordinates {
  RingKind kind = RingKind::kNone;
  std::vector<double> alpha, beta, length;
};

// The projection frame of a ring: centre c (mean of the ring) and unit normal n. Returns false
// (n zero) when the ring's area vector vanishes relative to its size.
bool ring_frame(std::span<const Vec3d> ring, Vec3d& centre, Vec3d& normal);

// Coordinates of `vertex` against `ring` (closed or open as `kind` says). Returns kind kNone
// when the ring is too small or degenerate (no frame, v' on a projected neighbour, an open fan
// whose layout has no extent, a closed ring whose mean-value weights vanish).
VertexCoordinates compute_coordinates(const Vec3d& vertex, std::span<const Vec3d> ring, RingKind kind);

struct ReconstructOptions {
  bool stretch = false;     // the chapter's stretch scaling of the weights (closed rings)
  bool scale_free = false;  // heights from the current projected lengths instead of the stored l
};

// The vertex the coordinates give for the current ring (the ring must have beta.size()
// entries). `current` is the vertex's present position, used only by the stretch term.
// kNone, or a ring whose frame degenerates, returns the ring mean. Never returns NaN for finite
// input.
Vec3d reconstruct(const VertexCoordinates& coords, std::span<const Vec3d> ring, const Vec3d& current,
                  const ReconstructOptions& options = {});

// Pyramid coordinates of every vertex of a mesh, in flat arrays indexed like Rings: for vertex
// v, entries offsets[v] .. offsets[v+1) of beta and length, and of alpha (an open fan leaves
// its last alpha entry 0). The derived arrays hold what the reconstruction needs per entry,
// filled by compute_mesh_coordinates and interpolate (call derive() after editing the rest).
struct MeshCoordinates {
  std::vector<RingKind> kind;  // per vertex (kNone where compute_coordinates gave kNone)
  std::vector<double> alpha, beta, length;
  // Derived: closed rings' unnormalised mean-value weights (tan(a_{k-1}/2) + tan(a_k/2)) / l_k,
  // cot(beta_k), and open fans' polar layout (l_k cos phi_k, l_k sin phi_k).
  std::vector<double> mvc_weight, cot_beta, layout_x, layout_y;
  void derive(const Rings& rings);
};

// Coordinates of every vertex of `positions` against `rings`.
MeshCoordinates compute_mesh_coordinates(const Rings& rings, std::span<const Vec3d> positions);

// Vertex v's coordinates, copied out of the flat arrays.
VertexCoordinates vertex_coordinates(const MeshCoordinates& coords, const Rings& rings, std::uint32_t v);

// Reconstruction of vertex v from its ring in `positions` (the per-round form of reconstruct,
// on the derived arrays; same rules). `current` as for reconstruct.
Vec3d reconstruct_vertex(const MeshCoordinates& coords, const Rings& rings, std::uint32_t v,
                         std::span<const Vec3d> positions, const Vec3d& current,
                         const ReconstructOptions& options = {});

// Linear interpolation of two meshes' coordinates (chapter 5, "Morphing"): alpha, beta and l
// each (1 - t) a + t b. A vertex is kNone in the result when it is kNone in either input or the
// kinds differ. The two must come from `rings` (BONELESS_ASSERT on sizes).
MeshCoordinates interpolate(const Rings& rings, const MeshCoordinates& a, const MeshCoordinates& b, double t);

}  // namespace boneless::pyramid
